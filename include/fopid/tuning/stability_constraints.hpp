#pragma once
// Stability constraints of a tuning run (issue 11): every scenario's long-horizon probe stable,
// a smallest discrete phase margin, a largest discrete Ms (analysis/stability.hpp).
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
//   stable probes  per scenario whose probe is not stable: (σ − tolerance) · horizon (the
//                  e-folds beyond the tolerance over the probe), at least 1e-9, plus 10 if it
//                  diverged or could not be fitted.
// The margins are cheap (a frequency sweep); a probe is a long simulation, so the probes run only
// for candidates that meet the margin constraints: a candidate that breaks a margin is charged
// 10 per probe it did not run (what a diverged probe costs), which ranks it after every candidate
// that meets the margins.
//
// ISRES also takes them natively, as NLopt inequality constraints g_i(x) <= 0 (with the same
// penalised objective): g_PM = min PM − PM (−180 for PM, +180 if unstable), g_Ms = Ms − max Ms
// (1000 for an infinite Ms), g_stable = the largest (σ − tolerance) · horizon over the scenarios
// (10 for a diverged, unfitted or skipped probe).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/analysis/probe.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

inline constexpr double kMaxPhaseMarginDeg = 90.0;
inline constexpr double kMaxSensitivityLimit = 1000.0;

struct StabilityConstraints {
  bool require_stable = false;
  std::optional<double> min_phase_margin_deg;  // in (0, 90] degrees
  std::optional<double> max_sensitivity;       // in (1, 1000]
  double probe_horizon_s = 3600.0;             // the probes of require_stable (ProbeSettings)

  bool any() const { return require_stable || min_phase_margin_deg || max_sensitivity; }
  // How many inequality constraints NLopt gets (one per constraint given).
  std::size_t count() const;
  // Throws InputError naming the field: "StabilityConstraints::min_phase_margin_deg = 120: must
  // be in (0, 90] degrees", "StabilityConstraints::max_sensitivity = 1: must be in (1, 1000]",
  // or the probe horizon's rule (ProbeSettings::validate, named StabilityConstraints::probe_horizon_s)
  // for every scenario when require_stable.
  void validate(const std::vector<Scenario>& scenarios) const;
  // {"require_stable", "min_phase_margin_deg", "max_sensitivity", "probe_horizon_s"} (null where
  // not given).
  nlohmann::json to_json() const;
};

// What one candidate's check found.
struct ConstraintCheck {
  bool met = true;
  double violation = 0.0;           // 0 when met, > 0 otherwise
  std::vector<double> values;       // g_i <= 0 when met, in the order of count()
  MarginPair margins;
  std::vector<ProbeResult> probes;  // empty unless require_stable and the margins are met
};

// Checks `gains` (the probes on the calling thread). Throws InputError for bad settings.
ConstraintCheck check_constraints(const StabilityConstraints& constraints, const std::vector<Scenario>& scenarios,
                                  const Gains& gains, const SimOptions& options);

// check_constraints in two steps, for callers that run the probes themselves (in parallel):
// the margin part, with `check.margins` set, returns whether the probes are to be run; then the
// probe part, with `check.probes` filled (or left empty if they were not to be run).
bool check_margin_constraints(const StabilityConstraints& constraints, ConstraintCheck& check);
void add_probe_constraints(const StabilityConstraints& constraints, ConstraintCheck& check,
                           std::size_t scenario_count);

// The cost an optimiser sees: `cost` if the check is met, otherwise ceiling + 1 + violation.
inline double penalised_cost(double cost, const ConstraintCheck& check, double ceiling) {
  return check.met ? cost : ceiling + 1.0 + check.violation;
}

// The ceiling of the penalty: Σ over the scenarios of the cost of a run charged e_cap at every
// sample (no run costs more).
double cost_ceiling(const std::vector<Scenario>& scenarios, const SimOptions& options);

// {"met", "violation", "discrete_phase_margin_deg", "discrete_max_sensitivity", "probes"}.
nlohmann::json constraint_check_to_json(const ConstraintCheck& check);

}  // namespace fopid
