#!/usr/bin/env bash
# The simulator and batch benchmarks of two or more builds, run alternately (REPS rounds, so that
# a change in the machine's load hits them alike); prints the median CPU time of each benchmark
# per build.
# Usage: bench/side_by_side.sh BUILD BUILD [BUILD ...] [REPS=5]   (a last argument that is a
# whole number is REPS)
set -euo pipefail
builds=("$@")
reps=5
last=${builds[-1]}
if [[ $last =~ ^[0-9]+$ ]]; then
  reps=$last
  unset 'builds[-1]'
fi
if ((${#builds[@]} < 2)); then
  echo "usage: bench/side_by_side.sh BUILD BUILD [BUILD ...] [REPS=5]" >&2
  exit 2
fi
filter_sim='five_scenarios(_batch8)?/(gl|gl_short|oustaloup)(/horizon_x1)?$'
filter_batch='batch/(gl|gl_blocked_100_25)/candidates:40/threads:1'
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq 1 "$reps"); do
  for b in "${!builds[@]}"; do
    # Console lines "name  real unit  cpu unit  iterations ...": kept as "name cpu unit".
    for bench in "simulate_bench:$filter_sim" "tuning_bench:$filter_batch"; do
      "${builds[$b]}/${bench%%:*}" --benchmark_filter="${bench#*:}" --benchmark_min_time=0.3 2>/dev/null |
        awk '$3 ~ /^(ns|us|ms|s)$/ && $5 == $3 { print $1, $4, $5 }' >> "$out/$b.txt"
    done
  done
done
# Each benchmark's CPU times sorted, then the median.
for b in "${!builds[@]}"; do
  echo "## ${builds[$b]} (median CPU time of $reps rounds)"
  sort -k1,1 -k2,2g "$out/$b.txt" | awk '
    function flush() { if (n) { m = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2;
                       printf "  %-58s %10.3f %s\n", name, m, unit } }
    { if ($1 != name) { flush(); name = $1; n = 0 } v[++n] = $2; unit = $3 }
    END { flush() }'
done
