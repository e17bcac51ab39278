#!/usr/bin/env bash
# Wall and CPU time of one tuning job as 1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1
# thread (mpirun), run alternately REPS rounds so that the machine's load hits all three alike;
# prints each layout's wall times with their median, the median CPU time (user + system, all
# processes: a loaded machine stretches wall time, hardly this), for 2 x 1 each rank's median CPU
# time, the traffic line of the 2-rank run and the load average before and after.
# Usage: bench/mpi_scale.sh [BUILD_DIR=build] [REPS=3] [fopid_tune tune flags...]
#   default job: --scenario all --budget 2000 --seed 1 (the nominal job)
#   the robust job: bench/mpi_scale.sh build 3 --scenario all --budget 1000 --seed 1 \
#     --uncertainty default --samples 16 --validate 1000
set -euo pipefail
build=${1:-build}
reps=${2:-3}
shift 2 || shift $# || true
job=("$@")
if [ ${#job[@]} -eq 0 ]; then job=(--scenario all --budget 2000 --seed 1); fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
run() {  # label, command...
  local label=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$@" > /dev/null 2> "$out/$label.err"
  awk '{ printf "%.3f\n", $1 }' "$out/time" >> "$out/$label.times"
  awk '{ printf "%.3f\n", $2 + $3 }' "$out/time" >> "$out/$label.cpu"
}
for i in $(seq 1 "$reps"); do
  run 1x1 "$build/fopid_tune" "${job[@]}" --threads 1 --out "$out/a.json"
  run 1x2 "$build/fopid_tune" "${job[@]}" --threads 2 --out "$out/b.json"
  # Each rank of the 2-rank run times itself too, so that the split of the work shows.
  run 2x1 mpirun -q -np 2 sh -c '/usr/bin/time -f "%U %S" -o "$0.$OMPI_COMM_WORLD_RANK" "$@"' "$out/rank" \
    "$build/fopid_tune" "${job[@]}" --threads 1 --out "$out/c.json"
  for r in 0 1; do awk '{ printf "%.3f\n", $1 + $2 }' "$out/rank.$r" >> "$out/rank$r.cpu"; done
done
median() { sort -g "$1" | sed -n "$(( (reps + 1) / 2 ))p"; }
for label in 1x1 1x2 2x1; do
  echo "$label (ranks x threads): wall $(tr '\n' ' ' < "$out/$label.times")-> median $(median "$out/$label.times") s;" \
    "CPU median $(median "$out/$label.cpu") s"
done
echo "2x1 CPU a rank (median): rank 0 $(median "$out/rank0.cpu") s, rank 1 $(median "$out/rank1.cpu") s"
grep '^mpi:' "$out/2x1.err" || true
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
