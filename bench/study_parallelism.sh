#!/usr/bin/env bash
# How a study's runs share the threads: the same runs (OPTIMIZERS x SEEDS at BUDGET on every
# scenario) as one `study --threads T` (P = min(T, runs) runs at once, T / P threads each) and as
# a loop of `tune --threads T` runs one after the other (all T threads on each run's batches).
# Alternates the two REPS times, so that a change in the machine's load hits both alike; prints
# the median wall time of each.
# Usage: bench/study_parallelism.sh BUILD [THREADS=2] [REPS=3] [OPTIMIZERS=ea,crs2] [SEEDS=2] [BUDGET=1000]
set -euo pipefail
build=$1
threads=${2:-2}
reps=${3:-3}
optimizers=${4:-ea,crs2}
seeds=${5:-2}
budget=${6:-1000}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
seconds() { local start end; start=$(date +%s.%N); "$@" > /dev/null 2>&1; end=$(date +%s.%N); echo "$end - $start" | bc; }
for i in $(seq 1 "$reps"); do
  seconds "$build/fopid_tune" study --scenario all --optimizer "$optimizers" --seeds "$seeds" --budget "$budget" \
    --threads "$threads" --quiet --out "$out/study.json" >> "$out/study.txt"
  loop() {
    for optimizer in ${optimizers//,/ }; do
      for seed in $(seq 1 "$seeds"); do
        "$build/fopid_tune" --scenario all --optimizer "$optimizer" --seed "$seed" --budget "$budget" \
          --threads "$threads" --quiet --out "$out/tune.json"
      done
    done
  }
  seconds loop >> "$out/tune.txt"
done
median() { sort -g "$1" | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "study --threads $threads (runs in parallel): $(median "$out/study.txt") s"
echo "tune loop --threads $threads (batches in parallel): $(median "$out/tune.txt") s"
