#!/usr/bin/env python3
"""Zone and line figures computed from ground-truth boxes (MOTChallenge gt.txt).

An independent implementation of the rules `vidx zones` and `vidx lines` apply
(analytics/place_events.h), on every annotated frame instead of the stored
simplified paths, so that the two can be compared:

  - the position is the box's foot point (bottom centre), in image pixels;
  - a side counts once the foot point is past the outline by --margin person
    heights (the box height) and has stayed past it for --min-time seconds;
  - a zone visit begins when the track settles inside (or appears there) and
    ends when it settles outside (or vanishes); dwell is its length;
  - a line crossing is a settled change of side whose path touches the line.

Usage:
  scripts/place-figures-from-gt.py ZONES.geojson GT.txt --fps 7 [--json]

Prints, per zone, entries, exits, people present and dwell (mean, median,
p90), and per line the crossings in each direction, for the whole sequence.
Frame 1 of gt.txt is at time 0.
"""
import argparse
import json
import math
import sys
from collections import defaultdict


def seg_point_dist(px, py, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((px - a[0]) * dx + (py - a[1]) * dy) / l2))
    return math.hypot(px - (a[0] + t * dx), py - (a[1] + t * dy))


def signed_distance(place, x, y):
    pts, closed = place["points"], not place["line"]
    edges = len(pts) if closed else len(pts) - 1
    best, best_i, inside = float("inf"), 0, False
    for i in range(edges):
        a, b = pts[i], pts[(i + 1) % len(pts)]
        d = seg_point_dist(x, y, a, b)
        if d < best:
            best, best_i = d, i
        if closed and ((a[1] > y) != (b[1] > y)) and x < a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]):
            inside = not inside
    if closed:
        return best if inside else -best
    a, b = pts[best_i], pts[best_i + 1]
    cross = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])
    return best if cross >= 0 else -best


def segments_intersect(p1, p2, q1, q2):
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    d1, d2 = cross(q1, q2, p1), cross(q1, q2, p2)
    d3, d4 = cross(p1, p2, q1), cross(p1, p2, q2)
    if ((d1 > 0 > d2) or (d1 < 0 < d2)) and ((d3 > 0 > d4) or (d3 < 0 < d4)):
        return True
    return any(seg_point_dist(p[0], p[1], a, b) <= 1e-12
               for p, a, b in ((p1, q1, q2), (p2, q1, q2), (q1, p1, p2), (q2, p1, p2)))


def touches(place, a, b):
    pts = place["points"]
    edges = len(pts) if not place["line"] else len(pts) - 1
    return any(segments_intersect(a, b, pts[i], pts[(i + 1) % len(pts)]) for i in range(edges))


def samples(track, steps):
    """(t, x, y, h) at every frame and `steps` sub-steps between frames."""
    for i, (t, x, y, h) in enumerate(track):
        if i > 0:
            t0, x0, y0, h0 = track[i - 1]
            for k in range(1, steps):
                s = k / steps
                yield (t0 + s * (t - t0), x0 + s * (x - x0), y0 + s * (y - y0), h0 + s * (h - h0))
        yield (t, x, y, h)


def settle(place, track, margin, min_time_ms, steps):
    """Yields (time first reached, new side, previous side, last time on previous side)."""
    state, pending, since, last_on_state = 0, 0, 0.0, 0.0
    for t, x, y, h in samples(track, steps):
        d = signed_distance(place, x, y)
        m = max(margin * max(1.0, h), 1e-6)
        side = 1 if d >= m else (-1 if d <= -m else 0)
        if side == 0:
            pending = 0
            continue
        if side == state:
            pending, last_on_state = 0, t
            continue
        if side != pending:
            pending, since = side, t
        if t - since >= min_time_ms:
            yield since, side, state, last_on_state
            state, pending, last_on_state = side, 0, t


def interpolate(track, t):
    if t <= track[0][0]:
        return track[0][1:3]
    for (t0, x0, y0, _), (t1, x1, y1, _) in zip(track, track[1:]):
        if t0 <= t <= t1:
            s = 0 if t1 == t0 else (t - t0) / (t1 - t0)
            return (x0 + s * (x1 - x0), y0 + s * (y1 - y0))
    return track[-1][1:3]


