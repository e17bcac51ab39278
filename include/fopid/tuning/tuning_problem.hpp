#pragma once
// The tuning problem: the selected scenarios, the criterion and the box, behind Problem's one door.
//
// One evaluation is one candidate over all selected scenarios; its cost is the sum of the
// scenario costs, in scenario order. A batch is cut into work items (a group of up to
// kSimulationLanes candidates × one scenario) that its BatchEvaluator (batch_evaluator.hpp) runs
// on this process's OpenMP threads or over MPI ranks; each item writes its results by index into
// a pre-sized buffer, so the costs are the same bit for bit whatever the thread or rank count.
// evaluate() keeps no state but the counters of Problem. As a WorkSource, the problem rebuilds on
// an MPI worker the batch that rank 0 sent it (mpi_evaluator.hpp).
//
// A robust problem (RobustSettings, issue 10) scores each candidate on the M training draws of
// its uncertainty set instead (the same M for every candidate: common random numbers): one
// draw's cost is the sum over the scenarios, the candidate's the risk measure of its M draw
// costs. Problem::evaluate still counts candidates, not draws: a budget of 4000 is 4000
// candidates, 4000 · M · scenarios simulations. Its batches of (candidate × draw × scenario)
// items go through the same BatchEvaluator, so over MPI ranks too: a batch of draws describes
// the draws by their keys (seed, stream, first, count), and the problem on another rank, built
// with the same uncertainty set, makes the same draws again from them.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/engine/draw_set.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/robust_settings.hpp"
#include "fopid/tuning/stability_constraints.hpp"

