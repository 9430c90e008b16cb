#!/usr/bin/env bash
# The variant matrix (scripts/make-variants.sh) with the Tsai camera, each variant as the mean of
# the five perturbed runs of scripts/eval-pets-ensemble.sh (one run's figures move by several
# points under such a change, so compare settings on these means).
# Usage: [MODE=camera|self] scripts/eval-variants-ensemble.sh [VIDX] [SHARED_DATA] [VARIANTS_DIR] [NAME...]
#        [-- vidx index options]
#   MODE=camera (default) gives every run the Tsai calibration carried to the variant's size;
#   MODE=self gives none, so each run estimates its own camera (self-calibration).
#   -> a Markdown table on stdout: MOTA / IDF1 per variant, then the mean over the variants
set -euo pipefail
vidx="${1:-build/cli/vidx}"
data="${2:-../shared/data/pets09-s2l1}"
variants="${3:-build/variants}"
shift $(( $# < 3 ? $# : 3 ))
names=(); while [ $# -gt 0 ] && [ "$1" != "--" ]; do names+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
[ ${#names[@]} -gt 0 ] || names=(original 320x240 cif 384x288 640x480 1024x768 1440x1080 1920x1440 5fps 20fps crf20 crf32 gray)
"$(cd "$(dirname "$0")" && pwd)/make-variants.sh" "$variants" "$data" "${names[@]}" >/dev/null
camera_args=(--camera "$data/calibration/View_001.xml")
case "${MODE:-camera}" in
  camera) ;;
  self) camera_args=() ;;
  *) echo "eval-variants-ensemble: MODE must be camera or self" >&2; exit 2 ;;
esac
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "| variant | MOTA | IDF1 | runs |"
echo "| --- | ---: | ---: | ---: |"
for name in "${names[@]}"; do
  video="$variants/$name.mp4"; [ -f "$video" ] || video="$variants/$name.avi"
  for run in "0.0375 0.5" "0.035 0.5" "0.04 0.5" "0.0375 0.45" "0.0375 0.55"; do
    read -r sigma accel <<<"$run"
    rm -f "$work/run.db" "$work/run.db-wal" "$work/run.db-shm"
    "$vidx" index "$video" --db "$work/run.db" -q --no-progress --model none "${camera_args[@]}" \
      --tracker.pedestrian.dynamics.measurement_sigma_person_h "$sigma" \
      --tracker.pedestrian.dynamics.acceleration_variance_m "$accel" "$@" >/dev/null
    "$vidx" eval tracks --db "$work/run.db" --gt "$variants/$name.gt.txt" --json |
      python3 -c "import json,sys; m=json.load(sys.stdin); print('$name', 100*m['mota'], 100*m['idf1'])"
  done
done >"$work/rows"
python3 - "$work/rows" "${names[@]}" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1])]
means = {}
for name in sys.argv[2:]:
    runs = [(float(r[1]), float(r[2])) for r in rows if r[0] == name]
    means[name] = (sum(m for m, _ in runs) / len(runs), sum(i for _, i in runs) / len(runs))
    print(f"| {name} | {means[name][0]:.1f} | {means[name][1]:.1f} | {len(runs)} |")
others = [v for k, v in means.items() if k != "original"]
if others:
    print(f"| **mean of {len(others)} variants** | **{sum(m for m, _ in others) / len(others):.1f}** | "
          f"**{sum(i for _, i in others) / len(others):.1f}** | |")
PY
