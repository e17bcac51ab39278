#pragma once
// The one door from every optimiser to the cost function.
//
// A Problem has box bounds, an evaluation budget and a batch `evaluate`. It checks every batch
// (sizes, bounds, budget), counts evaluations, and keeps the best point and the history of
// improvements, so that every optimiser is measured the same way. Subclasses implement
// `evaluate_batch` only: TuningProblem (tuning_problem.hpp) runs closed-loop simulations; tests
// plug in analytic functions. The box and the budget are the caller's: the paper's problem is
// in paper_problem.hpp.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "fopid/control/gains.hpp"

namespace fopid {

struct Bounds {
  ParameterVector lower{};
  ParameterVector upper{};

  bool contains(const ParameterVector& p) const;
  ParameterVector clamp(const ParameterVector& p) const;
  // Every bound finite, lower <= upper, and the rule of parameter_rule (gains.hpp): gains >= 0,
  // orders inside [0, 2]. Throws InputError prefixed by `where`, naming the parameter, e.g.
  // "TuneJob::bounds Kp=5:1: lower bound 5 > upper bound 1".
  void validate(const std::string& where) const;
  // Applies "Kp=0:30,a=0.5:1" on top of these bounds; names not given keep their values.
  // Throws InputError prefixed by `where` (what the text came from) on a bad name, number or
  // pair, leaving these bounds unchanged.
  void apply_overrides(const std::string& text, const std::string& where);
};

// One improvement of the best cost, as the paper's convergence figures need it.
struct HistoryEntry {
  std::int64_t evaluation = 0;  // 1-based count of the evaluation that found this point
  double best_cost = 0.0;
  ParameterVector point{};
};

// What a Problem has counted and found so far: what a checkpoint saves and restore() puts back.
struct ProblemState {
  std::int64_t budget = 0;
  std::int64_t evaluations = 0;
  double best_cost = std::numeric_limits<double>::infinity();  // infinite before any evaluation
  ParameterVector best_point{};
  std::vector<HistoryEntry> history;
};

// "" if `state` is one that a Problem can be in, otherwise what is wrong: evaluations outside
// [0, budget], a history that is not there exactly when evaluations are, that is not increasing
// in evaluations and decreasing in finite costs, or whose last entry is not the best point.
std::string problem_state_error(const ProblemState& state);

// What the run's observer is told after every batch (RunObserver::batch_evaluated).
struct Progress {
  std::int64_t evaluations = 0;
  std::int64_t budget = 0;
  double best_cost = 0.0;
};

class RunObserver;  // run_observer.hpp

class Problem {
 public:
  Problem(Bounds bounds, std::int64_t budget);
  virtual ~Problem() = default;
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  const Bounds& bounds() const { return bounds_; }
  std::int64_t budget() const { return budget_; }
  std::int64_t evaluations() const { return evaluations_; }
  std::int64_t remaining() const { return budget_ - evaluations_; }

  // Costs of a batch, written by index: costs[i] belongs to points[i]. Every cost is finite.
  // Throws std::logic_error (an optimiser bug) if sizes differ, a point lies outside the bounds
  // or the batch does not fit in the remaining budget.
  void evaluate(std::span<const ParameterVector> points, std::span<double> costs);
  double evaluate(const ParameterVector& point);

  double best_cost() const { return best_cost_; }
  const ParameterVector& best_point() const { return best_point_; }
  const std::vector<HistoryEntry>& history() const { return history_; }

  // Starts a new run: a fresh budget, no evaluations, no history (and whatever a subclass keeps
  // of a run: on_reset).
  void reset(std::int64_t budget);

  // The counters, best point and history, and their restoration when a run resumes from a
  // checkpoint. restore() throws std::logic_error if problem_state_error(state) is not empty;
  // the points are not checked against the bounds.
  ProblemState state() const;
  void restore(const ProblemState& state);

  // Inequality constraints g_i(point) <= 0 for optimisers that take them natively (ISRES):
  // how many, and their values at a point of the latest batch (false for any other point, or
  // when there are none). Costs already rank infeasible points last (TuningProblem's rule).
  virtual std::size_t constraint_count() const { return 0; }
  virtual bool constraint_values(const ParameterVector& /*point*/, std::span<double> /*values*/) const {
    return false;
  }

  // Whether the run's observer asks the run to stop; optimisers poll it before every batch.
  // Once it has answered true it stays true until reset(): a stopped run stays stopped.
  bool stop_requested() const;

 protected:
  virtual void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) = 0;
  // Called by reset(): a subclass that keeps something of the run (an archive) forgets it here.
  virtual void on_reset() {}

 private:
  Bounds bounds_;
  std::int64_t budget_;
  std::int64_t evaluations_ = 0;
  double best_cost_ = std::numeric_limits<double>::infinity();
  ParameterVector best_point_{};
  std::vector<HistoryEntry> history_;

  // The observer of the run in progress: told after every batch, asked by stop_requested().
  // Only Optimizer::run and Optimizer::resume install one, for the length of the run.
  friend class Optimizer;
  void set_observer(RunObserver* observer);
  RunObserver* observer_ = nullptr;
  mutable bool stop_seen_ = false;
};

}  // namespace fopid
