#!/usr/bin/env bash
# Indexes an archive in N shards with GNU parallel, on this machine or over
# SSH, then merges the shard indexes into one.
#
#   samples/cluster/parallel.sh [options] OUT.db INPUT...
#     -n, --shards N       how many shards (default: the number of CPUs)
#     -j, --jobs J         shards at once on each machine (default: N locally, 1 per CPU over SSH)
#     -w, --work DIR       where the shard indexes are written (default: OUT.db's folder/OUT.shards);
#                          a local disk: SQLite must not be written over NFS
#     -S, --sshlogin LIST  run the shards on these machines (GNU parallel's --sshlogin, e.g.
#                          "4/node1,4/node2"); every machine must see the INPUTs at the same
#                          absolute paths and have vidx on its PATH. Each shard index is
#                          written on that machine's local disk (under --remote-work) and
#                          copied back here when the shard ends.
#     --remote-work DIR    the shards' folder on the remote machines (default: /tmp/vidx-shards)
#     --retries R          run a failed shard again up to R times (it resumes; default 1)
#     --                   the rest is passed to every `vidx index` (e.g. --model, --camera)
#
# Each shard is `vidx index INPUT... --shard K/N --db shard-K.db`: the same K/N
# always gives the same videos, so a retried shard resumes where it stopped.
# Environment: VIDX (the vidx binary, default: vidx on PATH).
set -euo pipefail

VIDX=${VIDX:-vidx}
shards=""
jobs=""
work=""
sshlogin=""
remote_work=/tmp/vidx-shards
retries=1
extra=()
positional=()
while [ $# -gt 0 ]; do
  case "$1" in
    -n|--shards) shards=$2; shift 2 ;;
    -j|--jobs) jobs=$2; shift 2 ;;
    -w|--work) work=$2; shift 2 ;;
    -S|--sshlogin) sshlogin=$2; shift 2 ;;
    --remote-work) remote_work=$2; shift 2 ;;
    --retries) retries=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "parallel.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) positional+=("$1"); shift ;;
  esac
done
if [ ${#positional[@]} -lt 2 ]; then
  echo "usage: parallel.sh [options] OUT.db INPUT... (see --help)" >&2
  exit 2
fi
if ! parallel --version 2>/dev/null | grep -q "GNU parallel"; then
  echo "parallel.sh: GNU parallel is not installed (Debian: apt-get install parallel)" >&2
  exit 1
fi
out=${positional[0]}
inputs=()
for p in "${positional[@]:1}"; do
  # Absolute paths: every shard, here or remote, must expand the same list.
  case "$p" in /*) inputs+=("$p") ;; *) inputs+=("$PWD/$p") ;; esac
done
shards=${shards:-$(nproc)}
work=${work:-$(dirname "$out")/$(basename "$out" .db).shards}
mkdir -p "$work"

# One quoted word per argument, for the command line parallel runs (through a
# shell, possibly remote).
quote() { printf '%q ' "$@"; }
q() { printf '%q' "$1"; }
args="$(quote "${inputs[@]}") --no-progress -q $(quote "${extra[@]+"${extra[@]}"}")"

SECONDS=0
status=0
if [ -z "$sshlogin" ]; then
  seq 0 $((shards - 1)) | parallel --will-cite --line-buffer -j "${jobs:-$shards}" --retries "$retries" \
    --joblog "$work/joblog.txt" \
    "$(q "$VIDX") index $args --shard {}/$shards --db $(q "$work")/shard-{}.db" || status=$?
else
  # The shard index is written on the remote machine's local disk and brought
  # back (--return) into $work when the shard ends; --cleanup removes it there.
  (cd "$work" && seq 0 $((shards - 1)) | parallel --will-cite --line-buffer -S "$sshlogin" ${jobs:+-j "$jobs"} \
    --retries "$retries" --joblog joblog.txt --workdir "$remote_work" --return shard-{}.db --cleanup \
    "$(q "$VIDX") index $args --shard {}/$shards --db shard-{}.db") || status=$?
fi
echo "parallel.sh: $shards shards indexed in ${SECONDS} s (parallel exit status $status)" >&2

# `vidx index` exits 1 when some video failed (it is recorded as failed in
# the shard); the shard index is still merged.
found=()
for k in $(seq 0 $((shards - 1))); do
  [ -f "$work/shard-$k.db" ] && found+=("$work/shard-$k.db")
done
if [ ${#found[@]} -eq 0 ]; then
  echo "parallel.sh: no shard index was written" >&2
  exit 1
fi
"$VIDX" merge "$out" "${found[@]}"
if [ ${#found[@]} -lt "$shards" ]; then
  echo "parallel.sh: only ${#found[@]} of $shards shards were written; run the same command again to finish" >&2
  exit 1
fi
exit $(( status > 0 ? 1 : 0 ))
