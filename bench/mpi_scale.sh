#!/usr/bin/env bash
# Wall time of one tuning job as 1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1 thread
# (mpirun), run alternately REPS rounds so that the machine's load hits all three alike; prints
# each layout's median and the traffic line of the 2-rank run.
# Usage: bench/mpi_scale.sh [BUILD_DIR=build] [REPS=3] [fopid_tune tune flags...]
#   default job: --scenario all --budget 2000 --seed 1 (the nominal job)
set -euo pipefail
build=${1:-build}
reps=${2:-3}
shift 2 || shift $# || true
job=("$@")
if [ ${#job[@]} -eq 0 ]; then job=(--scenario all --budget 2000 --seed 1); fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {  # label, command...
  local label=$1
  shift
  local start end
  start=$(date +%s.%N)
  "$@" > /dev/null 2> "$out/$label.err"
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f\n", b - a }' >> "$out/$label.times"
}
for i in $(seq 1 "$reps"); do
  run 1x1 "$build/fopid_tune" "${job[@]}" --threads 1 --out "$out/a.json"
  run 1x2 "$build/fopid_tune" "${job[@]}" --threads 2 --out "$out/b.json"
  run 2x1 mpirun -q -np 2 "$build/fopid_tune" "${job[@]}" --threads 1 --out "$out/c.json"
done
for label in 1x1 1x2 2x1; do
  median=$(sort -g "$out/$label.times" | sed -n "$(( (reps + 1) / 2 ))p")
  echo "$label (ranks x threads): $(tr '\n' ' ' < "$out/$label.times")-> median $median s"
done
grep '^mpi:' "$out/2x1.err" || true
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
