#include "fopid/tuning/stability_constraints.hpp"

#include <algorithm>
#include <cmath>

#include "fopid/sim/cost.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// What a probe that diverged, could not be fitted or was skipped adds to the violation (e-folds).
constexpr double kProbeFailure = 10.0;
// What an unstable discrete loop adds to the phase-margin term (degrees), and an infinite Ms.
constexpr double kUnstableLoop = 180.0;
constexpr double kInfiniteSensitivity = 1000.0;

}  // namespace

std::size_t StabilityConstraints::count() const {
  return (require_stable ? 1 : 0) + (min_phase_margin_deg ? 1 : 0) + (max_sensitivity ? 1 : 0);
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
  return {{"require_stable", require_stable},
          {"min_phase_margin_deg", optional(min_phase_margin_deg)},
          {"max_sensitivity", optional(max_sensitivity)},
          {"probe_horizon_s", require_stable ? nlohmann::json(probe_horizon_s) : nlohmann::json(nullptr)}};
}

bool check_margin_constraints(const StabilityConstraints& constraints, ConstraintCheck& check) {
  check.values.clear();
  check.violation = 0.0;
  const LoopMargins& d = check.margins.discrete;
  if (constraints.min_phase_margin_deg) {
    const double pm = d.phase_margin_deg.value_or(-180.0);
    double g = *constraints.min_phase_margin_deg - pm;
    if (!d.nyquist.stable) g = std::max(g, 0.0) + kUnstableLoop;
    check.values.push_back(g);
    check.violation += std::max(g, 0.0);
  }
  if (constraints.max_sensitivity) {
    const double ms = d.max_sensitivity;
    const double g = std::isfinite(ms) ? ms - *constraints.max_sensitivity : kInfiniteSensitivity;
    check.values.push_back(g);
    check.violation += std::isfinite(ms) ? std::max(0.0, ms / *constraints.max_sensitivity - 1.0) : kInfiniteSensitivity;
  }
  check.met = check.violation == 0.0;
  return constraints.require_stable && check.met;
}

void add_probe_constraints(const StabilityConstraints& constraints, ConstraintCheck& check,
                           std::size_t scenario_count) {
  if (!constraints.require_stable) return;
  if (check.probes.empty()) {  // skipped: a margin is broken
    check.values.push_back(kProbeFailure);
    check.violation += kProbeFailure * static_cast<double>(scenario_count);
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
  check.values.push_back(worst);
  check.violation += violation;
  check.met = check.violation == 0.0;
}

ConstraintCheck check_constraints(const StabilityConstraints& constraints, const std::vector<Scenario>& scenarios,
                                  const Gains& gains, const SimOptions& options) {
  constraints.validate(scenarios);
  ConstraintCheck check;
  check.margins = stability_margins(gains, common_sample_time(scenarios, "StabilityConstraints"), options.loop);
  if (check_margin_constraints(constraints, check)) {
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

nlohmann::json constraint_check_to_json(const ConstraintCheck& check) {
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json probes = nlohmann::json::array();
  for (const ProbeResult& p : check.probes) probes.push_back(probe_to_json(p));
  const double ms = check.margins.discrete.max_sensitivity;
  return {{"met", check.met},
          {"violation", check.violation},
          {"discrete_phase_margin_deg", optional(check.margins.discrete.phase_margin_deg)},
          {"discrete_max_sensitivity", std::isfinite(ms) ? nlohmann::json(ms) : nlohmann::json(nullptr)},
          {"probes", probes}};
}

}  // namespace fopid
