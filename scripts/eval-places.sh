#!/usr/bin/env bash
# Zones and lines on PETS 2009 S2.L1: `vidx zones` and `vidx lines` on the
# tracks vidx found, against the same figures computed from gt.txt by
# scripts/place-figures-from-gt.py (an independent implementation of the rules).
# Usage: scripts/eval-places.sh [VIDX] [SHARED_DATA] [ZONES]   -> a Markdown table on stdout
# Extra vidx index options can be given in VIDX_INDEX_OPTIONS (e.g. "--camera ...").
set -euo pipefail
vidx="${1:-build/cli/vidx}"
data="${2:-../shared/data/pets09-s2l1}"
zones="${3:-samples/pets-places.geojson}"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
run() {
  local name="$1"; shift
  local db="$work/$name.db"
  "$vidx" index "$data/vtest.avi" --db "$db" -q "$@" >/dev/null
  "$vidx" zones "$zones" --db "$db" --json >"$work/$name.zones.json"
  "$vidx" lines "$zones" --db "$db" --json >"$work/$name.lines.json"
}
run camera --camera "$data/calibration/View_001.xml"
run self-calibrated
# Times in video time, as vidx reports them: the file's frame rate (10 frames/s
# for vtest.avi), not the 7 of the original PETS sequence in seqinfo.ini.
fps="$("$vidx" videos --db "$work/camera.db" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)[0]["fps"])')"
python3 "$here/place-figures-from-gt.py" "$zones" "$data/gt/gt.txt" --fps "$fps" --json >"$work/gt.json"
python3 - "$work" <<'PY'
import json, sys, os
work = sys.argv[1]
gt = json.load(open(os.path.join(work, "gt.json")))
runs = ["camera", "self-calibrated"]
def pct(a, b):
    return "%+.0f%%" % (100.0 * (a - b) / b) if b else "n/a"
print("| place | figure | gt.txt | " + " | ".join("vidx (%s)" % r for r in runs) + " |")
print("| --- | --- | ---: | " + " | ".join("---:" for _ in runs) + " |")
for g in gt["zones"]:
    got = {r: next(z for z in json.load(open(os.path.join(work, r + ".zones.json"))) if z["zone"] == g["zone"]) for r in runs}
    for key, label in (("entries", "entries"), ("present", "people present")):
        print("| %s | %s | %d | %s |" % (g["zone"], label, g[key], " | ".join("%d (%s)" % (got[r][key], pct(got[r][key], g[key])) for r in runs)))
    for key, label in (("mean_s", "dwell mean, s"), ("median_s", "dwell median, s"), ("p90_s", "dwell p90, s")):
        ref = g.get("dwell", {}).get(key, 0)
        print("| %s | %s | %.1f | %s |" % (g["zone"], label, ref, " | ".join("%.1f (%s)" % (got[r]["dwell"][key], pct(got[r]["dwell"][key], ref)) for r in runs)))
for g in gt["lines"]:
    got = {r: next(l for l in json.load(open(os.path.join(work, r + ".lines.json"))) if l["line"] == g["line"]) for r in runs}
    for direction, ref in g["crossings"].items():
        print("| %s | crossings %s | %d | %s |" % (g["line"], direction, ref, " | ".join("%d (%s)" % (got[r]["crossings"][direction], pct(got[r]["crossings"][direction], ref)) for r in runs)))
PY
