#pragma once
// The deployability verdict (issue 20, item 3; docs/deploying.md): whether gains can go on the
// robot as they are, judged by checks that each compare one measured value with one threshold.
// A gain set is "deployable" when every check passes.
//
// The checks, in this order (names as the result files record them):
//   inside the box                the search box's bounds (tuning results only): the smallest
//                                 distance of a free parameter to a bound, as a fraction of its
//                                 range, must exceed bound_margin (1 %): a parameter on a bound
//                                 was stopped by the box, not by the problem;
//   peak torque after settling    the largest wheel torque the control law demands once each
//                                 run has settled (settle_time_of), at most the torque limit;
//   saturated samples             the largest fraction of a run's samples at which a wheel's
//                                 demand exceeds the limit, at most max_saturated_fraction (5 %:
//                                 the start's error kick may saturate briefly);
//   runs diverging with the torque limit   the scenarios whose run with the limit applied
//                                 diverges (docs/model.md §5): none;
//   linear loop stable            the discrete loop (analysis/stability.hpp, as the controller
//                                 runs it) without the limit: no unstable closed-loop pole (a
//                                 loop that is stable only through saturation is not deployable);
//   discrete phase margin         at least min_phase_margin_deg (30°);
//   discrete Ms                   the sensitivity peak, at most max_sensitivity (2);
//   long-horizon probe: <id>      each scenario's probe (analysis/probe.hpp, probe_horizon_s, with
//                                 the limit applied): its growth rate below the probe's tolerance,
//                                 and no divergence;
//   steady error: <id>            each scenario's largest position error after its settle time,
//                                 with the limit applied, at most max_steady_error_m;
//   integral action               the integral time T_i (integral_time_s: the time the response to
//                                 a constant error takes to double), at most max_integral_time_s:
//                                 without integral action a constant disturbance leaves a
//                                 constant error;
//   held-out worst draw           robust results: the worst held-out draw's cost, at most
//                                 max_worst_draw_ratio times the gains' nominal cost (with the limit);
//   held-out diverged draws       robust results: the fraction of held-out draws on which some
//                                 scenario diverged, at most max_diverged_fraction (none).
//
// The torque limit judged against (deployment_torque_limit): the thresholds' torque_limit_N_m if
// set, else the scenarios' common robot limit (--tau-max, a robot file), else the uncertainty
// set's fixed limit, else kDefaultDeploymentTorqueLimit_N_m (the default uncertainty set's). Every
// time-domain check runs the scenarios with that limit: the robot as it would be deployed.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

// The default deployment torque limit, N·m per wheel: the default uncertainty set's τmax
// (docs/model.md §7, scenarios/uncertainty.json).
inline constexpr double kDefaultDeploymentTorqueLimit_N_m = 0.5;

struct DeploymentThresholds {
  double bound_margin = 0.01;              // in [0, 0.5): a fraction of each free parameter's range
  std::optional<double> torque_limit_N_m;  // > 0; none: deployment_torque_limit's rule
  double max_saturated_fraction = 0.05;    // in [0, 1]
  double min_phase_margin_deg = 30.0;      // in (0, 90]
  double max_sensitivity = 2.0;            // in (1, 1000]
  double probe_horizon_s = 3600.0;         // ProbeSettings' rule for every scenario
  double settle_time_s = 20.0;             // >= 0 (settle_time_of)
  double max_steady_error_m = 0.1;         // > 0
  double max_integral_time_s = 60.0;       // > 0
  double max_worst_draw_ratio = 2.0;       // >= 1
  double max_diverged_fraction = 0.0;      // in [0, 1]

  // Throws InputError naming the field by its key (to_json's), "DeploymentThresholds::sensitivity = 1:
  // must be in (1, 1000]". A probe horizon that a scenario cannot run is no error: the verdict
  // says so (its probe check fails, "not run").
  void validate() const;
  // Sets the fields named in `text`, "NAME=VALUE,..." with the names of to_json (e.g.
  // "phase_margin_deg=45,torque_limit_N_m=1"); `where` (a flag) names the text in messages.
  // Throws InputError for bad syntax, an unknown or repeated name, or a value that is not a
  // finite number (the ranges are validate's).
  void apply_overrides(const std::string& text, const std::string& where);
  // {"bound_margin", "torque_limit_N_m" (null: the rule), "saturated_fraction",
  //  "phase_margin_deg", "sensitivity", "probe_horizon_s", "settle_time_s", "steady_error_m",
  //  "integral_time_s", "worst_draw_ratio", "diverged_fraction"}.
  nlohmann::json to_json() const;
  // The inverse of to_json; throws InputError naming `where` and the field.
  static DeploymentThresholds from_json(const nlohmann::json& j, const std::string& where);
  bool operator==(const DeploymentThresholds&) const = default;
};

