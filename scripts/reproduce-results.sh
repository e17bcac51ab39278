#!/usr/bin/env bash
# Regenerates everything committed under results/ (run from a built tree: scripts/build.sh):
# Table 1 (results/table1*.json, .md) for the paper's controller and for the offset point
# (results/offset_point*.json, .md), the gains to deploy (results/deployable.json, .md: tune
# --deployable, beside the nominal and robust optima), the tracking-effort Pareto front (results/pareto.json), the
# traces (results/simulate/), the stability analyses (results/analysis/: loop margins and
# long-horizon probes), the figures (results/figures/, PNG) and the report (results/README.md).
#   scripts/reproduce-results.sh                 everything
#   scripts/reproduce-results.sh --report-only   only the figures and the report, from the
#                                                result files already there
#   scripts/reproduce-results.sh --robust-only   only the robust Table 1 (it validates the two
#                                                nominal results already there) and the gains to
#                                                deploy, then the report
# Every result file, analysis and metrics file records the deployability verdict of its gains.
# FOPID_TUNE=path/to/fopid_tune picks another build of the program (default build/fopid_tune).
set -euo pipefail
cd "$(dirname "$0")/.."
tool=${FOPID_TUNE:-build/fopid_tune}
report_only=false
robust_only=false
case "${1:-}" in
  --report-only) report_only=true ;;
  --robust-only) robust_only=true ;;
  "") ;;
  *) echo "usage: $0 [--report-only | --robust-only]" >&2; exit 2 ;;
esac

if [ "$report_only" = false ] && [ "$robust_only" = false ]; then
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
  # Table 1 for the offset-point controller (docs/model.md §9, look-ahead 0.2 m), without and with the limit.
  "$tool" --scenario all --budget 4000 --optimizer all --quiet --controller offset_point \
    --out results/offset_point.json --markdown results/offset_point.md
  "$tool" --scenario all --budget 4000 --optimizer all --quiet --controller offset_point --tau-max 0.5 \
    --out results/offset_point_tau_max_0.5.json --markdown results/offset_point_tau_max_0.5.md
  # Loop margins and 3600 s probes of the paper's gains, both nominal optima and the offset-point optima.
  mkdir -p results/analysis
  "$tool" analyze --gains paper --out results/analysis/paper.json > /dev/null
  "$tool" analyze --gains results/table1.json --out results/analysis/optimum.json > /dev/null
  "$tool" analyze --gains results/table1_tau_max_0.5.json --tau-max 0.5 \
    --out results/analysis/optimum_tau_max_0.5.json > /dev/null
  "$tool" analyze --gains results/offset_point.json --controller offset_point \
    --out results/analysis/offset_point.json > /dev/null
  "$tool" analyze --gains results/offset_point_tau_max_0.5.json --controller offset_point --tau-max 0.5 \
    --out results/analysis/offset_point_tau_max_0.5.json > /dev/null
  # The tracking-effort Pareto front (issue 13, item 5): IAE and control effort minimised together
  # by NSGA-II, started from the best IAE of an EA run on the same problem (4000 evaluations each),
  # with the paper's gains and both single-objective optima placed beside it.
  "$tool" --scenario all --budget 4000 --objectives iae,effort --optimizer ea,nsga2 --quiet \
    --reference-gains results/table1.json --reference-gains results/table1_tau_max_0.5.json \
    --out results/pareto.json --markdown results/pareto.md
fi
if [ "$report_only" = false ]; then
  # The robust Table 1 (issue 10): tuned on 16 draws of the default uncertainty set (docs/model.md
  # section 7), judged on 1000 held-out draws beside the paper's gains and both nominal optima.
  "$tool" --scenario all --budget 4000 --uncertainty default --quiet \
    --validate-gains results/table1.json --validate-gains results/table1_tau_max_0.5.json \
    --out results/table1_robust.json --markdown results/table1_robust.md
  # Every held-out draw's cost of the robust optimum, and the summary.
  "$tool" simulate --scenario all --uncertainty default --draws 1000 --gains results/table1_robust.json \
    --out results/simulate/robust_draws > /dev/null
  # Gains to deploy (issue 20, item 4; docs/deploying.md): the offset point tuned on the default
  # uncertainty set with the verdict's checks as constraints, its 1000 held-out draws scoring the
  # paper's gains (under the paper's law), the nominal optimum and the robust optimum beside it.
  "$tool" --scenario all --budget 4000 --deployable --quiet \
    --validate-gains results/table1.json --validate-gains results/table1_robust.json \
    --out results/deployable.json --markdown results/deployable.md
  # Its loop margins and 3600 s probes, with the law and limit it records.
  "$tool" analyze --gains results/deployable.json --out results/analysis/deployable.json > /dev/null
fi

# The figures of both results, re-simulated from the result files (PNG only: the SVGs and the
# gnuplot script with its data, which `fopid_tune plot` also leaves, are not committed, nor the
# manifest that lists them).
rm -rf results/figures
for result in table1 table1_tau_max_0.5 table1_robust deployable offset_point offset_point_tau_max_0.5 pareto; do
  "$tool" plot "results/$result.json" --out "results/figures/$result" --format png > /dev/null
  rm -rf "results/figures/$result/data" "results/figures/$result/plots.gp" \
    "results/figures/$result/.fopid_tune-plot-files"
done
# The report: Table 1, per-scenario costs and errors, the comparison with the paper, the figures.
# The gains to deploy lead; then the paper's Table 1 reproduced.
"$tool" report results/deployable.json results/table1.json results/table1_tau_max_0.5.json results/table1_robust.json \
  results/offset_point.json results/offset_point_tau_max_0.5.json \
  results/analysis/paper.json results/analysis/optimum.json results/analysis/optimum_tau_max_0.5.json \
  results/analysis/offset_point.json results/analysis/offset_point_tau_max_0.5.json \
  results/analysis/deployable.json results/pareto.json --figures results/figures --out results/README.md > /dev/null
# The optimiser and controller-structure studies (results/study/) are a separate, longer job:
# scripts/reproduce-study.sh (4 studies of 15 seeds each, 2 h 12 min here with the machine shared).
