#!/usr/bin/env bash
# Thread schedules on a shared machine (issue 21, item 10): the wall time of one tuning command
# on 1 thread and on the default threads (all cores), side by side in alternation, while
# COMPETITORS busy-loop processes (each a shell spinning on one core) compete for the cores;
# prints every time and the medians. Builds are compared by naming several (each is run in turn).
# Usage:
#   bench/busy_competitor.sh [COMPETITORS=1] [REPEATS=5] BUILD [BUILD ...] [-- fopid_tune flags]
# Default flags: --scenario all --optimizer crs2 --budget 2000 (a lone candidate a batch).
set -euo pipefail
competitors=${1:-1}
repeats=${2:-5}
shift 2 || shift $# || true
builds=()
while (($# > 0)) && [ "$1" != "--" ]; do builds+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
flags=("$@")
((${#flags[@]} > 0)) || flags=(--scenario all --optimizer crs2 --budget 2000)
((${#builds[@]} > 0)) || builds=(build)
out=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  rm -rf "$out"
}
trap cleanup EXIT
for _ in $(seq 1 "$competitors"); do
  sh -c 'while :; do :; done' &
  pids+=($!)
done
for _ in $(seq 1 "$repeats"); do
  for b in "${!builds[@]}"; do
    for threads in 1 0; do
      start=$(date +%s.%N)
      "${builds[$b]}/fopid_tune" "${flags[@]}" --threads "$threads" --quiet --out "$out/r.json" > /dev/null
      end=$(date +%s.%N)
      awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f\n", b - a }' >> "$out/$b-$threads.txt"
    done
  done
done
echo "fopid_tune ${flags[*]}, $competitors busy-loop competitor(s), $(nproc) cores, $repeats runs each"
for b in "${!builds[@]}"; do
  for threads in 1 0; do
    label=$([ "$threads" = 1 ] && echo "1 thread" || echo "all cores")
    sorted=$(sort -g "$out/$b-$threads.txt")
    median=$(echo "$sorted" | sed -n "$(( (repeats + 1) / 2 ))p")
    printf '%-28s %-10s median %6.2f s   (%s)\n' "${builds[$b]}" "$label" "$median" "$(echo $sorted)"
  done
done
