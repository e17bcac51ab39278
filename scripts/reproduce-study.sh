#!/usr/bin/env bash
# Regenerates results/study/: the optimiser study (every optimiser, 15 seeds, budget 4000, with
# and without a torque limit of 0.5 N m), the controller-structure study (pid, fopid, pd_b, pi_a
# with the EA), the robust structure study (pid, fopid, pd_b on the robust objective of 16 draws
# of the default uncertainty set: 5 seeds, budget 2000), their IOHanalyzer CSVs, figures (PNG)
# and the report results/study/README.md.
# Run from a built tree (scripts/build.sh); scripts/reproduce-results.sh calls it.
#   scripts/reproduce-study.sh                 everything
#   scripts/reproduce-study.sh --report-only   only the figures and the report, from the study
#                                              files already there
# FOPID_TUNE=path/to/fopid_tune picks another build of the program (default build/fopid_tune).
set -euo pipefail
cd "$(dirname "$0")/.."
tool=${FOPID_TUNE:-build/fopid_tune}
report_only=false
case "${1:-}" in
  --report-only) report_only=true ;;
  "") ;;
  *) echo "usage: $0 [--report-only]" >&2; exit 2 ;;
esac
out=results/study
mkdir -p "$out"
studies="optimizers optimizers_tau_max_0.5 structures structures_tau_max_0.5 robust_structures"

if [ "$report_only" = false ]; then
  start=$(date +%s)
  common=(--scenario all --seeds 15 --seed-base 1 --budget 4000 --quiet)
  "$tool" study "${common[@]}" --optimizer all \
    --out "$out/optimizers.json" --csv "$out/optimizers.csv"
  "$tool" study "${common[@]}" --optimizer all --tau-max 0.5 \
    --out "$out/optimizers_tau_max_0.5.json" --csv "$out/optimizers_tau_max_0.5.csv"
  # Do the fractional orders pay? The integer PID, the PD^b and the PI^a against the FOPID.
  "$tool" study "${common[@]}" --optimizer ea --variants "pid:a=1,b=1;fopid:;pd_b:Ki=0,a=1;pi_a:Kd=0,b=1" \
    --out "$out/structures.json" --csv "$out/structures.csv"
  "$tool" study "${common[@]}" --optimizer ea --variants "pid:a=1,b=1;fopid:;pd_b:Ki=0,a=1;pi_a:Kd=0,b=1" \
    --tau-max 0.5 --out "$out/structures_tau_max_0.5.json" --csv "$out/structures_tau_max_0.5.csv"
  # Do they pay under +-20 % plant mismatch? Every run on the same 16 training draws (the draw
  # seed is --seed-base, 1), CVaR90; fewer seeds and a smaller budget: a run costs 16 times more.
  "$tool" study --scenario all --uncertainty default --variants "pid:a=1,b=1;fopid:;pd_b:Ki=0,a=1" \
    --seeds 5 --budget 2000 --samples 16 \
    --out "$out/robust_structures.json" --csv "$out/robust_structures.csv"
  echo "the studies took $(( $(date +%s) - start )) s of wall time" >&2
fi

# The figures (PNG only; the gnuplot script, its data and the manifest are not committed).
rm -rf "$out/figures"
files=()
for study in $studies; do
  "$tool" plot "$out/$study.json" --out "$out/figures/$study" --format png > /dev/null
  rm -rf "$out/figures/$study/data" "$out/figures/$study/study.gp" \
    "$out/figures/$study/.fopid_tune-study_plot-files"
  files+=("$out/$study.json")
done
"$tool" report "${files[@]}" --figures "$out/figures" --out "$out/README.md" > /dev/null
