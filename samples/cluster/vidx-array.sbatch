#!/usr/bin/env bash
#SBATCH --job-name=vidx
#SBATCH --cpus-per-task=1
#SBATCH --output=vidx-%A_%a.out
# vidx on Slurm: one array task per shard, then a merge job that depends on
# the array. Submit both with slurm-submit.sh, or by hand:
#
#   jid=$(sbatch --parsable --array=0-7 vidx-array.sbatch /shared/vidx/shards /nfs/videos)
#   sbatch --dependency=afterany:$jid --export=ALL,VIDX_MERGE_OUT=/shared/vidx/archive.db \
#     vidx-array.sbatch /shared/vidx/shards
#
# Arguments: RESULTS_DIR INPUT...  (RESULTS_DIR: a folder every node sees, e.g. on NFS)
# Environment:
#   VIDX             the vidx binary (default: vidx on PATH)
#   VIDX_INDEX_ARGS  more arguments for every `vidx index` (e.g. "--model none")
#   VIDX_LOCAL_DIR   a node-local folder for the SQLite files (default: $TMPDIR or /tmp)
#   VIDX_MERGE_OUT   set: this job is the merge; the merged index is written there
#
# SQLite files are only ever written on the node's local disk: a shard index
# is built locally and copied to RESULTS_DIR (copy, then rename) when its task
# ends; the merge copies the shards to local disk, merges there and copies the
# result back. A task that is re-run starts from its earlier copy and skips
# the videos already done (`--shard K/N` always gives the same videos).
set -euo pipefail

VIDX=${VIDX:-vidx}
results=${1:?usage: vidx-array.sbatch RESULTS_DIR INPUT...}
shift
local_root=${VIDX_LOCAL_DIR:-${TMPDIR:-/tmp}}
mkdir -p "$results"

# Copies a closed SQLite file to shared storage in one piece: a partial copy
# is never seen under the final name.
publish() { cp "$1" "$2.part.$$" && mv -f "$2.part.$$" "$2"; }

if [ -n "${VIDX_MERGE_OUT:-}" ]; then
  local_dir=$(mktemp -d "$local_root/vidx-merge.XXXXXX")
  trap 'rm -rf "$local_dir"' EXIT
  out_local="$local_dir/$(basename "$VIDX_MERGE_OUT")"
  [ -f "$VIDX_MERGE_OUT" ] && cp "$VIDX_MERGE_OUT" "$out_local"
  shards=()
  for s in "$results"/shard-*.db; do
    [ -f "$s" ] || continue
    cp "$s" "$local_dir/"
    shards+=("$local_dir/$(basename "$s")")
  done
  if [ ${#shards[@]} -eq 0 ]; then
    echo "vidx-array: no shard index in $results" >&2
    exit 1
  fi
  "$VIDX" merge "$out_local" "${shards[@]}"
  publish "$out_local" "$VIDX_MERGE_OUT"
  echo "vidx-array: merged ${#shards[@]} shards into $VIDX_MERGE_OUT"
  exit 0
fi

k=${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-N-1 (or set VIDX_MERGE_OUT)}
n=${SLURM_ARRAY_TASK_COUNT:?}
local_dir="$local_root/vidx-${SLURM_ARRAY_JOB_ID:-$$}-$k"
mkdir -p "$local_dir"
trap 'rm -rf "$local_dir"' EXIT
db="$local_dir/shard-$k.db"
[ -f "$results/shard-$k.db" ] && cp "$results/shard-$k.db" "$db"   # Resume an earlier attempt.
rc=0
# shellcheck disable=SC2086  # VIDX_INDEX_ARGS is a list of words.
"$VIDX" index "$@" ${VIDX_INDEX_ARGS:-} --shard "$k/$n" --db "$db" --no-progress -q || rc=$?
# Exit 1: some video failed and is recorded as failed; the shard is still published.
if [ "$rc" -le 1 ] || [ "$rc" -eq 130 ]; then publish "$db" "$results/shard-$k.db"; fi
exit "$rc"