// The names apply_overrides takes, in to_json's order.
const std::vector<std::string>& deployment_threshold_names();

// The limit a verdict judges against, and where it comes from (for people: "--tau-max",
// "the uncertainty set", ...).
struct DeploymentTorqueLimit {
  double limit_N_m = kDefaultDeploymentTorqueLimit_N_m;
  std::string source;
};
DeploymentTorqueLimit deployment_torque_limit(const DeploymentThresholds& thresholds,
                                              const std::vector<Scenario>& scenarios,
                                              const std::optional<UncertaintySet>& uncertainty);

// The integral time T_i of the gains at sample time T0, s: how long the controller's response to
// a constant error takes to double. On an error e held from t = 0 the proportional and integral
// terms give (Kp + Ki t^a / Γ(1 + a)) e; T_i is the t at which that is twice its value at the
// first sample, t = T0:
//     Kp + Ki T_i^a / Γ(1 + a) = 2 (Kp + Ki T0^a / Γ(1 + a)),
//     T_i = (Kp Γ(1 + a) / Ki + 2 T0^a)^(1/a)
// (a = 1: Kp/Ki + 2 T0, the classic integral time Kp/Ki and two samples). It is that growth that
// removes the error a constant disturbance leaves, and the doubling counts the integral term's
// own first value with the proportional one, so a small order cannot pass for integral action by
// a large Ki or a Kp of 0: with a → 0, Ki I^a e tends to Ki e, a proportional term that never
// grows, and T_i ≥ (2 T0^a)^(1/a) = 2^(1/a) T0 grows without bound (an order below ln 2 / ln(T/T0)
// cannot double within T, whatever the gains: 0.108 for 60 s at T0 = 0.1 s). None (no integral
// action) for Ki = 0 or a = 0, and where T_i overflows.
std::optional<double> integral_time_s(const Gains& gains, double sample_time_s);

// One check: `value` against `limit` by its rule.
struct DeploymentCheck {
  std::string name;
  std::optional<double> value;  // none: there is nothing to measure (no crossover, a diverged run)
  double limit = 0.0;
  bool at_most = true;          // passes when value <= limit (false: when value >= limit)
  bool ok = false;
  std::string unit;             // "N m", "deg", "m", "s", "1/s", "" (a number or fraction)
  std::string detail;           // one sentence for people: what was found, and where
};

struct Deployability {
  bool deployable = false;
  std::vector<DeploymentCheck> checks;
  DeploymentThresholds thresholds;  // as given
  DeploymentTorqueLimit torque_limit;
  double nominal_cost = 0.0;  // the criterion over the verdict's runs (the nominal robot with the limit)

  std::size_t failed() const;
};

// A robust result's held-out score of the gains judged (tuning/validation.hpp).
struct HeldOutScore {
  std::int64_t draws = 0;
  double worst_cost = 0.0;
  double diverged_fraction = 0.0;
};

// What a verdict judges: gains, and the controller and runs they are for.
struct DeploymentCase {
  std::vector<Scenario> scenarios;  // as tuned or given (their own limit is replaced by the judged one)
  SimOptions options;
  Gains gains;
  std::optional<Bounds> box;                  // the search box of a tuning result; none: no box check
  std::optional<UncertaintySet> uncertainty;  // a robust result's (for the torque limit's rule)
  std::optional<HeldOutScore> held_out;       // a robust result's score of these gains
};

// The verdict, its probes on `threads` threads (the result does not depend on the count). Throws
// InputError for bad thresholds, gains or options.
Deployability judge_deployability(const DeploymentCase& judged, const DeploymentThresholds& thresholds,
                                  int threads = 1);

// {"verdict": "deployable" | "not deployable", "checks": [{"name", "value" (null: none),
//  "limit", "rule": "at most" | "at least", "ok", "unit", "detail"}], "torque_limit_N_m",
//  "torque_limit_source", "nominal_cost", "thresholds"}.
nlohmann::json deployability_to_json(const Deployability& verdict);
// The inverse; throws InputError naming `where` and the field.
Deployability deployability_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace fopid
