#!/usr/bin/env bash
# Regenerates results/benchmarks/ (issue 24; docs/benchmarks.md): published FOPID tuning results
# reproduced with fopid_tune and tuned against on their own terms.
#   padula_visioli.json, .md   Padula and Visioli (2011): the 16 rule cells, their IAE and Ms, and
#                              our series FOPID, parallel FOPID and PID under the rule's own Ms, and
#                              the robust variant (±20 % on K, T, L; held-out CVaR90 of rule, nominal
#                              optimum and robust optimum on the same draws)
#   figures/                   step/load responses and Bode plots of rule vs ours for four cells
#   frequency_specs.json, .md  the fluid tank and DC servo designs for a crossover, a phase margin
#                              and a flat phase: published, ours (tune --crossover), an integer one
# Run from a built tree (cmake --build build --target fopid_tune padula_visioli_cells); the figures need gnuplot.
# FOPID_TUNE=path/to/fopid_tune picks another build; BUDGET=N the evaluations of each `tuned`
# series FOPID (default 4000), SIDE_BUDGET=M of the others (default 2000); JOBS=J the cells run at
# once (default 2); ROBUST_BUDGET=B the evaluations of each robust tune (default 1000; 0: none),
# ROBUST_SAMPLES=S its training draws (default 32), ROBUST_VALIDATE=V the held-out draws (default 500).
set -euo pipefail
cd "$(dirname "$0")/.."
tool=${FOPID_TUNE:-build/fopid_tune}
cells=${PADULA_VISIOLI_CELLS:-$(dirname "$tool")/padula_visioli_cells}
python=${PYTHON:-/usr/bin/python3}
mkdir -p results/benchmarks
"$python" scripts/benchmarks/padula_visioli.py "$tool" "$cells" \
  results/benchmarks/padula_visioli.json results/benchmarks/padula_visioli.md \
  --budget "${BUDGET:-4000}" --side-budget "${SIDE_BUDGET:-2000}" --jobs "${JOBS:-2}" \
  --robust-budget "${ROBUST_BUDGET:-1000}" --robust-samples "${ROBUST_SAMPLES:-32}" --robust-validate "${ROBUST_VALIDATE:-500}"
# Rule vs ours (nominal and robust) for four cells: responses and Bode plots from `plot --plant`'s data.
"$python" scripts/benchmarks/padula_visioli_figures.py "$tool" results/benchmarks/padula_visioli.json \
  results/benchmarks/figures
# The frequency-domain specification designs (fluid tank, DC servo): published, ours, integer.
"$python" scripts/benchmarks/frequency_specs.py "$tool" \
  results/benchmarks/frequency_specs.json results/benchmarks/frequency_specs.md --budget "${SPEC_BUDGET:-20000}"
# MATLAB pidtune's PI and PIDF on 1/(s + 1)^3: at the same crossover and margin, least IAE at their Ms.
"$python" scripts/benchmarks/pidtune.py "$tool" results/benchmarks/pidtune.json results/benchmarks/pidtune.md \
  --budget "${SIDE_BUDGET:-2000}"
