#!/usr/bin/env python3
"""How well kinematic change points (recognizer/track_segmenter.h, KinematicChangePoints)
find the ground-truth boundaries of the composite scenes (a developer tool).

Usage: scripts/dev/change-points.py THRESHOLD_H_S [WORK...]

WORK folders are those scripts/eval-segments.sh filled (default: seeds 1-4 as
scripts/eval-segments-seeds.sh leaves them, data/composite-seeds/seed-N). The rule
is re-implemented here on the stored track points (box height per point instead of
the segmenter's 1-s median): the velocity of the box's bottom centre over the next
0.5 s against the last 0.5 s, local maxima at least 0.5 s apart. Prints how many
boundaries between consecutive ground-truth segments of a person have a change point
within 12 frames, how many change points there are, and which label pairs are
missed most.
"""
import collections, csv, math, sqlite3, sys
if len(sys.argv) < 2:
    sys.exit(__doc__)
thr=float(sys.argv[1]); W=0.5
works=sys.argv[2:] or [f"data/composite-seeds/seed-{s}" for s in (1, 2, 3, 4)]
def cps(pts):
    n=len(pts); ch=[0]*n; b=0; a=0
    for i in range(n):
        while pts[i][0]-pts[b][0] > W*1000: b+=1
        a=max(a,i)
        while a+1<n and pts[a+1][0]-pts[i][0] <= W*1000: a+=1
        dt0=(pts[i][0]-pts[b][0])/1000; dt1=(pts[a][0]-pts[i][0])/1000
        if dt0<0.8*W or dt1<0.8*W: continue
        h=pts[i][4]
        vx0=(pts[i][1]-pts[b][1])/dt0; vy0=(pts[i][2]-pts[b][2])/dt0
        vx1=(pts[a][1]-pts[i][1])/dt1; vy1=(pts[a][2]-pts[i][2])/dt1
        ch[i]=math.hypot(vx1-vx0,vy1-vy0)/h
    out=[]
    for i in range(n):
        if ch[i]<thr: continue
        ok=all(ch[j]<ch[i] for j in range(i-1,-1,-1) if pts[i][0]-pts[j][0]<W*1000) and all(ch[j]<=ch[i] for j in range(i+1,n) if pts[j][0]-pts[i][0]<W*1000)
        if ok: out.append(pts[i][3])
    return out
tot_b=hit=tot_cp=0; kinds=collections.Counter(); missk=collections.Counter()
for src in works:
    db=sqlite3.connect(f"{src}/index.db")
    for sc in range(1,5):
        gt=collections.defaultdict(dict)
        for line in open(f"{src}/composite-{sc}/gt_tracks.txt"):
            f=line.strip().split(","); gt[int(f[0])][int(f[1])]=tuple(map(float,f[2:6]))
        segs=collections.defaultdict(list)
        for r in csv.DictReader(open(f"{src}/composite-{sc}/gt_segments.csv")): segs[int(r["track"])].append((int(r["start_frame"]),int(r["end_frame"]),r["label"]))
        vid=db.execute("select id from videos where path like ?",(f"%composite-{sc}/video.avi",)).fetchone()[0]
        allcp=[]
        for tid, in db.execute("select id from tracks where video_id=?",(vid,)).fetchall():
            pts=[(t,x+w/2,y+h,f,h) for f,t,x,y,w,h in db.execute("select frame_index,time_ms,x_px,y_px,w_px,h_px from track_points where track_id=? order by frame_index",(tid,))]
            # median height over +-0.5s approx: use h directly
            allcp+=cps(pts)
        tot_cp+=len(allcp)
        for p,v in segs.items():
            v.sort()
            for a,b in zip(v,v[1:]):
                tot_b+=1; k=(a[2],b[2]); kinds[k]+=1
                if any(abs(c-b[0])<=12 for c in allcp): hit+=1
                else: missk[k]+=1
print(f"thr {thr}: boundaries {tot_b}, detected {hit}, change points {tot_cp}")
print("missed:", missk.most_common(8))
