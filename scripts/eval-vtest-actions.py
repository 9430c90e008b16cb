#!/usr/bin/env python3
"""Action labels on real footage against the ground-truth motion (PETS09 S2.L1).

Usage: scripts/eval-vtest-actions.py INDEX.db GT.txt [--video NAME] [--json]
           [--standing-speed-h-s 0.15] [--motion-window-s 1.0] [--min-iou 0.3]

INDEX.db is a vidx index of the video (`vidx index vtest.avi --camera ...`, or
`vidx rescore` with another model); GT.txt is MOTChallenge ground truth
(frame,id,x,y,w,h,...; 1-based frames, as pets09-s2l1/gt/gt.txt).

Every frame of every pedestrian track is one unit of tracked person-time. Its
found label is the label of the track's segment that covers the frame;
frames no segment covers count as `unknown`. Its true motion comes from the
ground-truth person whose box overlaps the track's box most (IoU at least
--min-iou): `standing` when that person's foot point moves slower than
--standing-speed-h-s person heights per second over a centred
--motion-window-s (the segmenter's standing speed), else `walk` (everybody in
S2.L1 walks or stands). Track frames with no such person are `no-gt` (a
shadow, a merged pair, a false track); they count in the totals.

Prints the share of tracked person-time by found label, and the share by true
motion x found label. Targets for the default model: walk + standing at least
90%, run at most 2%, unknown at most 8%; "correct" is found == true motion.
"""
import argparse
import collections
import json
import sqlite3
import sys


def iou(a, b):
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    ix = max(0.0, min(ax + aw, bx + bw) - max(ax, bx))
    iy = max(0.0, min(ay + ah, by + bh) - max(ay, by))
    inter = ix * iy
    union = aw * ah + bw * bh - inter
    return inter / union if union > 0 else 0.0


def read_gt(path):
    """{frame (0-based): [(id, box)]}, {id: {frame: box}}."""
    by_frame = collections.defaultdict(list)
    by_id = collections.defaultdict(dict)
    with open(path) as f:
        for line in f:
            parts = line.strip().split(",")
            if len(parts) < 6:
                continue
            frame, pid = int(float(parts[0])) - 1, int(float(parts[1]))
            box = tuple(float(v) for v in parts[2:6])
            by_frame[frame].append((pid, box))
            by_id[pid][frame] = box
    return by_frame, by_id


def gt_motion(by_id, fps, window_s, standing_speed_h_s):
    """{(id, frame): 'walk' | 'standing'} from the foot point's speed over a centred window."""
    half = max(1, int(round(0.5 * window_s * fps)))
    motion = {}
    for pid, boxes in by_id.items():
        for frame, box in boxes.items():
            a, b = boxes.get(frame - half), boxes.get(frame + half)
            lo, hi = (frame - half, frame + half)
            if a is None or b is None:  # near the ends of the person's time: a one-sided window
                frames = sorted(f for f in boxes if abs(f - frame) <= half)
                lo, hi = frames[0], frames[-1]
                a, b = boxes[lo], boxes[hi]
            if hi <= lo:
                motion[(pid, frame)] = "standing"
                continue
            dx = (b[0] + b[2] / 2) - (a[0] + a[2] / 2)
            dy = (b[1] + b[3]) - (a[1] + a[3])
            height = sorted(boxes[f][3] for f in range(lo, hi + 1) if f in boxes)
            height = height[len(height) // 2]
            speed = (dx * dx + dy * dy) ** 0.5 / max(height, 1.0) / ((hi - lo) / fps)
            motion[(pid, frame)] = "standing" if speed < standing_speed_h_s else "walk"
    return motion


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("db")
    ap.add_argument("gt")
    ap.add_argument("--video", default="vtest.avi", help="the video's file name or path in the index")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--standing-speed-h-s", type=float, default=0.15,
                    help="ground-truth foot speed below which a person stands, person heights per s")
    ap.add_argument("--motion-window-s", type=float, default=1.0,
                    help="the ground-truth speed is measured over this centred window, s")
    ap.add_argument("--min-iou", type=float, default=0.3, help="least box IoU of a track point and its person")
    args = ap.parse_args()

    db = sqlite3.connect(f"file:{args.db}?mode=ro", uri=True)
    rows = db.execute("SELECT id, fps, path FROM videos").fetchall()
    video = [r for r in rows if r[2] == args.video or r[2].endswith("/" + args.video)]
    if len(video) != 1:
        sys.exit(f"error: {len(video)} videos in {args.db} match {args.video!r}")
    video_id, fps = video[0][0], video[0][1]
    by_frame, by_id = read_gt(args.gt)
    motion = gt_motion(by_id, fps, args.motion_window_s, args.standing_speed_h_s)

    segments = collections.defaultdict(list)
    for track_id, label, s, e in db.execute(
            "SELECT track_id, label, start_frame, end_frame FROM segments WHERE video_id = ?", (video_id,)):
        segments[track_id].append((s, e, label))
    found_share = collections.Counter()
    joint = collections.Counter()
    total = 0
    for track_id, frame, x, y, w, h in db.execute(
            "SELECT p.track_id, p.frame_index, p.x_px, p.y_px, p.w_px, p.h_px FROM track_points p "
            "JOIN tracks t ON t.id = p.track_id WHERE t.video_id = ? AND t.kind = 'pedestrian'", (video_id,)):
        found = next((lab for s, e, lab in segments[track_id] if s <= frame <= e), "unknown")
        best, best_iou = None, args.min_iou
        for pid, box in by_frame.get(frame, []):
            v = iou((x, y, w, h), box)
            if v >= best_iou:
                best, best_iou = pid, v
        truth = motion[(best, frame)] if best is not None else "no-gt"
        found_share[found] += 1
        joint[(truth, found)] += 1
        total += 1
    if total == 0:
        sys.exit(f"error: no pedestrian track points for {args.video!r} in {args.db}")

    share = {k: v / total for k, v in sorted(found_share.items())}
    correct = sum(v for (t, f), v in joint.items() if t == f) / total
    report = {
        "tracked_frames": total,
        "found_share": share,
        "walk_or_standing": share.get("walk", 0) + share.get("standing", 0),
        "correct_share": correct,
        "truth_x_found": {f"{t}/{f}": v / total for (t, f), v in sorted(joint.items())},
    }
    if args.json:
        print(json.dumps(report, indent=1))
        return
    print(f"tracked person-time: {total} track frames")
    print("found label      share")
    for k, v in share.items():
        print(f"  {k:<14} {100 * v:5.1f}%")
    print(f"walk or standing: {100 * report['walk_or_standing']:.1f}%   "
          f"found == ground-truth motion: {100 * correct:.1f}%")
    truths = sorted({t for t, _ in joint})
    founds = sorted({f for _, f in joint})
    print("truth \\ found   " + " ".join(f"{f:>9}" for f in founds))
    for t in truths:
        print(f"  {t:<13} " + " ".join(f"{100 * joint[(t, f)] / total:8.1f}%" for f in founds))


if __name__ == "__main__":
    main()
