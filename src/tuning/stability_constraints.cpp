#include "fopid/tuning/stability_constraints.hpp"

#include <algorithm>
#include <cmath>

#include "fopid/sim/cost.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/deployability.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// What a probe or a run that diverged, could not be fitted or was skipped adds to the violation
// (e-folds for a probe).
constexpr double kProbeFailure = 10.0;
// What an unstable discrete loop adds to the phase-margin term (degrees), and an infinite Ms or
// a missing integral action.
constexpr double kUnstableLoop = 180.0;
constexpr double kInfiniteSensitivity = 1000.0;
constexpr double kNoIntegralAction = 1000.0;

void check_positive(const std::optional<double>& value, const char* field) {
  if (value && !(std::isfinite(*value) && *value > 0)) {
    throw InputError(std::string("StabilityConstraints::") + field + " = " + format_double(*value) + ": must be > 0");
  }
}

// One constraint's g (<= 0 when met), into the values and the violation.
void add_term(ConstraintCheck& check, double g, double violation) {
  check.values.push_back(g);
  check.violation += violation;
}

}  // namespace

std::size_t StabilityConstraints::count() const {
  return (require_stable ? 1 : 0) + (min_phase_margin_deg ? 1 : 0) + (max_sensitivity ? 1 : 0) +
         (max_integral_time_s ? 1 : 0) + (max_torque_N_m ? 1 : 0) + (max_steady_error_m ? 1 : 0) +
         (max_saturated_fraction ? 1 : 0);
}

void StabilityConstraints::validate(const std::vector<Scenario>& scenarios) const {
  if (min_phase_margin_deg) {
    const double pm = *min_phase_margin_deg;
    if (!(std::isfinite(pm) && pm > 0 && pm <= kMaxPhaseMarginDeg)) {
      throw InputError("StabilityConstraints::min_phase_margin_deg = " + format_double(pm) + ": must be in (0, " +
                       format_double(kMaxPhaseMarginDeg) + "] degrees");
    }
  }
  if (max_sensitivity) {
    const double ms = *max_sensitivity;
    if (!(std::isfinite(ms) && ms > 1 && ms <= kMaxSensitivityLimit)) {
      throw InputError("StabilityConstraints::max_sensitivity = " + format_double(ms) + ": must be in (1, " +
                       format_double(kMaxSensitivityLimit) + "] (Ms >= 1 for every loop of relative degree 2)");
    }
  }
  check_positive(max_torque_N_m, "max_torque_N_m");
  check_positive(max_steady_error_m, "max_steady_error_m");
  check_positive(max_integral_time_s, "max_integral_time_s");
  if (max_saturated_fraction && !(*max_saturated_fraction >= 0 && *max_saturated_fraction <= 1)) {
    throw InputError("StabilityConstraints::max_saturated_fraction = " + format_double(*max_saturated_fraction) +
                     ": must be in [0, 1]");
  }
  if (!(std::isfinite(settle_time_s) && settle_time_s >= 0)) {
    throw InputError("StabilityConstraints::settle_time_s = " + format_double(settle_time_s) + ": must be >= 0");
  }
  if (!require_stable) return;
  for (const Scenario& s : scenarios) {
    try {
      ProbeSettings{probe_horizon_s}.validate(s);
    } catch (const InputError& e) {
      std::string message = e.what();
      const std::string field = "ProbeSettings::horizon_s";
      if (message.rfind(field, 0) == 0) {
        message = "StabilityConstraints::probe_horizon_s" + message.substr(field.size());
      }
      throw InputError(message);
    }
  }
}

