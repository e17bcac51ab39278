// Batch evaluation throughput: TuningProblem::evaluate on batches of candidates over the five
// paper scenarios, per fractional operator and thread count. Run: build/tuning_bench.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_support.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace {

using fopid::FractionalMethod;

void BM_Batch(benchmark::State& state, FractionalMethod method, int memory_length, int block_length) {
  const auto batch = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  fopid::SimOptions options;
  options.fractional.method = method;
  options.fractional.memory_length = memory_length;
  options.fractional.block_length = block_length;
  const auto points = fopid::bench::candidates_in_box(batch);
  std::vector<double> costs(batch);
  fopid::TuningProblem problem(fopid::resolve_scenarios("all"), options, fopid::paper_bounds(),
                               1'000'000'000, threads);
  for (auto _ : state) {
    problem.evaluate(points, costs);
    benchmark::DoNotOptimize(costs.data());
  }
  state.counters["evaluations_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * batch), benchmark::Counter::kIsRate);
}

void register_all() {
  struct Variant {
    const char* name;
    FractionalMethod method;
    int memory_length;
    int block_length = 10;
  };
  for (const Variant v : {Variant{"gl", FractionalMethod::gl, 0},
                          Variant{"gl_short_400", FractionalMethod::gl_short, 400},
                          Variant{"gl_short_200", FractionalMethod::gl_short, 200},
                          Variant{"gl_blocked_100_10", FractionalMethod::gl_blocked, 100, 10},
                          Variant{"gl_blocked_100_25", FractionalMethod::gl_blocked, 100, 25},
                          Variant{"gl_blocked_200_25", FractionalMethod::gl_blocked, 200, 25},
                          Variant{"oustaloup", FractionalMethod::oustaloup, 0}}) {
    benchmark::RegisterBenchmark((std::string("batch/") + v.name).c_str(), BM_Batch, v.method,
                                 v.memory_length > 0 ? v.memory_length : 200, v.block_length)
        ->ArgsProduct({{40, 64}, {1, 2}})
        ->ArgNames({"candidates", "threads"})
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace

int main(int argc, char** argv) { return fopid::bench::run_benchmarks(argc, argv, register_all); }
