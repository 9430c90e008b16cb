#!/usr/bin/env python3
"""Window-level view of action recognition on composite scenes (a developer tool).

Usage: scripts/dev/window-labels.py WORK [extra vidx_segment_dev options]

WORK is a folder that scripts/eval-segments.sh filled (index.db, eval.vidxmodel,
composite-N/gt_tracks.txt and gt_segments.csv). For every scene it runs
build/tools/vidx_segment_dev (VIDX_BUILD overrides build/) to get each track's
sliding windows with their candidate labels and distances, pairs each track's
points with the ground-truth person of largest IoU (> 0.3), and gives every
window the ground-truth label at its centre. It prints the confusion matrix of
window labels and writes WORK/windows.json (one object per window) for further
analysis.
"""
import collections
import csv
import io
import json
import os
import sqlite3
import subprocess
import sys

SCENES = ["composite-1", "composite-2", "composite-3", "composite-4"]


def iou(a, b):
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    ix = max(0.0, min(ax + aw, bx + bw) - max(ax, bx))
    iy = max(0.0, min(ay + ah, by + bh) - max(ay, by))
    inter = ix * iy
    union = aw * ah + bw * bh - inter
    return inter / union if union > 0 else 0.0


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    work, extra = sys.argv[1], sys.argv[2:]
    dev = os.path.join(os.environ.get("VIDX_BUILD", "build"), "tools", "vidx_segment_dev")
    db = sqlite3.connect(f"{work}/index.db")
    confusion = collections.Counter()
    windows = []
    for scene in SCENES:
        if not os.path.exists(f"{work}/{scene}/gt_tracks.txt"):
            continue
        gt = collections.defaultdict(dict)  # 1-based frame -> id -> box
        for line in open(f"{work}/{scene}/gt_tracks.txt"):
            f = line.strip().split(",")
            gt[int(f[0])][int(f[1])] = tuple(map(float, f[2:6]))
        segments = [(int(r["track"]), int(r["start_frame"]), int(r["end_frame"]), r["label"])
                    for r in csv.DictReader(open(f"{work}/{scene}/gt_segments.csv"))]
        video = db.execute("select id from videos where path like ?", (f"%{scene}/video.avi",)).fetchone()[0]
        person_of = {}  # track local id -> frame index -> GT id
        for track_id, local_id in db.execute(
                "select id, local_id from tracks where video_id=? and kind='pedestrian'", (video,)).fetchall():
            frames = {}
            for frame, x, y, w, h in db.execute(
                    "select frame_index, x_px, y_px, w_px, h_px from track_points where track_id=?", (track_id,)):
                best, best_id = 0.3, 0
                for gid, box in gt.get(frame + 1, {}).items():
                    v = iou((x, y, w, h), box)
                    if v > best:
                        best, best_id = v, gid
                frames[frame] = best_id
            person_of[local_id] = frames
        out = subprocess.run([dev, f"{work}/index.db", str(video), f"{work}/eval.vidxmodel", "--csv"] + extra,
                             capture_output=True, text=True, check=True).stdout
        for r in csv.DictReader(io.StringIO(out)):
            track, first, last = int(r["track"]), int(r["first_frame"]), int(r["last_frame"])
            centre = (first + last) // 2
            frames = person_of.get(track, {})
            person = frames.get(centre, frames.get(centre - 1, frames.get(centre + 1, 0)))
            truth = "none"
            for p, s0, s1, label in segments:
                if p == person and s0 <= centre <= s1:
                    truth = label
            pure = any(p == person and s0 <= first and last <= s1 for p, s0, s1, _ in segments)
            candidates = [(c.split(":")[0], float(c.split(":")[1])) for c in r["candidates"].split(";") if c]
            confusion[(truth, r["label"])] += 1
            windows.append(dict(scene=scene, track=track, gt=person, first=first, last=last, gtlabel=truth,
                                pure=pure, label=r["label"], speed=float(r["speed_h_s"]), energy=float(r["energy"]),
                                peak=float(r["peak_energy"]), travel=float(r["travel_h"]),
                                mirrored=int(r["mirrored"]), cands=candidates))
    json.dump(windows, open(f"{work}/windows.json", "w"))
    labels = sorted({k[0] for k in confusion} | {k[1] for k in confusion})
    print("truth \\ window".ljust(22) + "".join(l[:7].rjust(8) for l in labels) + "  recall")
    for truth in labels:
        total = sum(confusion[(truth, p)] for p in labels)
        if total:
            print(truth.ljust(22) + "".join(str(confusion[(truth, p)]).rjust(8) for p in labels) +
                  f"  {confusion[(truth, truth)] / total:.2f}")
    right = sum(v for (t, p), v in confusion.items() if t == p)
    counted = sum(v for (t, _), v in confusion.items() if t != "none")
    pure = [w for w in windows if w["pure"]]
    print(f"windows right: {right / max(counted, 1):.3f} of {counted}; inside one segment: "
          f"{sum(w['label'] == w['gtlabel'] for w in pure) / max(len(pure), 1):.3f} of {len(pure)}")


if __name__ == "__main__":
    main()
