#pragma once
// Tuning a controller for a transfer-function plant (docs/plants.md, "Tuning"): the cost of a
// candidate is the criterion summed over its tasks' closed-loop runs (sim/siso_simulate), in task
// order. As the robot's TuningProblem, a batch is cut into work items (a group of up to
// kSimulationLanes candidates in lock-step × one task: the engine's LaneBatch over the plant's
// loop, sim/lane_loop.hpp) that its BatchEvaluator runs on this process's threads or over MPI
// ranks; each item writes its results by index, so the costs are the same bit for bit whatever
// the thread or rank count. As a WorkSource, the problem rebuilds on an MPI worker the batch rank
// 0 sent it: nominal, training-draw, held-out-draw and constraint batches (the draws made again
// from their keys by the worker's problem, built from the same command line).
//
// The constraints (PlantConstraints) are of the continuous loop C(jω)G(jω) of the nominal plant,
// exact, dead time included (analysis/plant_loop, on a base grid of 25 points a decade). A
// candidate that breaks one is charged, as the robot's constraints are (stability_constraints.hpp),
//     ceiling + 1 + violation,   violation = the sum of
//       stable (--require-stable or --max-sensitivity): 1000 if the loop is not Nyquist-stable
//                              with its stability decided;
//       Ms: max(0, Ms / max Ms − 1) for a stable loop, 1000 if Ms is infinite;
//       phase margin: max(0, min PM − PM) degrees, PM = −180 without a gain crossover, plus 180
//                              if the loop is not stable;
// `ceiling` the largest cost a candidate can have (the sum over the tasks of the largest cost a
// run can have, |e| = error cap at every sample; the largest over the draws when robust), so every
// infeasible candidate ranks after every feasible one.
//
// Robust (PlantRobustSettings): a candidate's cost is the risk of its costs on the M training
// draws of the plant; the constraints stay those of the nominal plant. Batches run as items of
// (a group of kSimulationLanes candidates, one draw's task) through the evaluator, each draw's costs
// summed over its tasks in task order and the risk taken in draw order: the same bits on any
// thread or rank count. The constraints' loop analyses are a batch too (an item a candidate).
//
// The box (plant_default_bounds): with g = |G(j/τ)| (the plant's gain at its time scale τ,
// sim/siso_scenario.hpp) — fopid: Kp in [0, 10/g], Ki in [0, 10/(g τ)], Kd in [0, 10 τ/g], a and b
// in [0.5, 1.5]; fopid_series: Kp in [0, 10/g], Ti in [τ/100, 10 τ], Td in [0, 10 τ], nu in
// [0.5, 1.5], N in [1, 100]. The user's box replaces any of these, of any sign the form allows.
#include <functional>
#include <memory>
#include <span>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "fopid/analysis/loop_margins.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/tuning/plant_robust.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

Bounds plant_default_bounds(const TransferFunction& plant, SisoControllerForm form);

// `text` ("Kp=-0.01:0.1,a=0.5:1", the form's names) applied on top of `bounds`, and `fixed`
// ("Kd=0,b=1") collapsing those boxes to the values; then every bound checked: finite, lower <=
// upper, and the form's rule (siso_parameter_rule_error). Throws InputError naming the field
// (PlantTuning::bounds, PlantTuning::fixed) and the parameter.
Bounds plant_bounds(Bounds bounds, SisoControllerForm form, const std::string& text, const std::string& fixed);

// What a feasible candidate's nominal loop must meet (none given: every candidate is feasible).
struct PlantConstraints {
  std::optional<double> max_sensitivity;       // --max-sensitivity, in (1, 1000]
  bool require_stable = false;                 // --require-stable
  std::optional<double> min_phase_margin_deg;  // --min-phase-margin, in (0, 90] degrees
  bool any() const { return max_sensitivity || require_stable || min_phase_margin_deg; }
  // Throws InputError "StabilityConstraints::max_sensitivity = 0.5: must be in (1, 1000]".
  void validate() const;
};

// The constraints' violation for the margins of a loop (0: met).
double plant_constraint_violation(const PlantConstraints& constraints, const LoopMargins& margins);

