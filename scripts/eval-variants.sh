#!/usr/bin/env bash
# Tracking on the "any footage" variants of PETS 2009 S2.L1 (scripts/make-variants.sh):
# HOTA, MOTA and IDF1 against the transformed gt.txt, index wall time and peak
# memory, without a camera and with the Tsai calibration (carried to each size).
# Usage: scripts/eval-variants.sh [VIDX] [SHARED_DATA] [VARIANTS_DIR] [NAME...]
#   -> a Markdown table on stdout; the differences are against `original` in the same mode.
set -euo pipefail
vidx="${1:-build/cli/vidx}"
data="${2:-../shared/data/pets09-s2l1}"
variants="${3:-build/variants}"
shift $(( $# < 3 ? $# : 3 ))
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(original 320x240 cif 384x288 640x480 1024x768 1440x1080 1920x1440 5fps 20fps crf20 crf32 gray)
[ -x /usr/bin/time ] || { echo "eval-variants: /usr/bin/time is missing (apt-get install time)" >&2; exit 1; }
here="$(cd "$(dirname "$0")" && pwd)"
"$here/make-variants.sh" "$variants" "$data" original "${names[@]}"
camera="$data/calibration/View_001.xml"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# run NAME MODE: one line "NAME MODE WxH hota mota idf1 seconds peak_mb" into $work/rows.
run() {
  local name="$1" mode="$2" video db
  video="$variants/$name.mp4"; [ -f "$video" ] || video="$variants/$name.avi"
  db="$work/$name-$mode.db"
  local extra=(); [ "$mode" = camera ] && extra=(--camera "$camera")
  /usr/bin/time -f "%e %M" -o "$work/time" "$vidx" index "$video" --db "$db" -q --no-progress --model none \
    "${extra[@]}" >/dev/null
  read -r seconds kb <"$work/time"
  local size
  size="$(ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=p=0:s=x "$video")"
  "$vidx" eval tracks --db "$db" --gt "$variants/$name.gt.txt" --json |
    python3 -c "import json,sys; m=json.load(sys.stdin); print('$name $mode $size %.1f %.1f %.1f $seconds %.0f' % (100*m['hota'], 100*m['mota'], 100*m['idf1'], $kb/1024))" \
    >>"$work/rows"
}
for mode in none camera; do
  for name in original "${names[@]}"; do
    grep -q "^$name $mode " "$work/rows" 2>/dev/null || run "$name" "$mode"
  done
done
python3 - "$work/rows" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1])]
base = {r[1]: r for r in rows if r[0] == "original"}
print("| variant | size | camera | HOTA | MOTA | IDF1 | ΔMOTA | ΔIDF1 | index s | × original | peak MB |")
print("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for mode in ("none", "camera"):
    sel = [r for r in rows if r[1] == mode]
    b = base[mode]
    for r in sel:
        dm, di = float(r[4]) - float(b[4]), float(r[5]) - float(b[5])
        print(f"| {r[0]} | {r[2]} | {'Tsai' if mode == 'camera' else 'none'} | {r[3]} | {r[4]} | {r[5]} | "
              f"{dm:+.1f} | {di:+.1f} | {float(r[6]):.1f} | {float(r[6]) / float(b[6]):.2f} | {r[7]} |")
    others = [r for r in sel if r[0] != "original"]
    if others:
        mm = sum(float(r[4]) for r in others) / len(others)
        mi = sum(float(r[5]) for r in others) / len(others)
        worst = min(min(float(r[4]) - float(b[4]), float(r[5]) - float(b[5])) for r in others)
        print(f"| **mean of {len(others)} variants** | | {'Tsai' if mode == 'camera' else 'none'} | | **{mm:.1f}** | "
              f"**{mi:.1f}** | {mm - float(b[4]):+.1f} | {mi - float(b[5]):+.1f} | worst Δ {worst:+.1f} | | |")
PY
