#pragma once
// The tuning problem: the selected scenarios, the criterion and the box, behind Problem's one door.
//
// One evaluation is one candidate over all selected scenarios; its cost is the sum of the
// scenario costs, in scenario order. A batch runs every (candidate, scenario) pair in parallel
// with OpenMP and writes each result by index into a pre-sized buffer, so the costs are the same
// bit for bit whatever the thread count. evaluate() keeps no state but the counters of Problem:
// it is the seam where evaluation could later spread over several machines.
//
// A robust problem (RobustSettings, issue 10) scores each candidate on the M training draws of
// its uncertainty set instead (the same M for every candidate: common random numbers): one
// draw's cost is the sum over the scenarios, the candidate's the risk measure of its M draw
// costs. Problem::evaluate still counts candidates, not draws: a budget of 4000 is 4000
// candidates, 4000 · M · scenarios simulations.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/draw_set.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/robust_settings.hpp"

namespace fopid {

// More threads than this are refused: far more than any machine has cores, and OpenMP crashes
// when asked for millions.
inline constexpr int kMaxThreads = 1024;

// The one rule for a thread count of the library: `requested` in [0, kMaxThreads], where 0
// means one thread per core (std::thread::hardware_concurrency(), at least 1, at most
// kMaxThreads). Returns the count to run with, in [1, kMaxThreads]. Throws InputError naming
// `field`, e.g. "TuneJob::threads = -1: must be in [0, 1024] (0: all cores)".
int resolve_thread_count(int requested, const std::string& field);

// The costs of candidates on draws: cost[c · draws + d] is candidate c's on draw d (summed over
// the scenarios, in scenario order), diverged[c · draws + d] whether some scenario diverged.
struct DrawCosts {
  std::size_t draws = 0;
  std::vector<double> cost;
  std::vector<char> diverged;
};

class TuningProblem final : public Problem {
 public:
  // `threads` as resolve_thread_count takes it (0: one per core). Throws InputError for bad
  // options, a bad thread count or an empty scenario list.
  TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options, Bounds bounds,
                std::int64_t budget, int threads);
  // The robust problem: the training draws DrawKey{seed, training, 0 … samples − 1}. Throws
  // InputError for bad settings too, or an uncertainty set that does not fit the scenarios
  // (UncertaintySet::check_for_run).
  TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options, Bounds bounds,
                std::int64_t budget, int threads, const RobustSettings& robust, std::uint64_t seed);

  bool robust() const { return training_ != nullptr; }
  const RobustSettings& robust_settings() const { return robust_; }  // robust() only
  std::uint64_t seed() const { return seed_; }

  // What evaluate() charges for `gains` (the nominal sum, or the risk over the training draws),
  // not counted against the budget and not limited to the box.
  double objective(const Gains& gains) const;

  // Every candidate on every draw of `draws` (a DrawSet of this problem's scenarios), in parallel
  // and in lock-step, not counted and not limited to the box.
  DrawCosts draw_costs(std::span<const Gains> gains, const DrawSet& draws) const;
  // The same from simulate_draws_all's results for `candidates` candidates on `draws` draws.
  DrawCosts draw_costs(std::span<const SimResult> results, std::size_t candidates, std::size_t draws) const;
  // Every (candidate, draw, scenario) result: results[s · gains.size() · D + c · D + d].
  std::vector<SimResult> simulate_draws_all(std::span<const Gains> gains, const DrawSet& draws) const;
  // The training draws (robust() only).
  const DrawSet& training_draws() const { return *training_; }

  const std::vector<CompiledScenario>& scenarios() const { return scenarios_; }
  const SimOptions& options() const { return options_; }
  int threads() const { return threads_; }  // the count resolved, in [1, kMaxThreads]

  // Each scenario's result for one gains vector, in parallel; not counted against the budget
  // (for reports: the paper's gains, the optimum).
  std::vector<SimResult> simulate_all(const Gains& gains, bool record_trace = false) const;

  // Every (candidate, scenario) result of a batch, in parallel and in lock-step, not counted
  // against the budget and not limited to the box: results[s · gains.size() + c] for scenario s
  // and candidate c. evaluate() sums these; `fopid_tune eval` reports them.
  std::vector<SimResult> simulate_batch_all(std::span<const Gains> gains) const;

 protected:
  void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) override;

 private:
  std::vector<double> objectives(std::span<const Gains> gains) const;

  std::vector<CompiledScenario> scenarios_;
  std::vector<std::size_t> longest_first_;  // scenario indices by decreasing sample count
  SimOptions options_;
  int threads_;
  RobustSettings robust_;
  std::uint64_t seed_ = 0;
  std::unique_ptr<DrawSet> training_;  // null: the nominal problem
};

}  // namespace fopid
