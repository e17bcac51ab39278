// Micro-benchmarks of the simulator: one scenario, and the five-scenario set that is one
// evaluation, per fractional operator. Run: build/simulate_bench (see bench/README.md).
#include <benchmark/benchmark.h>

#include <vector>

#include "fopid/scenario.hpp"
#include "fopid/simulate.hpp"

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

void register_all() {
  for (const FractionalMethod method :
       {FractionalMethod::gl, FractionalMethod::gl_short, FractionalMethod::oustaloup}) {
    const std::string name(fopid::to_string(method));
    benchmark::RegisterBenchmark(("five_scenarios/" + name).c_str(), BM_FiveScenarios, method)
        ->Unit(benchmark::kMicrosecond);
    for (std::size_t i = 0; i < fopid::paper_scenario_ids().size(); ++i) {
      benchmark::RegisterBenchmark(("scenario/" + name + "/" + fopid::paper_scenario_ids()[i]).c_str(),
                                   BM_Scenario, i, method)
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
