#pragma once
// The line protocol of `fopid_tune eval`: another program's optimiser sends candidate gains, we
// answer their costs, on the same problem (scenarios, criterion, operator) as `tune`.
//
// Input: one JSON value per line,
//   {"Kp": 5.7, "Ki": 0.01, "Kd": 3.3, "a": 0.9, "b": 0.4}     one candidate, or
//   [{"Kp": ...}, {"Kp": ...}, ...]                              a batch of candidates.
// Each candidate needs exactly the five fields, finite numbers, with the rule of
// `simulate --gains` (check_simulation_gains: Kp, Ki, Kd >= 0, a and b in [0, 2]); the box of
// `tune` is not enforced (the caller's optimiser chooses its own). A key given twice in an object
// is an error. A blank line is skipped; `[]` is a batch of none, answered by the line `[]`.
//
// Output: one JSON line per candidate, in input order,
//   {"cost": 31.35, "diverged": false, "scenarios": {"circle": 3.2, "s_shape": ..., ...}}
// with the scenarios in run order; `cost` is their sum (the cost `tune` minimises) and
// `diverged` is true if any scenario diverged. A bad candidate gets {"error": "<what is wrong>"}
// instead; a line that is not JSON, or neither an object nor an array, gets one error line.
// The stream goes on after an error.
//
// A robust session (RobustSettings: `eval --uncertainty`) answers the objective `tune` minimises
// then: `cost` is the risk measure over the M training draws of --seed, `diverged` is true if
// some scenario diverged on some draw, and each scenario's number is its share of `cost`: its
// mean cost over the draws the risk measure averages (all M for the mean, the worst ⌈(1 − q) M⌉
// draws for CVaR_q, the worst draw for worst; RiskMeasure::weighed_draws), so that the scenarios
// add up to `cost` (to rounding: the sums run in another order) as the nominal ones do exactly.
//
// Every answer line is UTF-8 JSON: an error message that quotes bytes of the line which are not
// UTF-8 shows them as \xHH. An input line longer than kMaxEvalLineBytes is answered by one error
// line without being parsed (run_eval reads no more of it than that).
//
// A batch is evaluated in parallel (every (candidate, scenario) pair, or (candidates on draws,
// scenario) group, on the session's evaluator: OpenMP threads or MPI ranks), with results
// written by index, so the answers do not depend on the thread or rank count. Evaluations here are not
// limited by any budget: the caller decides when to stop.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {

// The longest input line `eval` takes: a batch of about a million candidates.
inline constexpr std::size_t kMaxEvalLineBytes = std::size_t{64} << 20;  // 64 MiB

struct CandidateCost {
  double cost = 0.0;                  // sum over the scenarios (robust: the risk measure)
  bool diverged = false;              // any scenario diverged
  std::vector<double> scenario_costs;  // in scenario order (robust: each one's share of cost)
};

class EvalSession {
 public:
  // `threads` as resolve_thread_count takes it (0: one per core); `evaluator` runs the batches
  // (not owned; null: this process's threads). Throws InputError for bad options, a bad thread
  // count or an empty scenario list.
  EvalSession(const std::vector<Scenario>& scenarios, const SimOptions& options, int threads,
              BatchEvaluator* evaluator = nullptr);
  // The robust session. Throws InputError for bad settings too.
  EvalSession(const std::vector<Scenario>& scenarios, const SimOptions& options, int threads,
              const RobustSettings& robust, std::uint64_t seed, BatchEvaluator* evaluator = nullptr);

  // Costs of a batch, in parallel; element i belongs to gains[i].
  std::vector<CandidateCost> evaluate(const std::vector<Gains>& gains) const;

  // Answers one input line (without its newline): one JSON text per answer line, no newline.
  // `line_number` (1-based) names the line in error messages. Never throws for bad input, any
  // bytes included. A line longer than kMaxEvalLineBytes (a reader may pass its first
  // kMaxEvalLineBytes + 1 bytes) gets one error line.
  std::vector<std::string> answer(std::string_view line, std::int64_t line_number);

  // Candidates evaluated so far (errors not counted).
  std::int64_t evaluations() const { return evaluations_; }

 private:
  // Only its uncounted simulate_batch_all and draw costs are used: no budget, no box.
  std::unique_ptr<TuningProblem> problem_;
  std::int64_t evaluations_ = 0;
};

// The session of a transfer-function plant (`eval --plant`; docs/plants.md, "eval"): a candidate
// is a gains object in the form's names, {"Kp":..,"Ki":..,"Kd":..,"a":..,"b":..} (fopid) or
// {"Kp":..,"Ti":..,"Td":..,"nu":..,"N":..} (fopid_series), all five, no other key, with the
// form's rules (SisoController::validate: any sign the form allows). The answer line is
//   {"cost": 2.50197, "diverged": false, "tasks": {"setpoint": 2.50197}}
// with `cost` the criterion summed over the tasks in order from 0: bit for bit the objective
// `tune --plant` minimises (without --max-sensitivity) and `simulate --plant`'s total_cost. The
// rest of the protocol (batches, blank lines, errors, long lines) is EvalSession's. A batch is
// PlantTuningProblem's nominal batch (lock-step groups of kSimulationLanes candidates × task, by
// its evaluator: this process's threads or MPI ranks; the same bits on any count).
class PlantEvalSession {
 public:
  // `evaluator` runs the batches (not owned; null: this process's threads). Throws InputError for
  // bad options, a bad thread count or no scenario.
  PlantEvalSession(const std::vector<SisoScenario>& scenarios, const SisoOptions& options, int threads,
                   BatchEvaluator* evaluator = nullptr);

  std::vector<CandidateCost> evaluate(const std::vector<ParameterVector>& gains) const;
  std::vector<std::string> answer(std::string_view line, std::int64_t line_number);
  std::int64_t evaluations() const { return evaluations_; }

 private:
  SisoControllerSpec controller_;
  std::vector<SisoTask> tasks_;  // in run order
  // Only its uncounted nominal_results are used: no budget, no box.
  std::unique_ptr<PlantTuningProblem> problem_;
  std::int64_t evaluations_ = 0;
};

}  // namespace fopid
