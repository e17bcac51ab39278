#include "fopid/tuning_problem.hpp"

#include <algorithm>
#include <exception>
#include <numeric>

#include <omp.h>

#include "fopid/errors.hpp"

namespace fopid {

TuningProblem::TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options,
                             Bounds bounds, std::int64_t budget, int threads)
    : Problem(bounds, budget), options_(options), threads_(threads) {
  if (scenarios.empty()) throw InputError("--scenario: no scenario selected");
  if (threads < 1) throw InputError("--threads = " + std::to_string(threads) + ": must be >= 1");
  for (const Scenario& s : scenarios) {
    options.validate(s.sample_time_s);
    scenarios_.emplace_back(s);
  }
  options_.record_trace = false;
  longest_first_.resize(scenarios_.size());
  std::iota(longest_first_.begin(), longest_first_.end(), 0);
  // The longest runs start first, so no thread is left with a long one at the end.
  std::stable_sort(longest_first_.begin(), longest_first_.end(), [&](std::size_t a, std::size_t b) {
    return scenarios_[a].sample_count() > scenarios_[b].sample_count();
  });
}

namespace {

// Runs body(pair) for pair = 0 … count−1 on `threads` threads; the first exception is rethrown
// once all threads are done (an exception must not leave an OpenMP region).
template <typename Body>
void parallel_for(std::size_t count, int threads, Body body) {
  std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t i = 0; i < count; ++i) {
    try {
      body(i);
    } catch (...) {
#pragma omp critical(fopid_parallel_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace

void TuningProblem::evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) {
  const std::size_t n_scenarios = scenarios_.size();
  std::vector<double> pair_costs(points.size() * n_scenarios);
  // Pairs ordered scenario-major over the longest-first list: all long runs are handed out first.
  parallel_for(pair_costs.size(), threads_, [&](std::size_t pair) {
    const std::size_t scenario = longest_first_[pair / points.size()];
    const std::size_t candidate = pair % points.size();
    pair_costs[candidate * n_scenarios + scenario] =
        simulate(scenarios_[scenario], Gains::from_vector(points[candidate]), options_).cost;
  });
  for (std::size_t c = 0; c < points.size(); ++c) {
    double total = 0.0;
    for (std::size_t s = 0; s < n_scenarios; ++s) total += pair_costs[c * n_scenarios + s];
    costs[c] = total;
  }
}

std::vector<SimResult> TuningProblem::simulate_all(const Gains& gains, bool record_trace) const {
  std::vector<SimResult> results(scenarios_.size());
  SimOptions options = options_;
  options.record_trace = record_trace;
  parallel_for(scenarios_.size(), threads_, [&](std::size_t i) {
    const std::size_t s = longest_first_[i];
    results[s] = simulate(scenarios_[s], gains, options);
  });
  return results;
}

}  // namespace fopid