nlohmann::json StabilityConstraints::to_json() const {
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json j = {{"require_stable", require_stable},
                      {"min_phase_margin_deg", optional(min_phase_margin_deg)},
                      {"max_sensitivity", optional(max_sensitivity)},
                      {"probe_horizon_s", require_stable ? nlohmann::json(probe_horizon_s) : nlohmann::json(nullptr)}};
  if (max_torque_N_m) j["max_torque_N_m"] = *max_torque_N_m;
  if (max_steady_error_m) j["max_steady_error_m"] = *max_steady_error_m;
  if (max_saturated_fraction) j["max_saturated_fraction"] = *max_saturated_fraction;
  if (max_integral_time_s) j["max_integral_time_s"] = *max_integral_time_s;
  if (runs()) j["settle_time_s"] = settle_time_s;
  return j;
}

bool check_margin_constraints(const StabilityConstraints& constraints, const Gains& gains, double sample_time_s,
                              ConstraintCheck& check) {
  check.values.clear();
  check.violation = 0.0;
  const LoopMargins& d = check.margins.discrete;
  if (constraints.min_phase_margin_deg) {
    const double pm = d.phase_margin_deg.value_or(-180.0);
    double g = *constraints.min_phase_margin_deg - pm;
    if (!d.nyquist.stable) g = std::max(g, 0.0) + kUnstableLoop;
    add_term(check, g, std::max(g, 0.0));
  }
  if (constraints.max_sensitivity) {
    const double ms = d.max_sensitivity;
    const double g = std::isfinite(ms) ? ms - *constraints.max_sensitivity : kInfiniteSensitivity;
    add_term(check, g,
             std::isfinite(ms) ? std::max(0.0, ms / *constraints.max_sensitivity - 1.0) : kInfiniteSensitivity);
  }
  if (constraints.max_integral_time_s) {
    check.integral_time_s = integral_time_s(gains, sample_time_s);
    const double g = check.integral_time_s
                         ? std::log(std::max(*check.integral_time_s, 1e-300) / *constraints.max_integral_time_s)
                         : kNoIntegralAction;
    add_term(check, g, std::max(g, 0.0));
  }
  check.met = check.violation == 0.0;
  return constraints.runs() && check.met;
}

bool add_run_constraints(const StabilityConstraints& constraints, ConstraintCheck& check,
                         std::size_t scenario_count) {
  if (!constraints.runs()) return constraints.require_stable && check.met;
  const double count = static_cast<double>(scenario_count);
  const auto skipped = [&](const std::optional<double>& given) {
    if (given) add_term(check, kProbeFailure, kProbeFailure * count);
  };
  if (check.runs.empty()) {  // skipped: a margin is broken
    skipped(constraints.max_torque_N_m);
    skipped(constraints.max_steady_error_m);
    skipped(constraints.max_saturated_fraction);
    check.met = false;
    return false;
  }
  double peak = 0.0, error = 0.0, saturated = 0.0, diverged = 0.0;
  for (const RunProfile& run : check.runs) {
    peak = std::max(peak, run.settled_peak_demand_N_m);
    error = std::max(error, run.settled_error_m);
    saturated = std::max(saturated, run.saturated_fraction());
    diverged += run.diverged ? 1.0 : 0.0;
  }
  // A diverged run's measurements stop at its divergence: it breaks every run constraint.
  const double diverging = diverged > 0 ? kProbeFailure : 0.0;
  if (constraints.max_torque_N_m) {
    const double g = peak / *constraints.max_torque_N_m - 1.0 + diverging;
    add_term(check, g, std::max(g, 0.0));
  }
  if (constraints.max_steady_error_m) {
    const double g = error / *constraints.max_steady_error_m - 1.0 + diverging;
    add_term(check, g, std::max(g, 0.0));
  }
  if (constraints.max_saturated_fraction) {
    const double g = saturated - *constraints.max_saturated_fraction + diverging;
    add_term(check, g, std::max(g, 0.0));
  }
  check.violation += kProbeFailure * diverged;
  check.met = check.violation == 0.0;
  return constraints.require_stable && check.met;
}

