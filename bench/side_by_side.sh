#!/usr/bin/env bash
# The simulator and batch benchmarks of two builds, run alternately (REPS rounds, so that a change
# in the machine's load hits both alike); prints the median CPU time of each benchmark per build.
# Usage: bench/side_by_side.sh OLD_BUILD NEW_BUILD [REPS=5]
set -euo pipefail
old=$1
new=$2
reps=${3:-5}
filter_sim='five_scenarios(_batch8)?/(gl|gl_short|oustaloup)(/horizon_x1)?$'
filter_batch='batch/(gl|gl_blocked_100_25)/candidates:40/threads:1'
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq 1 "$reps"); do
  for label in old new; do
    build=$([ "$label" = old ] && echo "$old" || echo "$new")
    # Console lines "name  real unit  cpu unit  iterations ...": kept as "name cpu unit".
    for bench in "simulate_bench:$filter_sim" "tuning_bench:$filter_batch"; do
      "$build/${bench%%:*}" --benchmark_filter="${bench#*:}" --benchmark_min_time=0.3 2>/dev/null |
        awk '$3 ~ /^(ns|us|ms|s)$/ && $5 == $3 { print $1, $4, $5 }' >> "$out/$label.txt"
    done
  done
done
# Each benchmark's CPU times sorted, then the median.
for label in old new; do
  echo "## $label: $([ "$label" = old ] && echo "$old" || echo "$new") (median CPU time of $reps rounds)"
  sort -k1,1 -k2,2g "$out/$label.txt" | awk '
    function flush() { if (n) { m = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2;
                       printf "  %-58s %10.3f %s\n", name, m, unit } }
    { if ($1 != name) { flush(); name = $1; n = 0 } v[++n] = $2; unit = $3 }
    END { flush() }'
done
