#!/usr/bin/env bash
# Wall time of the main job, `fopid_tune --scenario all --budget 4000` (one optimiser, defaults),
# over RUNS runs (default 5); prints every time and the median. Usage:
#   bench/whole_run.sh [BUILD_DIR=build] [RUNS=5] [extra fopid_tune flags...]
set -euo pipefail
build=${1:-build}
runs=${2:-5}
shift 2 || shift $# || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
times=()
for i in $(seq 1 "$runs"); do
  start=$(date +%s.%N)
  "$build/fopid_tune" --scenario all --budget 4000 --quiet --out "$out/r.json" "$@" > /dev/null
  end=$(date +%s.%N)
  times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')")
done
sorted=$(printf '%s\n' "${times[@]}" | sort -g)
median=$(echo "$sorted" | sed -n "$(( (runs + 1) / 2 ))p")
echo "runs: ${times[*]}"
printf 'median wall time: %.3f s\n' "$median"
