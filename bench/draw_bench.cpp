// What a draw of the uncertainty set costs to make, beside one evaluation of the five scenarios
// (simulate_bench): the plant parameters of a draw, one pose-noise value on its own (what a
// simulator lane would compute on the fly), and the noise buffers of a whole draw (every sample
// and channel of the five scenarios, made once per draw and shared by every candidate).
// Run: build/draw_bench (see bench/README.md).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "fopid/model/draw.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/risk.hpp"

namespace {

const fopid::UncertaintySet& default_set() {
  static const fopid::UncertaintySet set = fopid::resolve_uncertainty("default");
  return set;
}

const std::vector<fopid::Scenario>& paper_scenarios() {
  static const std::vector<fopid::Scenario> scenarios = fopid::resolve_scenarios("all");
  return scenarios;
}

// The plant, the extra disturbance and the noise key of one scenario's draw.
void BM_DrawScenario(benchmark::State& state) {
  const fopid::Scenario& circle = paper_scenarios()[0];
  std::uint64_t index = 0;
  for (auto _ : state) {
    const fopid::ScenarioDraw d = fopid::draw_scenario(default_set(), circle, {1, fopid::DrawStream::training, index++});
    benchmark::DoNotOptimize(d.plant.mass_kg);
  }
}
BENCHMARK(BM_DrawScenario);

// One noise value computed on its own, n(k, c).
void BM_PoseNoiseValue(benchmark::State& state) {
  const fopid::ScenarioDraw d = fopid::draw_scenario(default_set(), paper_scenarios()[1], {1, fopid::DrawStream::training, 0});
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.pose_noise.at(k % 1130, k % 3));
    ++k;
  }
  state.counters["values_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PoseNoiseValue);

// A whole draw of the five scenarios: every scenario's draw and its noise buffer
// (3 channels x 3460 samples = 10 380 values).
void BM_WholeDrawWithNoiseBuffers(benchmark::State& state) {
  std::vector<std::vector<double>> buffers;
  for (const fopid::Scenario& s : paper_scenarios()) buffers.emplace_back(3 * s.sample_count());
  std::uint64_t index = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < paper_scenarios().size(); ++i) {
      const fopid::ScenarioDraw d =
          fopid::draw_scenario(default_set(), paper_scenarios()[i], {1, fopid::DrawStream::validation, index});
      d.pose_noise.fill(buffers[i]);
      benchmark::DoNotOptimize(buffers[i].data());
    }
    ++index;
  }
  state.counters["draws_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WholeDrawWithNoiseBuffers)->Unit(benchmark::kMicrosecond);

// The held-out summary (mean, p50, p90, CVaR90, worst) of 1000 draw costs.
void BM_SummaryOf1000Costs(benchmark::State& state) {
  std::vector<double> costs(1000);
  for (std::size_t i = 0; i < costs.size(); ++i) costs[i] = 50.0 + static_cast<double>((i * 7919) % 1000) * 0.1;
  for (auto _ : state) benchmark::DoNotOptimize(fopid::summarize_costs(costs).cvar90);
}
BENCHMARK(BM_SummaryOf1000Costs)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
