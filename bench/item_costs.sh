#!/usr/bin/env bash
# The time of one work item of the MPI evaluator (8 candidates in lock-step on one scenario, one
# thread), per scenario, in CPU time (user + system: a loaded machine stretches wall time, not
# this): `fopid_tune eval` answers LINES batches of 8 candidates (a quarter of them diverging),
# minus the time of one batch (start-up).
# Usage: bench/item_costs.sh [BUILD_DIR=build] [LINES=100]
set -euo pipefail
build=${1:-build}
lines=${2:-100}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
batch='['
for i in 0 1 2 3 4 5 6 7; do
  if [ $((i % 4)) -eq 3 ]; then g="{\"Kp\": $((150 + i)), \"Ki\": 150, \"Kd\": 0, \"a\": 1.9, \"b\": 0}"
  else g="{\"Kp\": $((2 + i)).5, \"Ki\": 0.0$i, \"Kd\": $((1 + i)).3, \"a\": 0.6$i, \"b\": 0.2}"; fi
  batch+="$g"; [ $i -lt 7 ] && batch+=', '
done
batch+=']'
echo "$batch" > "$out/one"
for i in $(seq 1 "$lines"); do echo "$batch"; done > "$out/many"
for scenario in circle s_shape lemniscate line line_disturbed; do
  t() {  # CPU seconds
    /usr/bin/time -f "%U %S" -o "$out/time" "$build/fopid_tune" eval --scenario "$scenario" \
      --threads 1 < "$1" > /dev/null
    awk '{ printf "%.3f", $1 + $2 }' "$out/time"
  }
  one=$(t "$out/one")
  many=$(t "$out/many")
  awk -v s="$scenario" -v a="$one" -v b="$many" -v n="$lines" \
    'BEGIN { printf "%-15s %.3f ms an item\n", s, (b - a) / (n - 1) * 1e3 }'
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
