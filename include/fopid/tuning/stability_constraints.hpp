#pragma once
// Constraints of a tuning run (issue 11; issue 20, item 6): every scenario's long-horizon probe
// stable, a smallest discrete phase margin, a largest discrete Ms (analysis/stability.hpp), a
// largest wheel torque demanded once the runs have settled and a largest steady error
// (sim/run_profile.hpp), and two that only tune --deployable sets, from the verdict's thresholds
// (deployability.hpp): a largest share of saturated samples and a longest integral time.
//
// The rule every optimiser sees (a deterministic feasibility rule): a candidate that meets every
// constraint keeps its cost; one that breaks any is charged
//     penalised cost = ceiling + 1 + violation,
// where `ceiling` is the sum over the scenarios of the largest cost a run can have (every sample
// charged e_cap on every channel, docs/model.md §5: no run costs more) and `violation` > 0 measures by
// how much the constraints are broken (the sum of the terms below). So every infeasible candidate
// ranks after every feasible one, and infeasible ones rank by their violation. The terms:
//   phase margin   max(0, min PM − PM) in degrees (PM of the discrete loop; a loop with no gain
//                  crossover counts PM = −180°), plus 180 if the discrete loop is not
//                  Nyquist-stable;
//   Ms             max(0, Ms / max Ms − 1) (relative), 1000 for an infinite Ms;
//   integral time  max(0, ln(T_i / max T_i)) (integral_time_s), 1000 without integral action;
//   torque         max(0, peak / max torque − 1): the peak over the scenarios of the demand after
//                  each one's settle time (settle_time_of);
//   steady error   max(0, error / max error − 1): the largest position error after the settle
//                  time over the scenarios;
//   saturation     max(0, fraction − max fraction): the largest fraction of a scenario's samples
//                  whose demand exceeds the scenario's own torque limit;
//   stable probes  per scenario whose probe is not stable: (σ − tolerance) · horizon (the
//                  e-folds beyond the tolerance over the probe), at least 1e-9, plus 10 if it
//                  diverged or could not be fitted.
// The torque, steady-error and saturation terms are of the job's own nominal runs (its scenarios,
// with their torque limit, and its settings); a run that diverges adds 10 to the violation.
// The checks run cheapest first, and a stage runs only for candidates that meet every stage
// before it: the margins and the integral time (a frequency sweep), then the nominal runs (one
// evaluation more), then the probes (long simulations). A stage that is skipped is charged 10 a
// scenario (what a diverged run or probe costs), which ranks the candidate after every candidate
// that passed the stages before it. In a tuning run (TuningProblem) the probes, some 50
// evaluations' worth each, are run only for a candidate that could become the best point: one that
// meets every other constraint and whose cost is below the best cost so far. Any other is kept at
// its cost unprobed (its stability counts as met: it cannot displace the best point, which is
// always probed), which makes --require-stable some ten times cheaper; the population may then
// hold unprobed candidates that would break it, but every point that becomes the run's best, and
// so the optimum, was probed. The choice depends only on the costs, so runs stay bit-identical for
// any thread or rank count and after a resume.
//
// ISRES also takes them natively, as NLopt inequality constraints g_i(x) <= 0 (with the same
// penalised objective), in this order: g_PM = min PM − PM (−180 for PM, +180 if unstable), g_Ms =
// Ms − max Ms (1000 for an infinite Ms), g_Ti = ln(T_i / max T_i) (1000 without), g_torque =
// peak / max − 1, g_error = error / max − 1, g_saturation = fraction − max (each + 10 if a run
// diverged, and 10 if the runs were skipped), g_stable = the largest (σ − tolerance) · horizon
// over the scenarios (10 for a diverged, unfitted or skipped probe).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/analysis/probe.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/run_profile.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

inline constexpr double kMaxPhaseMarginDeg = 90.0;
inline constexpr double kMaxSensitivityLimit = 1000.0;

struct StabilityConstraints {
  bool require_stable = false;
  std::optional<double> min_phase_margin_deg;  // in (0, 90] degrees
  std::optional<double> max_sensitivity;       // in (1, 1000]
  double probe_horizon_s = 3600.0;             // the probes of require_stable (ProbeSettings)
  std::optional<double> max_torque_N_m;        // > 0: the peak demand after the settle time
  std::optional<double> max_steady_error_m;    // > 0: the largest position error after it
  std::optional<double> max_saturated_fraction;  // in [0, 1] (tune --deployable)
  std::optional<double> max_integral_time_s;     // > 0 (tune --deployable)
  double settle_time_s = kDefaultSettleTime_s;   // >= 0, of the nominal runs' constraints

