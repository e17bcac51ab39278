// The cost of one loop analysis (loop_margins: the sweep, Ms, crossovers and the Nyquist count),
// which a constrained tuning run pays once per candidate. Run: build/loop_margins_bench.
#include <benchmark/benchmark.h>

#include <string>
#include <utility>

#include "fopid/analysis/loop_margins.hpp"

#include "bench_support.hpp"

namespace {

void BM_LoopMargins(benchmark::State& state, fopid::LoopDomain domain, fopid::Gains gains) {
  fopid::LoopAnalysisSettings settings;
  settings.points_per_decade = static_cast<int>(state.range(0));
  const fopid::OpenLoop loop(gains, domain, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(fopid::loop_margins(loop, settings).max_sensitivity);
}

void register_all() {
  const fopid::Gains optimum{20, 5, 9.50682, 0, 0.67235};
  for (const auto& [name, domain] : {std::pair{"continuous", fopid::LoopDomain::continuous},
                                     std::pair{"discrete", fopid::LoopDomain::discrete}}) {
    benchmark::RegisterBenchmark((std::string("margins/paper/") + name).c_str(), BM_LoopMargins, domain,
                                 fopid::paper_optimal_gains())
        ->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark((std::string("margins/nominal_optimum/") + name).c_str(), BM_LoopMargins, domain, optimum)
        ->Arg(100)->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) { return fopid::bench::run_benchmarks(argc, argv, register_all); }
