#!/usr/bin/env bash
# Action-segment accuracy on the composite scenes (synth/composite_scene.h):
# renders the default set of 4 scenes, trains an evaluation model on the
# mocap-bandai takes the scenes do NOT play (--mocap.exclude_files, from each
# scene.json), indexes the 4 videos with the PETS09 camera, and scores the
# segments with `vidx eval segments` (tIoU >= 0.5, same person, same label;
# unknown segments are not scored).
# Every scene is a rendering of real motion capture, not real video.
#
# Usage: scripts/eval-segments.sh [WORK] [-- extra options for vidx index]
#   WORK         work folder (default ./data/composite); scenes are re-rendered
#                unless WORK/composite-4/scene.json exists and RERENDER is unset
#   VIDX_BUILD   build folder with cli/vidx and tools/vidx_composite_dev (default ./build; the tool
#                is built here with -DVIDX_BUILD_DEV_TOOLS=ON when it is missing)
#   VIDX_DATA    shared data folder (default ../shared/data)
#   RESCORE=1    keep WORK/index.db's tracks and only re-run recognition (vidx rescore)
#   KEEP_MODEL=1 reuse WORK/eval.vidxmodel when it exists, but track again (tracker options)
#   SET_SEED     seed of the default set (default 1; another seed = other takes and looks, a held-out check)
#   TRAIN_ARGS   extra options for `vidx train` (default: the cameras, classifier and features below)
# Prints a Markdown table on stdout; logs and JSON results stay in WORK.
set -euo pipefail
work="${1:-data/composite}"
shift || true
[ "${1:-}" = "--" ] && shift
build="${VIDX_BUILD:-build}"
data="${VIDX_DATA:-../shared/data}"
vidx="$build/cli/vidx"
dev="$build/tools/vidx_composite_dev"
mocap="$data/mocap-bandai"
camera="$data/pets09-s2l1/calibration/View_001.xml"
labels="walk,run,wave-right-hand,wave-both-hands,bow,raise-up-both-hands,walk-back"
scenes="composite-1 composite-2 composite-3 composite-4"
mkdir -p "$work"
if [ ! -x "$dev" ]; then
  echo "eval-segments: building the scene renderer (-DVIDX_BUILD_DEV_TOOLS=ON in $build)" >&2
  cmake -S . -B "$build" -DVIDX_BUILD_DEV_TOOLS=ON >/dev/null
  cmake --build "$build" -j2 --target vidx_composite_dev >/dev/null
fi

t0=$(date +%s.%N)
if [ -n "${RERENDER:-}" ] || [ ! -f "$work/composite-4/scene.json" ]; then
  "$dev" --set --set-seed "${SET_SEED:-1}" --out "$work" --mocap "$mocap" --plate "$data/pets09-s2l1/vtest.avi" >"$work/render.log"
fi
t1=$(date +%s.%N)

# The takes every scene plays, relative to the mocap folder (as index.csv).
exclude=$(python3 -c '
import json, sys
files = set()
for path in sys.argv[1:]:
    for person in json.load(open(path))["people"]:
        files.update(t["bvh"] for t in person["takes"])
print(",".join(sorted(files)))' $(for s in $scenes; do echo "$work/$s/scene.json"; done))
model="$work/eval.vidxmodel"
# The evaluation recipe (each choice measured in docs/experiments/):
# - two renderings per take, the camera 10 degrees above the side view (the
#   PETS09 camera looks down on the people);
# - --preset gestures: classifier MAD (thesis §4.2.3.2) over each label's 8
#   nearest references (steadier than MD, more specific than the mean over
#   all references), optical-flow channels beside |M - I| (the flow keeps the
#   speed and direction of a motion), reference manifolds of every second
#   frame (half the cost, the same F1);
# - wave-both-hands clips from the start of their takes, which begin by
#   raising both arms.
train_args="${TRAIN_ARGS---mocap.variants_per_take 2 --mocap.view_elevations_deg 10 --preset gestures --mocap.start_window_labels wave-both-hands}"
if [ -z "${RESCORE:-}${KEEP_MODEL:-}" ] || [ ! -f "$model" ]; then
  "$vidx" train "$mocap" --mocap.labels "$labels" --mocap.fps 25 --mocap.exclude_files "$exclude" \
    $train_args -o "$model" --force --no-db >"$work/train.log" 2>&1
fi
t2=$(date +%s.%N)

db="$work/index.db"
if [ -n "${RESCORE:-}" ] && [ -f "$db" ]; then
  "$vidx" rescore --db "$db" --model "$model" -q --no-progress "$@" >"$work/index.log" 2>&1
else
  rm -f "$db" "$db-wal" "$db-shm"
  "$vidx" index $(for s in $scenes; do echo "$work/$s/video.avi"; done) --db "$db" --camera "$camera" \
    --model "$model" -q --no-progress "$@" >"$work/index.log" 2>&1
fi
t3=$(date +%s.%N)

for s in $scenes; do
  "$vidx" eval segments --db "$db" --video "$s/video.avi" --gt "$work/$s/gt_segments.csv" \
    --gt-tracks "$work/$s/gt_tracks.txt" --json >"$work/$s/eval_segments.json"
done

python3 - "$work" $scenes <<'EOF'
import json, sys
work, scenes = sys.argv[1], sys.argv[2:]
results = {s: json.load(open(f"{work}/{s}/eval_segments.json")) for s in scenes}
print("| scene | GT | found | TP | precision | recall | F1 | mean tIoU |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
tot = {"num_gt": 0, "num_pred": 0, "tp": 0}
for s, r in results.items():
    for k in tot: tot[k] += int(r[k])
    print(f"| {s} | {int(r['num_gt'])} | {int(r['num_pred'])} | {int(r['tp'])} | {r['precision']:.3f} | "
          f"{r['recall']:.3f} | {r['f1']:.3f} | {r['mean_tiou']:.3f} |")
p = tot["tp"] / tot["num_pred"] if tot["num_pred"] else 0.0
rc = tot["tp"] / tot["num_gt"] if tot["num_gt"] else 0.0
f1 = 2 * tot["tp"] / (tot["num_gt"] + tot["num_pred"]) if tot["num_gt"] + tot["num_pred"] else 0.0
print(f"| **all (micro)** | {tot['num_gt']} | {tot['num_pred']} | {tot['tp']} | {p:.3f} | {rc:.3f} | **{f1:.3f}** | |")
print()
labels = sorted({k.split(".")[0] for r in results.values() for k in r if k.endswith(".num_gt")})
print("| label | GT | found | TP | precision | recall | F1 |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
for label in labels:
    g = sum(int(r.get(f"{label}.num_gt", 0)) for r in results.values())
    n = sum(int(r.get(f"{label}.num_pred", 0)) for r in results.values())
    t = sum(int(r.get(f"{label}.tp", 0)) for r in results.values())
    print(f"| {label} | {g} | {n} | {t} | {t / n if n else 0:.3f} | {t / g if g else 0:.3f} | "
          f"{2 * t / (g + n) if g + n else 0:.3f} |")
EOF
python3 -c "import sys; t=[float(x) for x in sys.argv[1:]]; print(f'\nrender {t[1]-t[0]:.0f} s, train {t[2]-t[1]:.0f} s, index {t[3]-t[2]:.0f} s')" "$t0" "$t1" "$t2" "$t3"
