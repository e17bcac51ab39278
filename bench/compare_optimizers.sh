#!/usr/bin/env bash
# Median best cost over 11 seeds for each optimiser at the same budget, seeds and problem
# (issue: "the EA must earn its place"). Usage:
#   bench/compare_optimizers.sh [BUILD_DIR] [extra fopid_tune flags...]
# Prints one line per optimiser: name, median best cost, and the 11 costs.
set -euo pipefail
build=${1:-build}
shift || true
tool="$build/fopid_tune"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for optimizer in ea crs2 isres; do
  costs=()
  for seed in $(seq 1 11); do
    "$tool" --scenario all --budget 4000 --optimizer "$optimizer" --seed "$seed" --quiet \
      --out "$work/$optimizer-$seed.json" "$@" > /dev/null
    costs+=("$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['runs'][0]['best_cost'])" "$work/$optimizer-$seed.json")")
  done
  median=$(printf '%s\n' "${costs[@]}" | sort -g | sed -n 6p)
  echo "$optimizer median $median costs ${costs[*]}"
done
