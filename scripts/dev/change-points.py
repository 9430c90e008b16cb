#!/usr/bin/env python3
"""How well kinematic change points (recognizer/track_segmenter.h, KinematicChangePoints)
find the ground-truth boundaries of the composite scenes (a developer tool).

Usage: scripts/dev/change-points.py THRESHOLD_H_S [WORK...]

WORK folders are those scripts/eval-segments.sh filled (default: seeds 1-4 as
scripts/eval-segments-seeds.sh leaves them, data/composite-seeds/seed-N). For every
scene the change points of the stored tracks come from the segmenter itself
(build/tools/vidx_segment_dev --change-points --actions.change_speed_h_s THRESHOLD; VIDX_BUILD
overrides build/). Prints how many boundaries between consecutive ground-truth
segments of a person have a change point within 12 frames (0.5 s at 25 fps) on any
track, how many change points there are, and which label pairs are missed most.
"""
import collections
import csv
import io
import os
import sqlite3
import subprocess
import sys

SCENES = ["composite-1", "composite-2", "composite-3", "composite-4"]
NEAR_FRAMES = 12


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    threshold = sys.argv[1]
    works = sys.argv[2:] or [f"data/composite-seeds/seed-{s}" for s in (1, 2, 3, 4)]
    dev = os.path.join(os.environ.get("VIDX_BUILD", "build"), "tools", "vidx_segment_dev")
    boundaries = detected = points = 0
    missed = collections.Counter()
    for work in works:
        db = sqlite3.connect(f"{work}/index.db")
        for scene in SCENES:
            video = db.execute("select id from videos where path like ?", (f"%{scene}/video.avi",)).fetchone()[0]
            out = subprocess.run([dev, f"{work}/index.db", str(video), f"{work}/eval.vidxmodel", "--change-points",
                                  "--actions.change_speed_h_s", threshold], capture_output=True, text=True, check=True).stdout
            frames = [int(r["frame"]) for r in csv.DictReader(io.StringIO(out))]
            points += len(frames)
            by_person = collections.defaultdict(list)
            for r in csv.DictReader(open(f"{work}/{scene}/gt_segments.csv")):
                by_person[r["track"]].append((int(r["start_frame"]), r["label"]))
            for segments in by_person.values():
                segments.sort()
                for (_, before), (start, after) in zip(segments, segments[1:]):
                    boundaries += 1
                    if any(abs(f - start) <= NEAR_FRAMES for f in frames):
                        detected += 1
                    else:
                        missed[(before, after)] += 1
    print(f"threshold {threshold} h/s: {detected} of {boundaries} boundaries have a change point within "
          f"{NEAR_FRAMES} frames; {points} change points")
    print("missed most:", ", ".join(f"{a} -> {b} {n}" for (a, b), n in missed.most_common(8)))


if __name__ == "__main__":
    main()