void add_probe_constraints(const StabilityConstraints& constraints, ConstraintCheck& check,
                           std::size_t scenario_count) {
  if (!constraints.require_stable) return;
  if (check.probes_deferred) {  // cannot become the best point: counted as met, unprobed
    add_term(check, -kProbeFailure, 0.0);
    return;
  }
  if (check.probes.empty()) {  // skipped: another constraint is broken
    add_term(check, kProbeFailure, kProbeFailure * static_cast<double>(scenario_count));
    check.met = false;
    return;
  }
  double worst = -kProbeFailure;  // every probe's g is above this
  double violation = 0.0;
  for (const ProbeResult& p : check.probes) {
    const bool fitted = p.growth_rate_per_s.has_value();
    const double excess = fitted ? (*p.growth_rate_per_s - p.tolerance_per_s) * p.horizon_s : kProbeFailure;
    const double g = p.diverged && fitted ? std::max(excess, 0.0) + kProbeFailure : excess;
    // The fitted excess of a stable probe is < 0 (σ < tolerance) unless it diverged.
    worst = std::max(worst, g);
    if (!p.stable) violation += std::max(g, 1e-9);
  }
  add_term(check, worst, violation);
  check.met = check.violation == 0.0;
}

RunProfile constraint_run(const StabilityConstraints& constraints, const Scenario& scenario, const Gains& gains,
                          const SimOptions& options) {
  SimOptions traced = options;
  traced.record_trace = true;
  const SimResult run = simulate(CompiledScenario(scenario), gains, traced);
  return profile_run(scenario, run, constraints.settle_time_s, scenario.robot.tau_max_N_m);
}

ConstraintCheck check_constraints(const StabilityConstraints& constraints, const std::vector<Scenario>& scenarios,
                                  const Gains& gains, const SimOptions& options) {
  constraints.validate(scenarios);
  ConstraintCheck check;
  const double T0 = common_sample_time(scenarios, "StabilityConstraints");
  check.margins = stability_margins(gains, T0, options.loop);
  if (check_margin_constraints(constraints, gains, T0, check)) {
    for (const Scenario& s : scenarios) check.runs.push_back(constraint_run(constraints, s, gains, options));
  }
  if (add_run_constraints(constraints, check, scenarios.size())) {
    for (const Scenario& s : scenarios) {
      check.probes.push_back(probe_scenario(s, gains, options, {constraints.probe_horizon_s}));
    }
  }
  add_probe_constraints(constraints, check, scenarios.size());
  return check;
}

double cost_ceiling(const std::vector<Scenario>& scenarios, const SimOptions& options) {
  double total = 0.0;
  for (const Scenario& s : scenarios) {
    CostAccumulator worst(s.sample_time_s, s.sample_count(), options.error_cap);
    worst.charge_divergence(0);
    total += worst.metrics().cost(options.criterion, options.channel_weights);
  }
  return total;
}

nlohmann::json constraint_check_to_json(const StabilityConstraints& constraints, const ConstraintCheck& check) {
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json probes = nlohmann::json::array();
  for (const ProbeResult& p : check.probes) probes.push_back(probe_to_json(p));
  const double ms = check.margins.discrete.max_sensitivity;
  nlohmann::json j = {{"met", check.met},
                      {"violation", check.violation},
                      {"discrete_phase_margin_deg", optional(check.margins.discrete.phase_margin_deg)},
                      {"discrete_max_sensitivity", std::isfinite(ms) ? nlohmann::json(ms) : nlohmann::json(nullptr)},
                      {"probes", probes}};
  if (constraints.max_integral_time_s) j["integral_time_s"] = optional(check.integral_time_s);
  if (constraints.runs()) {
    nlohmann::json runs = nlohmann::json::array();
    for (const RunProfile& r : check.runs) {
      runs.push_back({{"scenario", r.scenario},
                      {"settled_peak_torque_N_m", r.settled_peak_demand_N_m},
                      {"saturated_fraction", r.saturated_fraction()},
                      {"steady_error_m", r.settled_error_m},
                      {"diverged", r.diverged}});
    }
    j["runs"] = runs;
  }
  return j;
}

}  // namespace fopid
