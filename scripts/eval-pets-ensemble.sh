#!/usr/bin/env bash
# Tracking accuracy on PETS 2009 S2.L1 (3d3d, gt.txt) as the mean of five runs
# whose Kalman noise is perturbed a little: the defaults, measurement sigma
# 0.035 and 0.04 person heights (2.8 and 3.2 px at 576 lines), acceleration
# variance 0.45 and 0.55 (m/s^2)^2. One run's IDF1 moves by up to 10 points
# under such a change, so compare trackers on the mean.
# Usage: scripts/eval-pets-ensemble.sh [VIDX] [SHARED_DATA] [-- extra options for vidx index]
#   -> a Markdown table on stdout: one row per run, then the mean
set -euo pipefail
vidx="${1:-build/cli/vidx}"
data="${2:-../shared/data/pets09-s2l1}"
shift $(( $# < 2 ? $# : 2 ))
[ "${1:-}" = "--" ] && shift
for f in "$data/vtest.avi" "$data/gt/gt.txt" "$data/calibration/View_001.xml"; do
  [ -f "$f" ] || { echo "eval-pets-ensemble: missing $f" >&2; exit 1; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "| measurement_sigma_person_h | acceleration_variance_m | HOTA | MOTA | IDF1 | IDSW |"
echo "| ---: | ---: | ---: | ---: | ---: | ---: |"
for run in "0.0375 0.5" "0.035 0.5" "0.04 0.5" "0.0375 0.45" "0.0375 0.55"; do
  read -r sigma accel <<<"$run"
  db="$work/run.db"
  rm -f "$db" "$db-wal" "$db-shm"
  "$vidx" index "$data/vtest.avi" --db "$db" -q --no-progress --model none --camera "$data/calibration/View_001.xml" \
    --tracker.pedestrian.dynamics.measurement_sigma_person_h "$sigma" --tracker.pedestrian.dynamics.acceleration_variance_m "$accel" "$@" \
    >/dev/null
  "$vidx" eval tracks --db "$db" --gt "$data/gt/gt.txt" --json |
    python3 -c "import json,sys; m=json.load(sys.stdin); print('| $sigma | $accel | %.1f | %.1f | %.1f | %d |' % (100*m['hota'], 100*m['mota'], 100*m['idf1'], m['id_switches']))"
done | tee "$work/rows.md"
python3 - "$work/rows.md" <<'EOF'
import sys
rows = [[float(c) for c in line.strip().strip("|").split("|")[2:6]] for line in open(sys.argv[1])]
mean = [sum(r[i] for r in rows) / len(rows) for i in range(4)]
print(f"| **mean of {len(rows)}** | | **{mean[0]:.1f}** | **{mean[1]:.1f}** | **{mean[2]:.1f}** | {mean[3]:.1f} |")
EOF
