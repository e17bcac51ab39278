#!/usr/bin/env bash
# Every figure of bench/README.md, in one run (about 7 minutes on the 2-core machine).
# Usage: bench/run_all.sh [BUILD_DIR=build]. Run it on a quiet machine: the figures are medians,
# but two cores shared with anything else are not two cores.
set -euo pipefail
build=${1:-build}
here=$(dirname "$0")
echo "## machine"; nproc; grep -m1 "model name" /proc/cpuinfo; uptime
echo "## one evaluation, one core"
"$build/simulate_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.2 2>/dev/null | grep median
echo "## batches, 1 and 2 threads"
"$build/tuning_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.2 2>/dev/null | grep median
echo "## the strict JSON reader against nlohmann's parser"
"$build/json_parse_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  2>/dev/null | grep median
echo "## draws of the default uncertainty set"
"$build/draw_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_min_time=0.2 2>/dev/null | grep median
echo "## long horizons: the online FFT convolution against the direct sum, one core"
"$build/online_convolution_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_enable_random_interleaving=true 2>/dev/null | grep median
echo "## loop margins, one analysis"
"$build/loop_margins_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>/dev/null | grep median
echo "## accuracy of the fractional operators"
"$build/fractional_tradeoff_bench"
echo "## study statistics"
"$build/study_statistics_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  2>/dev/null | grep median
echo "## the main job"
"$here/whole_run.sh" "$build" 5
