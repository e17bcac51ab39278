// The C++ side of bench/python_overhead.py: EvalSession::evaluate (the call behind `fopid_tune
// eval` and fopid.Problem.evaluate) on the batch the script gives Python, 40 candidates and 1, on
// one thread. Run: build/eval_session_bench (or bench/python_overhead.py build for both sides).
#include <benchmark/benchmark.h>

#include <vector>

#include "fopid/tuning/eval_protocol.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace {

// Candidate i: coordinate j at ((7 i + 3 j) mod 40 + 0.5) / 40 of the paper's box, the first one
// the paper's optimum; python_overhead.py makes the same doubles with the same operations.
std::vector<fopid::Gains> batch_of(std::size_t count) {
  const fopid::Bounds box = fopid::paper_bounds();
  std::vector<fopid::Gains> gains(count);
  for (std::size_t i = 0; i < count; ++i) {
    fopid::ParameterVector p{};
    for (std::size_t j = 0; j < fopid::kParameterCount; ++j) {
      const double u = (static_cast<double>((7 * i + 3 * j) % 40) + 0.5) / 40.0;
      p[j] = box.lower[j] + (box.upper[j] - box.lower[j]) * u;
    }
    gains[i] = fopid::Gains::from_vector(p);
  }
  gains[0] = fopid::paper_optimal_gains();
  return gains;
}

void BM_EvalSession(benchmark::State& state) {
  const std::vector<fopid::Gains> gains = batch_of(static_cast<std::size_t>(state.range(0)));
  const fopid::EvalSession session(fopid::resolve_scenarios("all"), fopid::SimOptions{}, 1);
  for (auto _ : state) {
    const std::vector<fopid::CandidateCost> costs = session.evaluate(gains);
    benchmark::DoNotOptimize(costs.data());
  }
}
BENCHMARK(BM_EvalSession)->ArgName("candidates")->Arg(40)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