class PlantTuningProblem : public Problem, public WorkSource {
 public:
  // `evaluator` (not owned; it outlives the problem) runs the batches; null: a ThreadEvaluator on
  // `threads` threads. Throws InputError for bad scenarios, options, threads (>= 1), constraints
  // or robust settings (and a training draw that breaks the plant's rules).
  PlantTuningProblem(const std::vector<SisoScenario>& scenarios, SisoOptions options, Bounds bounds,
                     std::int64_t budget, int threads, PlantConstraints constraints,
                     std::optional<PlantRobustSettings> robust = std::nullopt, BatchEvaluator* evaluator = nullptr);

  // The tasks' runs of one candidate on the nominal plant (metrics of the best point, for the result).
  std::vector<SisoResult> simulate(const ParameterVector& gains) const;
  double ceiling() const { return ceiling_; }
  const std::optional<PlantRobustSettings>& robust() const { return robust_; }
  bool constrained() const { return constraints_.any(); }
  int threads() const { return threads_; }
  int ranks() const { return evaluator_->ranks(); }  // processes evaluating the batches
  // From now on the batches go to `evaluator` (not owned; null: the problem's own threads). For
  // the program under mpirun: it checks everything on a problem of its own threads first, then
  // takes the workers' start-up messages (job_evaluator) and hands the problem the MpiEvaluator.
  void set_evaluator(BatchEvaluator* evaluator);
  // Every (task, candidate) run of a batch on the nominal plant, by the evaluator and in
  // lock-step, uncounted and not limited to the box: results[t · points.size() + c] for task t and
  // candidate c, without traces (evaluate sums these; `eval --plant` reports them).
  std::vector<SisoResult> nominal_results(std::span<const ParameterVector> points) const;
  // The nominal tasks' runs of a batch, uncounted (for the Pareto problem): each point's
  // criterion and effort summed over the tasks in task order, and whether some run diverged.
  // costs[i] is the cost evaluate gives points[i] without constraints and draws, bit for bit.
  void nominal_batch(std::span<const ParameterVector> points, std::span<double> costs, std::span<double> efforts,
                     std::span<char> diverged) const;
  // Robust only: the candidate's cost on each training draw (its cost is robust()->risk of them).
  std::vector<double> training_costs(const ParameterVector& gains) const;
  // Robust only: the gains on held-out draws 0 … robust()->validation_draws − 1, in chunks of
  // kValidationChunkDraws by the evaluator (the numbers do not depend on threads or ranks); uncounted.
  // `progress(done, total)` before each chunk; false stops there (the draws scored so far kept).
  PlantValidation validate(const ParameterVector& gains,
                           const std::function<bool(std::size_t, std::size_t)>& progress = {}) const;

  // The batch `description` describes (one of the kinds above). Throws std::invalid_argument for
  // numbers that are no description of this problem's batches (draws without robust settings).
  // Not thread-safe (an MPI worker's main thread calls it).
  std::unique_ptr<WorkBatch> rebuild(std::span<const double> description) const override;

 protected:
  void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) override;

 private:
  // Each task's cost of `gains` on draw `tasks` summed in task order, and whether some diverged.
  std::pair<double, bool> draw_cost(std::span<const CompiledSisoScenario> tasks, const ParameterVector& gains) const;
  // The nominal loop's constraint violation of `gains` (0: met).
  double constraint_violation(const ParameterVector& gains) const;
  // Held-out draws first … first + count − 1, their tasks at i · tasks + t.
  std::vector<CompiledSisoScenario> validation_draws(std::size_t first, std::size_t count) const;

  std::vector<CompiledSisoScenario> scenarios_;  // nominal, one a task
  std::vector<CompiledSisoScenario> training_;   // robust: draw d's task t at d · tasks + t
  SisoOptions options_;
  int threads_;
  std::unique_ptr<ThreadEvaluator> own_evaluator_;  // when none was given
  BatchEvaluator* evaluator_;
  PlantConstraints constraints_;
  std::optional<PlantRobustSettings> robust_;
  double ceiling_ = 0.0;
};

}  // namespace fopid
