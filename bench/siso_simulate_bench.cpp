// One set-point evaluation of a transfer-function loop (docs/plants.md): Padula and Visioli's FOPDT
// cell τ = 0.5 (e^{−s}/(s + 1)) at its default grid, 4 000 steps, under a FOPID whose integral and
// derivative are both fractional (full-memory sums), alone and in lock-step groups of 4 and 8; and,
// for scale, the series form (two full-memory sums) and the fluid tank (a fractional plant, one
// more). Issue 23's bar: <= 1 ms a candidate in lock-step batches on one core.
//
//   taskset -c 1 build/siso_simulate_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string_view>
#include <vector>

#include "fopid/model/builtin_plants.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/sim/simulate.hpp"

namespace {

using fopid::ParameterVector;
using fopid::SisoControllerForm;

const fopid::CompiledSisoScenario& scenario(const char* plant) {
  static const fopid::CompiledSisoScenario fopdt(
      fopid::make_siso_scenario(*fopid::builtin_plant("padula_visioli_tau05"), fopid::SisoTask::setpoint));
  static const fopid::CompiledSisoScenario tank(
      fopid::make_siso_scenario(*fopid::builtin_plant("fluid_tank"), fopid::SisoTask::setpoint, 300.0));
  return std::string_view(plant) == "fopdt" ? fopdt : tank;
}

// `count` candidates around `base` (each its own kernels, as in a population).
std::vector<ParameterVector> candidates(const ParameterVector& base, std::size_t count) {
  std::vector<ParameterVector> out(count, base);
  for (std::size_t i = 0; i < count; ++i) out[i][0] *= 1.0 + 0.01 * static_cast<double>(i);
  return out;
}

void run(benchmark::State& state, const char* plant, SisoControllerForm form, const ParameterVector& base) {
  const fopid::CompiledSisoScenario& s = scenario(plant);
  fopid::SisoOptions options;
  options.controller.form = form;
  const auto count = static_cast<std::size_t>(state.range(0));
  const std::vector<ParameterVector> gains = candidates(base, count);
  std::vector<fopid::SisoResult> results(count);
  for (auto _ : state) {
    fopid::simulate_siso_batch(s, gains, options, results);
    benchmark::DoNotOptimize(results.data());
  }
  state.counters["steps"] = static_cast<double>(s.samples() - 1);
  state.counters["us_per_candidate"] = benchmark::Counter(static_cast<double>(state.iterations() * count) * 1e-6,
                                                          benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_FopdtFopid(benchmark::State& state) {
  run(state, "fopdt", SisoControllerForm::fopid, {0.6, 0.5, 0.3, 0.9, 0.7});
}
void BM_FopdtFopidSeries(benchmark::State& state) {
  run(state, "fopdt", SisoControllerForm::fopid_series, {0.9, 1.3, 0.35, 1.1, 10});
}
void BM_TankFopid(benchmark::State& state) {
  run(state, "tank", SisoControllerForm::fopid, {-0.002934, 0.0103, 0.05335, 0.9, 0.5});
}

BENCHMARK(BM_FopdtFopid)->Arg(1)->Arg(4)->Arg(static_cast<int64_t>(fopid::kSimulationLanes))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FopdtFopidSeries)->Arg(1)->Arg(static_cast<int64_t>(fopid::kSimulationLanes))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TankFopid)->Arg(1)->Arg(static_cast<int64_t>(fopid::kSimulationLanes))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
