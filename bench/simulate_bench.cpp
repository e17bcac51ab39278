// Micro-benchmarks of the simulator: one scenario, and the five-scenario set that is one
// evaluation, per fractional operator. Run: build/simulate_bench (see bench/README.md).
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_support.hpp"
#include "fopid/analysis/probe.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace {

using fopid::FractionalMethod;

fopid::SimOptions options_for(FractionalMethod method) {
  fopid::SimOptions options;
  options.fractional.method = method;
  return options;
}

const std::vector<fopid::CompiledScenario>& paper_set() {
  static const std::vector<fopid::CompiledScenario> set = [] {
    std::vector<fopid::CompiledScenario> out;
    for (const std::string& id : fopid::paper_scenario_ids()) out.emplace_back(fopid::builtin_scenario(id));
    return out;
  }();
  return set;
}

void BM_Scenario(benchmark::State& state, std::size_t index, FractionalMethod method) {
  const fopid::CompiledScenario& scenario = paper_set()[index];
  const fopid::SimOptions options = options_for(method);
  const fopid::Gains gains = fopid::paper_optimal_gains();
  for (auto _ : state) benchmark::DoNotOptimize(fopid::simulate(scenario, gains, options).cost);
  state.SetLabel(scenario.scenario().id);
}

// One evaluation: the five paper scenarios with the paper's gains, on one core.
void BM_FiveScenarios(benchmark::State& state, FractionalMethod method) {
  const fopid::SimOptions options = options_for(method);
  const fopid::Gains gains = fopid::paper_optimal_gains();
  for (auto _ : state) {
    double total = 0.0;
    for (const auto& scenario : paper_set()) total += fopid::simulate(scenario, gains, options).cost;
    benchmark::DoNotOptimize(total);
  }
  state.counters["evaluations_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                           benchmark::Counter::kIsRate);
}

// Scenarios with every horizon multiplied by `factor`.
std::vector<fopid::CompiledScenario> stretched_set(int factor) {
  std::vector<fopid::CompiledScenario> out;
  for (const std::string& id : fopid::paper_scenario_ids()) {
    fopid::Scenario s = fopid::builtin_scenario(id);
    s.horizon_s *= factor;
    out.emplace_back(s);
  }
  return out;
}

// Eight candidates in lock-step (the tuner's path), reported per evaluation; `factor` stretches
// every horizon, to show how the cost grows with it.
void BM_FiveScenariosBatch(benchmark::State& state, FractionalMethod method, int factor) {
  const std::vector<fopid::CompiledScenario> set = stretched_set(factor);
  const fopid::SimOptions options = options_for(method);
  std::vector<fopid::Gains> gains(fopid::kSimulationLanes, fopid::paper_optimal_gains());
  for (std::size_t i = 0; i < gains.size(); ++i) gains[i].Kp += 0.1 * static_cast<double>(i);
  std::vector<fopid::SimResult> results(gains.size());
  for (auto _ : state) {
    for (const auto& scenario : set) fopid::simulate_batch(scenario, gains, options, results);
    benchmark::DoNotOptimize(results.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(gains.size()));
  state.counters["us_per_evaluation"] = benchmark::Counter(
      static_cast<double>(state.iterations() * gains.size()) * 1e-6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The long-horizon probe of one scenario (3600 s: 36 000 samples, the trace kept and fitted), as
// `fopid_tune analyze` runs it: full-memory GL by the FFT convolution (gl_fft), one gain set.
void BM_Probe(benchmark::State& state, const char* id, fopid::ControlStructure structure) {
  const fopid::Scenario scenario = fopid::builtin_scenario(id);
  fopid::SimOptions options;
  options.controller.structure = structure;
  const fopid::Gains gains =
      structure == fopid::ControlStructure::paper ? fopid::paper_optimal_gains() : fopid::Gains{4, 0.5, 4, 0.9, 0.8};
  for (auto _ : state) {
    benchmark::DoNotOptimize(fopid::probe_scenario(scenario, gains, options, {3600.0}).growth_rate_per_s);
  }
}

void register_all() {
  benchmark::RegisterBenchmark("probe_3600s/paper/line", BM_Probe, "line", fopid::ControlStructure::paper)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("probe_3600s/offset_point/line", BM_Probe, "line",
                               fopid::ControlStructure::offset_point)
      ->Unit(benchmark::kMillisecond);
  for (const FractionalMethod method : {FractionalMethod::gl, FractionalMethod::gl_fft, FractionalMethod::gl_short,
                                        FractionalMethod::oustaloup}) {
    const std::string name(fopid::to_string(method));
    benchmark::RegisterBenchmark(("five_scenarios/" + name).c_str(), BM_FiveScenarios, method)
        ->Unit(benchmark::kMicrosecond);
    for (int factor : {1, 2, 4}) {
      benchmark::RegisterBenchmark(("five_scenarios_batch8/" + name + "/horizon_x" + std::to_string(factor)).c_str(),
                                   BM_FiveScenariosBatch, method, factor)
          ->Unit(benchmark::kMillisecond);
    }
    for (std::size_t i = 0; i < fopid::paper_scenario_ids().size(); ++i) {
      benchmark::RegisterBenchmark(("scenario/" + name + "/" + fopid::paper_scenario_ids()[i]).c_str(),
                                   BM_Scenario, i, method)
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) { return fopid::bench::run_benchmarks(argc, argv, register_all); }
