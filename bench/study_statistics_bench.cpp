// The statistics of an optimiser study (study_statistics.hpp) on synthetic runs of the size of
// issue 13's committed study: 12 optimisers x 15 seeds, budget 4000, an improvement every 40
// evaluations or so. Run: build/study_statistics_bench.
#include <benchmark/benchmark.h>

#include <vector>

#include "fopid/support/counter_random.hpp"
#include "fopid/tuning/study_statistics.hpp"

namespace {

std::vector<fopid::StudyRun> synthetic_study(int optimizers, int seeds, std::int64_t budget) {
  std::vector<fopid::StudyRun> runs;
  for (int o = 0; o < optimizers; ++o) {
    for (int s = 1; s <= seeds; ++s) {
      const fopid::CounterKey key(static_cast<std::uint64_t>(1000 * o + s));
      std::uint64_t drawn = 0;
      auto below = [&](std::uint64_t n) { return key.then(drawn++).bits() % n; };
      fopid::StudyRun r;
      r.optimizer = "optimizer_" + std::to_string(o);
      r.seed = static_cast<std::uint64_t>(s);
      r.budget = budget;
      r.evaluations = budget;
      double cost = 100.0 + static_cast<double>(below(6000));
      r.history.push_back({1, cost});
      for (std::int64_t e = 1 + 1 + static_cast<std::int64_t>(below(80)); e <= budget;
           e += 1 + static_cast<std::int64_t>(below(80))) {
        cost = 12.3 + (cost - 12.3) * (0.8 + 0.2 * static_cast<double>(below(1000)) / 1000.0);
        if (cost < r.history.back().best_cost) r.history.push_back({e, cost});
      }
      r.best_cost = r.history.back().best_cost;
      r.best_point = {1, 1, 1, 0.5, 0.5};
      runs.push_back(r);
    }
  }
  return runs;
}

void BM_StudyStatistics(benchmark::State& state) {
  const auto runs = synthetic_study(static_cast<int>(state.range(0)), 15, 4000);
  for (auto _ : state) {
    const fopid::StudyStatistics s = fopid::compute_study_statistics(runs);
    benchmark::DoNotOptimize(s.optimizers.data());
  }
  state.counters["runs"] = static_cast<double>(runs.size());
}
BENCHMARK(BM_StudyStatistics)->Arg(1)->Arg(12)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