namespace fopid {

// The costs of candidates on draws: cost[c · draws + d] is candidate c's on draw d (summed over
// the scenarios, in scenario order), diverged[c · draws + d] whether some scenario diverged.
struct DrawCosts {
  std::size_t draws = 0;
  std::vector<double> cost;
  std::vector<char> diverged;
};

class TuningProblem final : public Problem, public WorkSource {
 public:
  // `threads` as resolve_thread_count takes it (0: one per core). `evaluator` (not owned; it
  // outlives the problem) runs the batches; null: a ThreadEvaluator on `threads` threads. Throws
  // InputError for bad options, a bad thread count or an empty scenario list.
  TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options, Bounds bounds,
                std::int64_t budget, int threads, BatchEvaluator* evaluator = nullptr);
  // The robust problem: the training draws DrawKey{seed, training, 0 … samples − 1}. Throws
  // InputError for bad settings too, or an uncertainty set that does not fit the scenarios
  // (UncertaintySet::check_for_run).
  TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options, Bounds bounds,
                std::int64_t budget, int threads, const RobustSettings& robust, std::uint64_t seed,
                BatchEvaluator* evaluator = nullptr);
  // A problem that scores given gains on draws of `set` (draw_costs; validate_gain_sets), with
  // the nominal objective, no budget and no box: `simulate --draws`, `plot` of a robust result,
  // and an MPI worker's problem under --uncertainty, which rebuilds the batches of draws rank 0
  // sends. Throws InputError as the nominal problem does, or for a set that does not fit.
  TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options, int threads,
                const UncertaintySet& set, BatchEvaluator* evaluator = nullptr);

  bool robust() const { return training_ != nullptr; }
  // The set whose draws draw_costs takes; null: none (a nominal problem).
  const UncertaintySet* uncertainty() const { return uncertainty_ ? &*uncertainty_ : nullptr; }
  const RobustSettings& robust_settings() const { return robust_; }  // robust() only
  std::uint64_t seed() const { return seed_; }

  // What evaluate() charges for `gains` (the nominal sum, or the risk over the training draws),
  // not counted against the budget and not limited to the box.
  double objective(const Gains& gains) const;

  // Every candidate on every draw of `draws` (a DrawSet of this problem's scenarios and of
  // uncertainty(), which another rank makes again from the keys), by the evaluator and in
  // lock-step, not counted and not limited to the box. Throws std::logic_error without
  // uncertainty().
  DrawCosts draw_costs(std::span<const Gains> gains, const DrawSet& draws) const;
  // The same from simulate_draws_all's runs for `candidates` candidates on `draws` draws.
  DrawCosts draw_costs(std::span<const DrawRun> runs, std::size_t candidates, std::size_t draws) const;
  // Every (candidate, draw, scenario) run: runs[s · gains.size() · D + c · D + d].
  std::vector<DrawRun> simulate_draws_all(std::span<const Gains> gains, const DrawSet& draws) const;
  // The training draws (robust() only).
  const DrawSet& training_draws() const { return *training_; }

  const std::vector<CompiledScenario>& scenarios() const { return scenarios_; }
  const SimOptions& options() const { return options_; }
  int threads() const { return threads_; }  // the count resolved, in [1, kMaxThreads]
  int ranks() const { return evaluator_->ranks(); }  // processes evaluating the batches

  // The batch that `description` describes: simulate_batch_all's for the candidates it lists, or
  // simulate_draws_all's for its candidates on the draws it names (made again here from
  // uncertainty(), and kept for the next batch on the same draws: a run's training draws are
  // made once). Throws std::invalid_argument for numbers that are no description, or draws
  // without uncertainty(). Not thread-safe (an MPI worker's main thread calls it).
  std::unique_ptr<WorkBatch> rebuild(std::span<const double> description) const override;

  // Each scenario's result for one gains vector, in parallel; not counted against the budget
  // (for reports: the paper's gains, the optimum).
  std::vector<SimResult> simulate_all(const Gains& gains, bool record_trace = false) const;

  // Stability constraints (stability_constraints.hpp): from now on a candidate that breaks them
  // is charged the penalised cost. Throws InputError for bad constraints.
  void set_constraints(const StabilityConstraints& constraints);
  const StabilityConstraints& constraints() const { return constraints_; }
  // The check of one gain set, its probes in parallel; not counted against the budget.
  ConstraintCheck check(const Gains& gains) const;
  std::size_t constraint_count() const override { return constraints_.count(); }
  bool constraint_values(const ParameterVector& point, std::span<double> values) const override;

  // Every (candidate, scenario) result of a batch, by the evaluator and in lock-step, not counted
  // against the budget and not limited to the box: results[s · gains.size() + c] for scenario s
  // and candidate c, without traces. evaluate() sums these; `fopid_tune eval` reports them.
  std::vector<SimResult> simulate_batch_all(std::span<const Gains> gains) const;

 protected:
  void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) override;

 private:
  std::vector<double> objectives(std::span<const Gains> gains) const;

  std::vector<CompiledScenario> scenarios_;
  std::vector<std::size_t> longest_first_;  // scenario indices by decreasing sample count
  SimOptions options_;
  int threads_;
  std::unique_ptr<ThreadEvaluator> own_evaluator_;  // when none was given
  BatchEvaluator* evaluator_;
  RobustSettings robust_;
  std::uint64_t seed_ = 0;
  std::optional<UncertaintySet> uncertainty_;
  std::unique_ptr<DrawSet> training_;  // null: the nominal problem
  // rebuild's draws, the last of each stream (training, validation): shared with the batch.
  mutable std::shared_ptr<const DrawSet> rebuilt_draws_[2];
  StabilityConstraints constraints_;
  std::vector<Scenario> plain_scenarios_;  // for the probes
  double cost_ceiling_ = 0.0;
  // The latest batch's points and their constraint values (constraint_values).
  std::vector<std::pair<ParameterVector, std::vector<double>>> latest_constraints_;

  // The checks of a batch; with `costs` (the candidates' objectives), the probes of a candidate
  // whose cost is not below `probe_below` are deferred (ConstraintCheck::probes_deferred).
  std::vector<ConstraintCheck> check_all(std::span<const Gains> gains, std::span<const double> costs,
                                         double probe_below) const;
};

}  // namespace fopid
