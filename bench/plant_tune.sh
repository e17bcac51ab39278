#!/usr/bin/env bash
# Wall time of 4000-evaluation tuning runs on plants (issue 23's bar: <= 5 s on the 2-core
# machine), over RUNS runs each (default 3); prints every time and the median of each job:
#   lag_pi      the README's PI on 1/(s+1)^3 for least IAE at Ms <= 1.4
#   lag_pi_free the same without the Ms constraint (the simulations alone)
#   tank_fopid  the README's FOPID on the fluid tank (full-memory fractional terms, dead time), Ms <= 1.4
# Usage: bench/plant_tune.sh [BUILD_DIR=build] [RUNS=3] [extra fopid_tune flags, e.g. --threads 1]
set -euo pipefail
build=${1:-build}
runs=${2:-3}
shift 2 || shift $# || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A jobs=(
  [lag_pi]="--plant 1/(s+1)^3 --fix Kd=0,a=1,b=1 --max-sensitivity 1.4"
  [lag_pi_free]="--plant 1/(s+1)^3 --fix Kd=0,a=1,b=1"
  [tank_fopid]="--plant 66.16*exp(-1.93*s)/(12.72*s^0.5+1) --horizon 300 --bounds Kp=-0.01:0.05,Ki=0:0.05,Kd=0:0.2,a=0.5:1.5,b=0.1:0.9 --max-sensitivity 1.4"
)
for name in lag_pi lag_pi_free tank_fopid; do
  times=()
  for i in $(seq 1 "$runs"); do
    start=$(date +%s.%N)
    # shellcheck disable=SC2086  # the job's flags are words
    "$build/fopid_tune" tune ${jobs[$name]} --budget 4000 --seed 1 --quiet --out "$out/r.json" "$@" > /dev/null
    end=$(date +%s.%N)
    times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')")
  done
  sorted=$(printf '%s\n' "${times[@]}" | sort -g)
  median=$(echo "$sorted" | sed -n "$(( (runs + 1) / 2 ))p")
  printf '%-12s runs: %s  median %.3f s\n' "$name" "${times[*]}" "$median"
done
