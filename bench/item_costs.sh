#!/usr/bin/env bash
# The time of one work item of the MPI evaluator (8 lanes in lock-step on one scenario, one
# thread), per scenario, in CPU time (user + system: a loaded machine stretches wall time, not
# this): `fopid_tune eval` answers LINES lines, minus the time of one line (start-up).
#   nominal: a line is a batch of 8 candidates (a quarter of them diverging): one item a scenario;
#   robust:  a line is one candidate (the 8 of the nominal batch in turn) on the 8 training draws
#            of --uncertainty default (--samples 8): again one item a scenario, the items of a
#            robust batch (a candidate on 8 consecutive draws).
# Usage: bench/item_costs.sh [BUILD_DIR=build] [LINES=100] [nominal|robust]
set -euo pipefail
build=${1:-build}
lines=${2:-100}
kind=${3:-nominal}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
candidates=()
for i in 0 1 2 3 4 5 6 7; do
  if [ $((i % 4)) -eq 3 ]; then candidates+=("{\"Kp\": $((150 + i)), \"Ki\": 150, \"Kd\": 0, \"a\": 1.9, \"b\": 0}")
  else candidates+=("{\"Kp\": $((2 + i)).5, \"Ki\": 0.0$i, \"Kd\": $((1 + i)).3, \"a\": 0.6$i, \"b\": 0.2}"); fi
done
flags=()
if [ "$kind" = robust ]; then
  flags=(--uncertainty default --samples 8)
  line() { echo "${candidates[$(($1 % 8))]}"; }
else
  batch="[$(IFS=,; echo "${candidates[*]}")]"
  line() { echo "$batch"; }
fi
line 0 > "$out/one"
for i in $(seq 1 "$lines"); do line "$i"; done > "$out/many"
for scenario in circle s_shape lemniscate line line_disturbed; do
  t() {  # CPU seconds
    /usr/bin/time -f "%U %S" -o "$out/time" "$build/fopid_tune" eval --scenario "$scenario" \
      --threads 1 "${flags[@]}" < "$1" > /dev/null
    awk '{ printf "%.3f", $1 + $2 }' "$out/time"
  }
  one=$(t "$out/one")
  many=$(t "$out/many")
  awk -v s="$scenario" -v a="$one" -v b="$many" -v n="$lines" \
    'BEGIN { printf "%-15s %.3f ms an item\n", s, (b - a) / (n - 1) * 1e3 }'
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
