#!/usr/bin/env bash
# The cost of sharding on one machine: the same videos indexed by one
# `vidx index`, and by samples/cluster/parallel.sh with 1, 2 and 4 local
# shards (one process each, --jobs 1), then merged. Prints a Markdown table
# with the wall time, the CPU time of all processes, the merge's share and the
# load average of the machine before and after each run (other work on a
# shared machine shows there).
#
#   scripts/bench-shards.sh [-b BUILD_DIR] [-- VIDX_INDEX_ARGS...] VIDEO...
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build
if [ "${1:-}" = "-b" ]; then build=$2; shift 2; fi
extra=()
if [ "${1:-}" = "--" ]; then
  shift
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do extra+=("$1"); shift; done
  shift
fi
[ $# -ge 1 ] || { echo "usage: bench-shards.sh [-b BUILD] [-- ARGS... --] VIDEO..." >&2; exit 2; }
vidx=$build/cli/vidx
work=$(mktemp -d "${TMPDIR:-/tmp}/vidx-bench-shards.XXXXXX")
trap 'rm -rf "$work"' EXIT
load() { cut -d' ' -f1 /proc/loadavg; }

# Runs "$@" and prints "wall cpu" in seconds (CPU: user + system of it and its children).
measure() {
  local t0 t1 c0 c1 me=$BASHPID
  c0=$(awk '{print $14 + $15 + $16 + $17}' /proc/$me/stat)
  t0=$(date +%s.%N)
  "$@" >"$work/log" 2>&1 || { cat "$work/log" >&2; return 1; }
  t1=$(date +%s.%N)
  c1=$(awk '{print $14 + $15 + $16 + $17}' /proc/$me/stat)
  awk -v t0="$t0" -v t1="$t1" -v c0="$c0" -v c1="$c1" -v hz="$(getconf CLK_TCK)" \
    'BEGIN { printf "%.1f %.1f\n", t1 - t0, (c1 - c0) / hz }'
}

echo "| run | processes | wall s | CPU s | merge s | load before → after |"
echo "| --- | ---: | ---: | ---: | ---: | --- |"
before=$(load)
read -r wall cpu < <(measure "$vidx" index "$@" --db "$work/single.db" --jobs 1 --no-progress -q "${extra[@]+"${extra[@]}"}")
echo "| vidx index --jobs 1 | 1 | $wall | $cpu | - | $before → $(load) |"
before=$(load)
read -r wall cpu < <(measure "$vidx" index "$@" --db "$work/jobs2.db" --jobs 2 --no-progress -q "${extra[@]+"${extra[@]}"}")
echo "| vidx index --jobs 2 | 1 | $wall | $cpu | - | $before → $(load) |"
for n in 1 2 4; do
  before=$(load)
  read -r wall cpu < <(measure env VIDX="$vidx" "$here/samples/cluster/parallel.sh" -n "$n" -j "$n" \
    -w "$work/shards-$n" "$work/merged-$n.db" "$@" -- "${extra[@]+"${extra[@]}"}")
  after=$(load)
  read -r merge _ < <(measure "$vidx" merge "$work/remerge-$n.db" "$work/shards-$n"/shard-*.db)
  echo "| parallel.sh -n $n | $n | $wall | $cpu | $merge | $before → $after |"
done
echo
echo "$(nproc) CPUs; $(date -u +%Y-%m-%dT%H:%MZ); videos: $*"