def zone_visits(place, track, a):
    visits, open_at = [], None
    for since, side, _, _ in settle(place, track, a.margin, 1000 * a.min_time, a.steps):
        if side > 0:
            open_at = since
        elif open_at is not None:
            visits.append((open_at, since))
            open_at = None
    if open_at is not None:
        visits.append((open_at, track[-1][0]))
    return visits


def line_crossings(place, track, a):
    out = []
    for since, side, previous, last in settle(place, track, a.margin, 1000 * a.min_time, a.steps):
        if previous == 0:
            continue
        stretch = [interpolate(track, last)] + [p[1:3] for p in track if last < p[0] < since] + [interpolate(track, since)]
        if any(touches(place, p, q) for p, q in zip(stretch, stretch[1:])):
            out.append((since, side > 0))
    return out


def quantile(values, q):
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo = int(math.floor(pos))
    hi = min(len(v) - 1, lo + 1)
    return v[lo] + (pos - lo) * (v[hi] - v[lo])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("zones")
    p.add_argument("gt")
    p.add_argument("--fps", type=float, required=True, help="frame rate of the annotated sequence")
    p.add_argument("--margin", type=float, default=0.1, help="person heights (as vidx --margin)")
    p.add_argument("--min-time", type=float, default=0.5, help="seconds (as vidx --min-time)")
    p.add_argument("--steps", type=int, default=8, help="sub-steps between annotated frames")
    p.add_argument("--json", action="store_true")
    a = p.parse_args()

    doc = json.load(open(a.zones))
    if doc.get("units", "px") != "px":
        sys.exit("place-figures-from-gt.py: only image-pixel zones (units px) can be compared with gt boxes")
    places = []
    for f in doc["features"]:
        g = f["geometry"]
        line = g["type"] == "LineString"
        pts = [tuple(c[:2]) for c in (g["coordinates"] if line else g["coordinates"][0])]
        if not line and pts[0] == pts[-1]:
            pts.pop()
        names = f["properties"].get("directions", ["forward", "backward"])
        places.append({"name": f["properties"]["name"], "line": line, "points": pts, "directions": names})

    tracks = defaultdict(list)
    for row in open(a.gt):
        c = row.strip().split(",")
        if len(c) < 6:
            continue
        frame, tid = int(float(c[0])), int(float(c[1]))
        x, y, w, h = map(float, c[2:6])
        tracks[tid].append(((frame - 1) * 1000.0 / a.fps, x + w / 2, y + h, h))
    for t in tracks.values():
        t.sort()

    result = {"zones": [], "lines": [], "tracks": len(tracks)}
    for place in places:
        if place["line"]:
            fwd = bwd = 0
            for track in tracks.values():
                for _, forward in line_crossings(place, track, a):
                    fwd, bwd = fwd + forward, bwd + (not forward)
            result["lines"].append({"line": place["name"], "crossings": {place["directions"][0]: fwd,
                                                                          place["directions"][1]: bwd},
                                    "total": fwd + bwd})
        else:
            dwell, present = [], 0
            for track in tracks.values():
                v = zone_visits(place, track, a)
                present += bool(v)
                dwell += [(e - s) / 1000.0 for s, e in v]
            z = {"zone": place["name"], "entries": len(dwell), "exits": len(dwell), "present": present}
            if dwell:
                z["dwell"] = {"visits": len(dwell), "mean_s": sum(dwell) / len(dwell),
                              "median_s": quantile(dwell, 0.5), "p90_s": quantile(dwell, 0.9)}
            result["zones"].append(z)
    if a.json:
        print(json.dumps(result, indent=2))
        return
    print("%-12s %8s %8s %8s %10s %8s %8s" % ("ZONE", "ENTRIES", "EXITS", "PRESENT", "DWELL MEAN", "MEDIAN", "P90"))
    for z in result["zones"]:
        d = z.get("dwell", {"mean_s": 0, "median_s": 0, "p90_s": 0})
        print("%-12s %8d %8d %8d %10.1f %8.1f %8.1f" % (z["zone"], z["entries"], z["exits"], z["present"],
                                                        d["mean_s"], d["median_s"], d["p90_s"]))
    for l in result["lines"]:
        print("%-12s %s" % (l["line"], ", ".join("%s %d" % kv for kv in l["crossings"].items())))


if __name__ == "__main__":
    main()
