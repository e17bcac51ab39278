#pragma once
// Shared by the benchmark programs.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid::bench {

// `count` candidates spread uniformly over the paper's box (as an EA population is; some of
// them diverge), the first one the paper's optimum. Fixed seed: every run sees the same batch.
inline std::vector<ParameterVector> candidates_in_box(std::size_t count) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Bounds box = paper_bounds();
  std::vector<ParameterVector> points(count);
  for (auto& p : points) {
    for (std::size_t i = 0; i < kParameterCount; ++i) p[i] = box.lower[i] + unit(rng) * (box.upper[i] - box.lower[i]);
  }
  points[0] = paper_optimal_gains().to_vector();
  return points;
}

// main() of a benchmark program whose benchmarks `register_all` registers at run time.
inline int run_benchmarks(int argc, char** argv, void (*register_all)()) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace fopid::bench
