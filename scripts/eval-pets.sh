#!/usr/bin/env bash
# Tracking accuracy on PETS 2009 S2.L1 for every pedestrian model, against both
# ground truths, computed by vidx itself (`vidx index` + `vidx eval tracks`).
# Usage: scripts/eval-pets.sh [VIDX] [SHARED_DATA]   -> a Markdown table on stdout
set -euo pipefail
vidx="${1:-build/cli/vidx}"
data="${2:-../shared/data/pets09-s2l1}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
camera="$data/calibration/View_001.xml"
echo "| model | options | ground truth | HOTA | MOTA | IDF1 | MOTP | IDSW | FP | FN |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
run() {
  local name="$1"; shift
  local db="$work/$name.db"
  "$vidx" index "$data/vtest.avi" --db "$db" -q "$@" >/dev/null
  for gt in gt gt_cropped; do
    "$vidx" eval tracks --db "$db" --gt "$data/gt/$gt.txt" --json |
      python3 -c "import json,sys; m=json.load(sys.stdin); print('| %s | %s | %s.txt | %.1f | %.1f | %.1f | %.1f | %d | %d | %d |' % ('$name', '${*:-default}'.replace('--tracker.',''), '$gt', 100*m['hota'], 100*m['mota'], 100*m['idf1'], 100*m['motp'], m['id_switches'], m['fp'], m['fn']))"
  done
}
run 3d3d --camera "$camera"
run 3d3d-causal --camera "$camera" --preset causal
run 2d3d --camera "$camera" --tracker.pedestrian.model 2d3d
run 2d2d --camera "$camera" --tracker.pedestrian.model 2d2d
run 3d3d-knn --camera "$camera" --tracker.background.method knn
run 3d3d-mog2 --camera "$camera" --tracker.background.method mog2
run no-camera
