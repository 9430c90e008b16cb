#!/usr/bin/env bash
# Makes the "any footage" variant matrix of PETS 2009 S2.L1 (vtest.avi) with
# ffmpeg, each with its ground truth transformed the same way:
#   sizes 320x240, 352x288 (CIF: non-square pixels, SAR 12:11), 384x288, 640x480,
#   1024x768, 1440x1080, 1920x1440 (H.264, crf 18);
#   5 frames/s (every second frame), 20 frames/s (motion-compensated
#   interpolation, minterpolate), H.264 at crf 20 and crf 32, grayscale.
# Usage: scripts/make-variants.sh OUT_DIR [SHARED_DATA] [NAME...]
#   -> OUT_DIR/NAME.mp4 (original: NAME.avi, a copy) and OUT_DIR/NAME.gt.txt
#      (MOTChallenge); existing ones are kept.
#   NAMEs: original 320x240 cif 384x288 640x480 1024x768 1440x1080 1920x1440 5fps 20fps crf20 crf32 gray
set -euo pipefail
out="${1:?usage: make-variants.sh OUT_DIR [SHARED_DATA] [NAME...]}"
data="${2:-../shared/data/pets09-s2l1}"
shift $(( $# < 2 ? $# : 2 ))
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(original 320x240 cif 384x288 640x480 1024x768 1440x1080 1920x1440 5fps 20fps crf20 crf32 gray)
command -v ffmpeg >/dev/null || { echo "make-variants: ffmpeg is missing (apt-get install ffmpeg)" >&2; exit 1; }
src="$data/vtest.avi"
gt="$data/gt/gt.txt"
for f in "$src" "$gt"; do [ -f "$f" ] || { echo "make-variants: missing $f" >&2; exit 1; }; done
mkdir -p "$out"

# transform_gt NAME SX SY STEP: boxes scaled by (SX, SY); with STEP 2 only every
# second frame is kept (frame 1, 3, 5, ... become 1, 2, 3, ...).
transform_gt() {
  python3 - "$gt" "$out/$1.gt.txt" "$2" "$3" "$4" <<'EOF'
import sys
src, dst, sx, sy, step = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
with open(src) as f, open(dst + ".tmp", "w") as o:
    for line in f:
        c = line.strip().split(",")
        if len(c) < 6:
            continue
        frame = int(c[0])
        if (frame - 1) % step:
            continue
        c[0] = str((frame - 1) // step + 1)
        c[2], c[4] = "%.2f" % (float(c[2]) * sx), "%.2f" % (float(c[4]) * sx)
        c[3], c[5] = "%.2f" % (float(c[3]) * sy), "%.2f" % (float(c[5]) * sy)
        o.write(",".join(c) + "\n")
import os
os.replace(dst + ".tmp", dst)
EOF
}

# doubled_gt NAME: frame f becomes 2f - 1; the frame between two frames holds
# the boxes of the people in both, halfway (the interpolated frames).
doubled_gt() {
  python3 - "$gt" "$out/$1.gt.txt" <<'EOF'
import collections, os, sys
src, dst = sys.argv[1], sys.argv[2]
frames = collections.defaultdict(dict)
with open(src) as f:
    for line in f:
        c = line.strip().split(",")
        if len(c) >= 6:
            frames[int(c[0])][c[1]] = c
with open(dst + ".tmp", "w") as o:
    for frame in sorted(frames):
        for who, c in frames[frame].items():
            o.write(",".join([str(2 * frame - 1)] + c[1:]) + "\n")
        for who, c in frames[frame].items():
            d = frames.get(frame + 1, {}).get(who)
            if d is None:
                continue
            box = ["%.2f" % ((float(c[k]) + float(d[k])) / 2) for k in range(2, 6)]
            o.write(",".join([str(2 * frame), who] + box + c[6:]) + "\n")
os.replace(dst + ".tmp", dst)
EOF
}

# encode NAME FFMPEG_ARGS...: writes OUT/NAME.mp4 atomically.
encode() {
  local name="$1"; shift
  ffmpeg -nostdin -loglevel error -y -i "$src" "$@" -an "$out/$name.tmp.mp4"
  mv "$out/$name.tmp.mp4" "$out/$name.mp4"
}

x264=(-c:v libx264 -preset veryfast -pix_fmt yuv420p)
for name in "${names[@]}"; do
  { [ -f "$out/$name.mp4" ] || [ -f "$out/$name.avi" ]; } && [ -f "$out/$name.gt.txt" ] && continue
  case "$name" in
    original) cp "$src" "$out/$name.tmp.avi" && mv "$out/$name.tmp.avi" "$out/$name.avi"; transform_gt "$name" 1 1 1 ;;
    cif) encode "$name" -vf "scale=352:288,setsar=12/11" "${x264[@]}" -crf 18
         transform_gt "$name" "$(python3 -c 'print(352/768)')" 0.5 1 ;;
    [0-9]*x[0-9]*)
      w="${name%x*}"; h="${name#*x}"
      encode "$name" -vf "scale=$w:$h" "${x264[@]}" -crf 18
      transform_gt "$name" "$(python3 -c "print($w/768)")" "$(python3 -c "print($h/576)")" 1 ;;
    5fps) encode "$name" -vf "select='not(mod(n\,2))',setpts=N/(5*TB)" -r 5 "${x264[@]}" -crf 18
          transform_gt "$name" 1 1 2 ;;
    20fps) encode "$name" -vf "minterpolate=fps=20:mi_mode=mci" "${x264[@]}" -crf 18
           doubled_gt "$name" ;;
    crf20) encode "$name" "${x264[@]}" -crf 20; transform_gt "$name" 1 1 1 ;;
    crf32) encode "$name" "${x264[@]}" -crf 32; transform_gt "$name" 1 1 1 ;;
    gray) encode "$name" -vf "format=gray" -c:v libx264 -preset veryfast -pix_fmt gray -crf 18
          transform_gt "$name" 1 1 1 ;;
    *) echo "make-variants: unknown variant '$name'" >&2; exit 2 ;;
  esac
done
