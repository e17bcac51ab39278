#!/usr/bin/env bash
# Wall time of 4000-evaluation tuning runs on plants (issue 23's bar: <= 5 s on the 2-core
# machine), over RUNS runs each (default 3); prints every time and the median of each job:
#   lag_pi      the README's PI on 1/(s+1)^3 for least IAE at Ms <= 1.4
#   lag_pi_free the same without the Ms constraint (the simulations alone)
#   tank_fopid  the README's FOPID on the fluid tank (full-memory fractional terms, dead time), Ms <= 1.4
# Usage: [JOBS="tank_fopid ..."] bench/plant_tune.sh [BUILD_DIRS=build] [RUNS=3] [extra fopid_tune flags, e.g. --threads 1]
# BUILD_DIRS may be several builds separated by commas (e.g. a build of main and this one): their
# runs alternate, so that both see the same load, and each gets its median.
set -euo pipefail
IFS=, read -r -a builds <<< "${1:-build}"
runs=${2:-3}
shift 2 || shift $# || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A jobs=(
  [lag_pi]="--plant 1/(s+1)^3 --fix Kd=0,a=1,b=1 --max-sensitivity 1.4"
  [lag_pi_free]="--plant 1/(s+1)^3 --fix Kd=0,a=1,b=1"
  [tank_fopid]="--plant 66.16*exp(-1.93*s)/(12.72*s^0.5+1) --horizon 300 --bounds Kp=-0.01:0.05,Ki=0:0.05,Kd=0:0.2,a=0.5:1.5,b=0.1:0.9 --max-sensitivity 1.4"
)
for name in ${JOBS:-lag_pi lag_pi_free tank_fopid}; do
  declare -A times=()
  for _ in $(seq 1 "$runs"); do
    for b in "${builds[@]}"; do
      start=$(date +%s.%N)
      # shellcheck disable=SC2086  # the job's flags are words
      "$b/fopid_tune" tune ${jobs[$name]} --budget 4000 --seed 1 --quiet --out "$out/r.json" "$@" > /dev/null
      end=$(date +%s.%N)
      times[$b]="${times[$b]:-} $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')"
    done
  done
  for b in "${builds[@]}"; do
    # shellcheck disable=SC2086  # the times are words
    sorted=$(printf '%s\n' ${times[$b]} | sort -g)
    median=$(echo "$sorted" | sed -n "$(( (runs + 1) / 2 ))p")
    printf '%-12s %-24s runs:%s  median %.3f s\n' "$name" "$b" "${times[$b]}" "$median"
  done
  unset times
done
