#!/usr/bin/env bash
# Self-calibration on the "any footage" variants of PETS 2009 S2.L1
# (scripts/make-variants.sh): `vidx calibrate` on each variant, compared with
# the Tsai calibration carried to its size, on the variant's own gt.txt foot points.
# Usage: scripts/eval-calibration.sh [VIDX] [SHARED_DATA] [VARIANTS_DIR] [NAME...] [-- CALIBRATE_OPTION...]
#   -> a Markdown table on stdout: horizon error (fraction of the image height,
#      target 5%), median ground-distance error (target 10%), camera height.
set -euo pipefail
vidx="${1:-build/cli/vidx}"
data="${2:-../shared/data/pets09-s2l1}"
variants="${3:-build/variants}"
shift $(( $# < 3 ? $# : 3 ))
names=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do names+=("$1"); shift; done
[ $# -gt 0 ] && shift
options=("$@")
[ ${#names[@]} -gt 0 ] || names=(original 320x240 cif 384x288 640x480 1024x768 1440x1080 1920x1440 5fps 20fps crf20 crf32 gray)
here="$(cd "$(dirname "$0")" && pwd)"
"$here/make-variants.sh" "$variants" "$data" "${names[@]}" >&2
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "| variant | horizon: estimate / Tsai, px | horizon error | distance error | camera height: estimate / Tsai, m | people |"
echo "| --- | --- | ---: | ---: | --- | ---: |"
for name in "${names[@]}"; do
  video="$variants/$name.mp4"; [ -f "$video" ] || video="$variants/$name.avi"
  if ! "$vidx" calibrate "$video" -o "$work/$name.json" --force --json \
      --reference "$data/calibration/View_001.xml" --gt "$variants/$name.gt.txt" "${options[@]}" >"$work/$name.out" 2>"$work/$name.err"; then
    echo "| $name | failed: $(tail -n 1 "$work/$name.err") | | | | |"
    continue
  fi
  python3 - "$work/$name.out" "$name" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1])); c = j["comparison"]
print("| %s | %.1f / %.1f | %.1f%% | %.1f%% | %.2f / %.2f | %d |" % (
    sys.argv[2], c["horizon_row_estimate"], c["horizon_row_reference"], 100 * c["horizon_error_frame_h"],
    100 * c["median_distance_error"], c["height_estimate_m"], c["height_reference_m"], j["provenance"]["people"]))
EOF
done | tee "$work/rows"
python3 - "$work/rows" <<'EOF'
import sys
h, d = [], []
for line in open(sys.argv[1]):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) < 4 or not cells[2].endswith("%"): continue
    h.append(float(cells[2][:-1])); d.append(float(cells[3][:-1]))
if h:
    print("| **mean of %d** | | **%.1f%%** (max %.1f%%) | **%.1f%%** (max %.1f%%) | | |" % (len(h), sum(h) / len(h), max(h), sum(d) / len(d), max(d)))
EOF
