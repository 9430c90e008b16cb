#!/usr/bin/env bash
# Zones and lines on PETS 2009 S2.L1: `vidx zones` and `vidx lines` on the
# tracks vidx found, against the same figures computed from gt.txt by
# scripts/place-figures-from-gt.py (an independent implementation of the rules).
# Usage: [ENSEMBLE=1] scripts/eval-places.sh [VIDX] [SHARED_DATA] [ZONES] [-- extra vidx index options]
#   -> a Markdown table on stdout
# ENSEMBLE=1 indexes each mode five times with the Kalman noise perturbed as in
# scripts/eval-pets-ensemble.sh and reports the mean of every figure (one run's
# identities, and so its people counts, move under such a change).
set -euo pipefail
vidx="${1:-build/cli/vidx}"
data="${2:-../shared/data/pets09-s2l1}"
zones="${3:-samples/pets-places.geojson}"
shift $(( $# < 3 ? $# : 3 ))
[ "${1:-}" = "--" ] && shift
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
perturbations=("0.0375 0.5")
[ "${ENSEMBLE:-0}" = 1 ] && perturbations=("0.0375 0.5" "0.035 0.5" "0.04 0.5" "0.0375 0.45" "0.0375 0.55")
run() {
  local name="$1"; shift
  local k=0
  for p in "${perturbations[@]}"; do
    read -r sigma accel <<<"$p"
    local db="$work/$name.$k.db"
    "$vidx" index "$data/vtest.avi" --db "$db" -q --no-progress --model none \
      --tracker.pedestrian.dynamics.measurement_sigma_person_h "$sigma" \
      --tracker.pedestrian.dynamics.acceleration_variance_m "$accel" "$@" >/dev/null
    "$vidx" zones "$zones" --db "$db" --json >"$work/$name.$k.zones.json"
    "$vidx" lines "$zones" --db "$db" --json >"$work/$name.$k.lines.json"
    k=$((k + 1))
  done
}
run camera --camera "$data/calibration/View_001.xml" "$@"
run self-calibrated "$@"
# Times in video time, as vidx reports them: the file's frame rate (10 frames/s
# for vtest.avi), not the 7 of the original PETS sequence in seqinfo.ini.
fps="$("$vidx" videos --db "$work/camera.0.db" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)[0]["fps"])')"
python3 "$here/place-figures-from-gt.py" "$zones" "$data/gt/gt.txt" --fps "$fps" --json >"$work/gt.json"
python3 - "$work" "${#perturbations[@]}" <<'PY'
import json, sys, os
work, runs_per_mode = sys.argv[1], int(sys.argv[2])
gt = json.load(open(os.path.join(work, "gt.json")))
modes = ["camera", "self-calibrated"]
def load(mode, kind):
    return [json.load(open(os.path.join(work, "%s.%d.%s.json" % (mode, k, kind)))) for k in range(runs_per_mode)]
def mean(values):
    return sum(values) / len(values)
def pct(a, b):
    return "%+.0f%%" % (100.0 * (a - b) / b) if b else "n/a"
def fmt(v, ref, counts):
    return ("%.1f" if counts and runs_per_mode > 1 else "%d" if counts else "%.1f") % v + " (%s)" % pct(v, ref)
what = "mean of %d runs" % runs_per_mode if runs_per_mode > 1 else "one run"
print("| place | figure | gt.txt | " + " | ".join("vidx (%s, %s)" % (m, what) for m in modes) + " |")
print("| --- | --- | ---: | " + " | ".join("---:" for _ in modes) + " |")
zones = {m: load(m, "zones") for m in modes}
lines = {m: load(m, "lines") for m in modes}
for g in gt["zones"]:
    got = {m: [next(z for z in run if z["zone"] == g["zone"]) for run in zones[m]] for m in modes}
    for key, label in (("entries", "entries"), ("present", "people present")):
        print("| %s | %s | %d | %s |" % (g["zone"], label, g[key], " | ".join(
            fmt(mean([z[key] for z in got[m]]), g[key], True) for m in modes)))
    for key, label in (("mean_s", "dwell mean, s"), ("median_s", "dwell median, s"), ("p90_s", "dwell p90, s")):
        ref = g.get("dwell", {}).get(key, 0)
        print("| %s | %s | %.1f | %s |" % (g["zone"], label, ref, " | ".join(
            fmt(mean([z["dwell"][key] for z in got[m]]), ref, False) for m in modes)))
for g in gt["lines"]:
    got = {m: [next(l for l in run if l["line"] == g["line"]) for run in lines[m]] for m in modes}
    for direction, ref in g["crossings"].items():
        print("| %s | crossings %s | %d | %s |" % (g["line"], direction, ref, " | ".join(
            fmt(mean([l["crossings"][direction] for l in got[m]]), ref, True) for m in modes)))
PY
