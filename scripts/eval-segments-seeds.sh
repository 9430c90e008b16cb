#!/usr/bin/env bash
# Action-segment accuracy over several composite sets: runs
# scripts/eval-segments.sh once per set seed (each seed renders 4 other
# scenes, with other takes and looks, and trains its own evaluation model on
# the takes its scenes do not play), then prints one row per seed and the
# micro-averaged precision, recall and F1 over all of them, per class too.
# One set has 51 ground-truth segments, so one segment moves its F1 by about
# 0.02; four sets make a difference of 0.03 mean something.
#
# Usage: scripts/eval-segments-seeds.sh [WORK] [-- extra options for vidx index]
#   WORK     work folder (default ./data/composite-seeds); seed N goes to WORK/seed-N
#   SEEDS    the set seeds (default "1 2 3 4")
#   JOBS     seeds evaluated at once (default 2; each index run uses the cores it finds)
#   RESCORE, RERENDER, TRAIN_ARGS, VIDX_BUILD, VIDX_DATA: as for scripts/eval-segments.sh
# Prints Markdown on stdout; each seed's own table is in WORK/seed-N/result.md.
set -euo pipefail
work="${1:-data/composite-seeds}"
shift || true
[ "${1:-}" = "--" ] && shift
here="$(cd "$(dirname "$0")" && pwd)"
seeds="${SEEDS:-1 2 3 4}"
jobs="${JOBS:-2}"
mkdir -p "$work"

running=0
status=0
for seed in $seeds; do
  mkdir -p "$work/seed-$seed"
  ( SET_SEED="$seed" "$here/eval-segments.sh" "$work/seed-$seed" -- "$@" >"$work/seed-$seed/result.md" 2>&1 ||
    { echo "seed $seed failed; see $work/seed-$seed/result.md and its logs" >&2; exit 1; } ) &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || status=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
[ "$status" = 0 ] || exit 1

python3 - "$work" $seeds <<'EOF'
import glob, json, sys
work, seeds = sys.argv[1], sys.argv[2:]
def f1(t, g, n):
    return 2 * t / (g + n) if g + n else 0.0
print("| set seed | GT | found | TP | precision | recall | F1 |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
total = {"num_gt": 0, "num_pred": 0, "tp": 0}
per_label = {}
for seed in seeds:
    row = {"num_gt": 0, "num_pred": 0, "tp": 0}
    for path in sorted(glob.glob(f"{work}/seed-{seed}/composite-*/eval_segments.json")):
        r = json.load(open(path))
        for k in row:
            row[k] += int(r[k])
        for key, value in r.items():
            parts = key.split(".")
            if len(parts) == 2 and parts[1] in row:
                per_label.setdefault(parts[0], {"num_gt": 0, "num_pred": 0, "tp": 0})[parts[1]] += int(value)
    for k in row:
        total[k] += row[k]
    g, n, t = row["num_gt"], row["num_pred"], row["tp"]
    print(f"| {seed} | {g} | {n} | {t} | {t / n if n else 0:.3f} | {t / g if g else 0:.3f} | {f1(t, g, n):.3f} |")
g, n, t = total["num_gt"], total["num_pred"], total["tp"]
print(f"| **all (micro)** | {g} | {n} | {t} | {t / n if n else 0:.3f} | {t / g if g else 0:.3f} | **{f1(t, g, n):.3f}** |")
print()
print("| label | GT | found | TP | precision | recall | F1 |")
print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
for label in sorted(per_label):
    c = per_label[label]
    g, n, t = c["num_gt"], c["num_pred"], c["tp"]
    print(f"| {label} | {g} | {n} | {t} | {t / n if n else 0:.3f} | {t / g if g else 0:.3f} | {f1(t, g, n):.3f} |")
EOF
