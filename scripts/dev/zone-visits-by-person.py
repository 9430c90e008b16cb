#!/usr/bin/env python3
"""Which ground-truth people the tracks that visit a zone are (a developer tool).

Usage: scripts/dev/zone-visits-by-person.py INDEX.db ZONES.geojson ZONE GT.txt

For every track of the index that visits ZONE (the rules of
scripts/place-figures-from-gt.py: foot point, --margin 0.1 person heights,
--min-time 0.5 s), prints its frames, its visits (s) and, per ground-truth
person, the frames of the visits where the track's box overlaps that person
most (IoU > 0.3; "None" where no one does). A person under several tracks is a
broken identity; a track under several people a swap. Image-pixel zones only.
"""
import collections
import importlib.util
import json
import os
import sqlite3
import sys

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("places", os.path.join(here, "..", "place-figures-from-gt.py"))
places = importlib.util.module_from_spec(spec)
spec.loader.exec_module(places)


class Rules:
    margin = 0.1
    min_time = 0.5
    steps = 4


def iou(a, b):
    ix = max(0.0, min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1]))
    inter = ix * iy
    return inter / (a[2] * a[3] + b[2] * b[3] - inter) if inter > 0 else 0.0


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    db_path, zones_path, zone_name, gt_path = sys.argv[1:]
    feature = next(f for f in json.load(open(zones_path))["features"] if f["properties"]["name"] == zone_name)
    place = {"line": False, "points": feature["geometry"]["coordinates"][0][:-1]}
    gt = collections.defaultdict(dict)
    for line in open(gt_path):
        v = line.split(",")
        gt[int(v[0]) - 1][int(v[1])] = tuple(map(float, v[2:6]))
    db = sqlite3.connect(db_path)
    tracks = collections.defaultdict(list)
    for row in db.execute("SELECT track_id, frame_index, time_ms, x_px, y_px, w_px, h_px FROM track_points "
                          "ORDER BY track_id, frame_index"):
        tracks[row[0]].append(row[1:])
    for track_id, points in tracks.items():
        path = [(t, x + w / 2, y + h, h) for _, t, x, y, w, h in points]
        visits = places.zone_visits(place, path, Rules)
        if not visits:
            continue
        people = collections.Counter()
        for frame, t, x, y, w, h in points:
            if any(a <= t <= b for a, b in visits):
                best = max(((iou((x, y, w, h), box), who) for who, box in gt[frame].items()), default=(0, None))
                people[best[1] if best[0] > 0.3 else None] += 1
        print(track_id, "frames", points[0][0], points[-1][0],
              "visits", [(round(a / 1000, 1), round(b / 1000, 1)) for a, b in visits], dict(people))


if __name__ == "__main__":
    main()
