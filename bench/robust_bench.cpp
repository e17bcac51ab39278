// Robust tuning's speed (issue 10, item 6): candidate×draw simulations per second of the Monte
// Carlo objective against nominal evaluations per second, side by side in one run, through the
// same lock-step batch and the same threads; and how to fill the lanes (one candidate on eight
// draws, or eight candidates on one draw). Run: build/robust_bench.
//
//   objective/nominal   TuningProblem::evaluate, 40 candidates of the box (an EA generation) on
//                       the five scenarios: evaluations_per_s.
//   objective/robust    the same batch on M = 16 training draws of the default set (CVaR90):
//                       simulations_per_s counts candidate×draw pairs (each five scenario runs,
//                       as one nominal evaluation is).
//   lanes/*             simulate_drawn_batch on s_shape, 8 candidates × 8 draws, grouped
//                       candidate-major (a group = 1 candidate on 8 draws: what TuningProblem
//                       does) or draw-major (a group = 8 candidates on 1 draw).
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_support.hpp"
#include "fopid/sim/drawn_scenario.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace {

constexpr std::size_t kCandidates = 40;

void BM_Objective(benchmark::State& state, bool robust) {
  const int threads = static_cast<int>(state.range(0));
  const auto samples = static_cast<std::int64_t>(state.range(1));
  const auto points = fopid::bench::candidates_in_box(kCandidates);
  std::vector<double> costs(kCandidates);
  const auto scenarios = fopid::resolve_scenarios("all");
  fopid::RobustSettings settings;
  settings.uncertainty = fopid::resolve_uncertainty("default");
  settings.samples = samples;
  std::unique_ptr<fopid::TuningProblem> problem =
      robust ? std::make_unique<fopid::TuningProblem>(scenarios, fopid::SimOptions{}, fopid::paper_bounds(),
                                                      1'000'000'000, threads, settings, 1)
             : std::make_unique<fopid::TuningProblem>(scenarios, fopid::SimOptions{}, fopid::paper_bounds(),
                                                      1'000'000'000, threads);
  for (auto _ : state) {
    problem->evaluate(points, costs);
    benchmark::DoNotOptimize(costs.data());
  }
  const double runs = static_cast<double>(state.iterations() * kCandidates) * static_cast<double>(robust ? samples : 1);
  state.counters[robust ? "simulations_per_s" : "evaluations_per_s"] =
      benchmark::Counter(runs, benchmark::Counter::kIsRate);
}

void BM_Lanes(benchmark::State& state, bool candidate_major) {
  const fopid::Scenario scenario = fopid::builtin_scenario("s_shape");
  const fopid::CompiledScenario compiled(scenario);
  const fopid::UncertaintySet set = fopid::resolve_uncertainty("default");
  constexpr std::size_t kSide = 8;
  std::vector<fopid::DrawnScenario> draws;
  for (std::size_t d = 0; d < kSide; ++d) {
    draws.emplace_back(compiled, fopid::draw_scenario(set, scenario, {1, fopid::DrawStream::training, d}));
  }
  const auto points = fopid::bench::candidates_in_box(kSide);
  std::vector<fopid::Gains> gains;
  std::vector<const fopid::DrawnScenario*> lanes;
  for (std::size_t i = 0; i < kSide * kSide; ++i) {
    const std::size_t c = candidate_major ? i / kSide : i % kSide;
    const std::size_t d = candidate_major ? i % kSide : i / kSide;
    gains.push_back(fopid::Gains::from_vector(points[c]));
    lanes.push_back(&draws[d]);
  }
  std::vector<fopid::SimResult> results(gains.size());
  for (auto _ : state) {
    fopid::simulate_drawn_batch(compiled, gains, lanes, fopid::SimOptions{}, results);
    benchmark::DoNotOptimize(results.data());
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * gains.size()), benchmark::Counter::kIsRate);
}

void register_all() {
  for (const bool robust : {false, true}) {
    benchmark::RegisterBenchmark(robust ? "objective/robust" : "objective/nominal", BM_Objective, robust)
        ->ArgsProduct({{1, 2}, {robust ? 16 : 1}})
        ->ArgNames({"threads", "samples"})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark("lanes/candidate_major", BM_Lanes, true)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("lanes/draw_major", BM_Lanes, false)->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) { return fopid::bench::run_benchmarks(argc, argv, register_all); }
