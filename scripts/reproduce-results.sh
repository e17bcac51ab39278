#!/usr/bin/env bash
# Regenerates everything committed under results/ (run from a built tree: scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
tool=build/fopid_tune
# Table 1 without a torque limit (the paper's setting) and with tau_max = 0.5 N m per wheel.
"$tool" --scenario all --budget 4000 --optimizer all --quiet \
  --out results/table1.json --markdown results/table1.md
"$tool" --scenario all --budget 4000 --optimizer all --quiet --tau-max 0.5 \
  --out results/table1_tau_max_0.5.json --markdown results/table1_tau_max_0.5.md
# Closed-loop traces and metrics of the paper's gains and of our optima.
"$tool" simulate --scenario all --gains paper --out results/simulate/paper > /dev/null
"$tool" simulate --scenario all --gains results/table1.json --out results/simulate/optimum > /dev/null
"$tool" simulate --scenario all --gains results/table1_tau_max_0.5.json --tau-max 0.5 \
  --out results/simulate/optimum_tau_max_0.5 > /dev/null
