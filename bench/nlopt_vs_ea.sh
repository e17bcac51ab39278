#!/usr/bin/env bash
# Wall time of one NLopt run against the EA's at the same budget (issue 9, item 12): runs
# `fopid_tune --scenario all --budget 4000 --threads 2` with --optimizer ea and with
# --optimizer NLOPT alternately, RUNS times each; prints every time, the medians and their ratio.
# Usage: bench/nlopt_vs_ea.sh [BUILD_DIR=build] [RUNS=5] [NLOPT=crs2] [extra fopid_tune flags...]
set -euo pipefail
build=${1:-build}
runs=${2:-5}
nlopt=${3:-crs2}
shift 3 || shift $# || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A times
for i in $(seq 1 "$runs"); do
  for optimizer in ea "$nlopt"; do
    start=$(date +%s.%N)
    "$build/fopid_tune" --scenario all --budget 4000 --threads 2 --optimizer "$optimizer" --quiet \
      --out "$out/r.json" "$@" > /dev/null
    end=$(date +%s.%N)
    times[$optimizer]+="$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }') "
  done
done
median() { printf '%s\n' $1 | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
ea=$(median "${times[ea]}")
other=$(median "${times[$nlopt]}")
echo "ea runs: ${times[ea]}"
echo "$nlopt runs: ${times[$nlopt]}"
awk -v e="$ea" -v o="$other" -v n="$nlopt" 'BEGIN { printf "median wall time: ea %.3f s, %s %.3f s, ratio %.2f\n", e, n, o, o / e }'