  bool any() const { return require_stable || min_phase_margin_deg || max_sensitivity || runs() || max_integral_time_s; }
  // Whether a constraint needs the nominal runs (torque, steady error, saturation).
  bool runs() const { return max_torque_N_m || max_steady_error_m || max_saturated_fraction; }
  // How many inequality constraints NLopt gets (one per constraint given).
  std::size_t count() const;
  // Throws InputError naming the field: "StabilityConstraints::min_phase_margin_deg = 120: must
  // be in (0, 90] degrees", "StabilityConstraints::max_sensitivity = 1: must be in (1, 1000]",
  // "StabilityConstraints::max_torque_N_m = 0: must be > 0", ..., or the probe horizon's rule
  // (ProbeSettings::validate, named StabilityConstraints::probe_horizon_s) for every scenario when
  // require_stable.
  void validate(const std::vector<Scenario>& scenarios) const;
  // {"require_stable", "min_phase_margin_deg", "max_sensitivity", "probe_horizon_s"} (null where
  // not given), and "max_torque_N_m", "max_steady_error_m", "max_saturated_fraction",
  // "max_integral_time_s" and "settle_time_s" only where given (so that a job with none of them
  // keeps the identity, in its checkpoints, that it had before they existed).
  nlohmann::json to_json() const;
};

// What one candidate's check found.
struct ConstraintCheck {
  bool met = true;
  double violation = 0.0;           // 0 when met, > 0 otherwise
  std::vector<double> values;       // g_i <= 0 when met, in the order of count()
  MarginPair margins;
  std::optional<double> integral_time_s;  // when the integral time is constrained
  std::vector<RunProfile> runs;     // empty unless runs() and the margins are met
  std::vector<ProbeResult> probes;  // empty unless require_stable and every other constraint is met
  // The probes were not run because the candidate cannot become the best point (its cost is not
  // below the best so far): the stability constraint counts as met (TuningProblem's batches).
  bool probes_deferred = false;
};

// Checks `gains` (the runs and probes on the calling thread). Throws InputError for bad settings.
ConstraintCheck check_constraints(const StabilityConstraints& constraints, const std::vector<Scenario>& scenarios,
                                  const Gains& gains, const SimOptions& options);

// check_constraints in three steps, for callers that run the simulations themselves (in
// parallel): the loop part (margins and integral time), with `check.margins` set, returns
// whether the runs are due (runs() and met so far); the run part, with `check.runs` filled (or
// left empty if they were not due), returns whether the probes are due (require_stable and met so
// far); then the probe part, with `check.probes` filled (or left empty).
bool check_margin_constraints(const StabilityConstraints& constraints, const Gains& gains, double sample_time_s,
                              ConstraintCheck& check);
bool add_run_constraints(const StabilityConstraints& constraints, ConstraintCheck& check,
                         std::size_t scenario_count);
void add_probe_constraints(const StabilityConstraints& constraints, ConstraintCheck& check,
                           std::size_t scenario_count);
// The profile of one nominal run, as the run constraints read it: the run of `scenario` (with
// its own torque limit) under `options` with its trace.
RunProfile constraint_run(const StabilityConstraints& constraints, const Scenario& scenario, const Gains& gains,
                          const SimOptions& options);

// The cost an optimiser sees: `cost` if the check is met, otherwise ceiling + 1 + violation.
inline double penalised_cost(double cost, const ConstraintCheck& check, double ceiling) {
  return check.met ? cost : ceiling + 1.0 + check.violation;
}

// The ceiling of the penalty: Σ over the scenarios of the cost of a run charged e_cap at every
// sample (no run costs more).
double cost_ceiling(const std::vector<Scenario>& scenarios, const SimOptions& options);

// {"met", "violation", "discrete_phase_margin_deg", "discrete_max_sensitivity", "probes"}, and
// with the constraints that need them "integral_time_s" and "runs" [{"settled_peak_torque_N_m",
// "saturated_fraction", "steady_error_m", "diverged"}] (one a scenario; empty if skipped).
nlohmann::json constraint_check_to_json(const StabilityConstraints& constraints, const ConstraintCheck& check);

}  // namespace fopid
