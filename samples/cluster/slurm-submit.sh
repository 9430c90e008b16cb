#!/usr/bin/env bash
# Submits vidx on Slurm: an array of N shard tasks and a merge job that runs
# when they have all ended (afterany: a shard with a failed video still counts).
#
#   samples/cluster/slurm-submit.sh [-n N] [--wait] [-- SBATCH_ARGS...] OUT.db RESULTS_DIR INPUT...
#
# OUT.db and RESULTS_DIR must be on storage every node sees; the SQLite files
# are written on the nodes' local disks (see vidx-array.sbatch). --wait: return
# when the merge job has ended, with its exit code.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
n=4
wait_flag=()
sbatch_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    -n|--shards) n=$2; shift 2 ;;
    --wait) wait_flag=(--wait); shift ;;
    --) shift; while [ $# -gt 0 ] && [ "$1" != "--" ]; do sbatch_args+=("$1"); shift; done; [ $# -gt 0 ] && shift ;;
    *) break ;;
  esac
done
out=${1:?usage: slurm-submit.sh [-n N] [--wait] OUT.db RESULTS_DIR INPUT...}
results=${2:?}
shift 2
array=$(sbatch --parsable "${sbatch_args[@]+"${sbatch_args[@]}"}" --array=0-$((n - 1)) \
  "$here/vidx-array.sbatch" "$results" "$@")
echo "shards: job $array (array 0-$((n - 1)))"
merge=$(sbatch --parsable "${sbatch_args[@]+"${sbatch_args[@]}"}" "${wait_flag[@]+"${wait_flag[@]}"}" \
  --job-name=vidx-merge --dependency="afterany:${array%%;*}" \
  --export=ALL,VIDX_MERGE_OUT="$out" "$here/vidx-array.sbatch" "$results")
echo "merge: job ${merge%%;*}"
