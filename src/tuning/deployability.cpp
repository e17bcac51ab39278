#include "fopid/tuning/deployability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "engine/parallel_for.hpp"
#include "fopid/analysis/probe.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/sim/run_profile.hpp"
#include "fopid/support/errors.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// One row of the thresholds' table: the name of to_json and apply_overrides, the member, and the
// rule it must keep.
struct ThresholdField {
  const char* name;
  double DeploymentThresholds::*member;
  NumberRule rule;
  const char* rule_text;
};

const std::vector<ThresholdField>& threshold_fields() {
  static const std::vector<ThresholdField> fields = {
      {"bound_margin", &DeploymentThresholds::bound_margin, {0.0, true, 0.5, false}, "must be in [0, 0.5)"},
      {"saturated_fraction", &DeploymentThresholds::max_saturated_fraction, NumberRule::closed(0, 1),
       "must be in [0, 1]"},
      {"phase_margin_deg", &DeploymentThresholds::min_phase_margin_deg, {0.0, false, 90.0, true},
       "must be in (0, 90] degrees"},
      {"sensitivity", &DeploymentThresholds::max_sensitivity, {1.0, false, 1000.0, true},
       "must be in (1, 1000] (Ms >= 1 for every loop of relative degree 2)"},
      {"probe_horizon_s", &DeploymentThresholds::probe_horizon_s,
       NumberRule::closed(kMinProbeHorizon_s, kMaxProbeHorizon_s), "must be in [100, 100000] s"},
      {"settle_time_s", &DeploymentThresholds::settle_time_s, NumberRule::non_negative(), "must be >= 0"},
      {"steady_error_m", &DeploymentThresholds::max_steady_error_m, NumberRule::positive(), "must be > 0"},
      {"integral_time_s", &DeploymentThresholds::max_integral_time_s, NumberRule::positive(), "must be > 0"},
      {"worst_draw_ratio", &DeploymentThresholds::max_worst_draw_ratio, {1.0, true, std::nullopt, true},
       "must be >= 1"},
      {"diverged_fraction", &DeploymentThresholds::max_diverged_fraction, NumberRule::closed(0, 1),
       "must be in [0, 1]"},
  };
  return fields;
}

constexpr const char* kTorqueLimitName = "torque_limit_N_m";

// Four significant digits, for the sentences of the checks.
std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

std::string percent(double fraction) { return num(100.0 * fraction) + " %"; }

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i > 0 ? ", " : "") + items[i];
  return out;
}

DeploymentCheck check(std::string name, std::optional<double> value, double limit, bool at_most, std::string unit,
                      std::string detail) {
  const bool ok = value.has_value() && (at_most ? *value <= limit : *value >= limit);
  return {std::move(name), value, limit, at_most, ok, std::move(unit), std::move(detail)};
}

// The box check: the smallest distance of a free parameter to a bound, as a fraction of its range.
DeploymentCheck box_check(const Gains& gains, const Bounds& box, double margin) {
  const ParameterVector p = gains.to_vector();
  std::optional<double> nearest;
  std::vector<std::string> on_bound;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const double lo = box.lower[i], hi = box.upper[i];
    if (!(hi > lo)) continue;  // held at a value (--fix): its box is that value
    const double to_lower = (p[i] - lo) / (hi - lo), to_upper = (hi - p[i]) / (hi - lo);
    const double distance = std::min(to_lower, to_upper);
    nearest = nearest ? std::min(*nearest, distance) : distance;
    if (distance <= margin) {
      on_bound.push_back(std::string(kParameterNames[i]) + " = " + num(p[i]) + " at its " +
                         (to_lower <= to_upper ? "lower bound " + num(lo) : "upper bound " + num(hi)));
    }
  }
  if (!nearest) return check("inside the box", 1.0, margin, false, "", "every parameter is held at a value");
  std::string detail = on_bound.empty()
                           ? "every free parameter at least " + percent(*nearest) + " of its range from a bound"
                           : join(on_bound) + " (within " + percent(margin) +
                                 " of the range): the box stopped the search, not the problem";
  DeploymentCheck c = check("inside the box", nearest, margin, false, "", detail);
  c.ok = *nearest > margin;  // on the margin counts as on the bound
  return c;
}

std::string seconds(double s) { return num(s) + " s"; }

// The worst of the discrete margins over the scenarios' sample times.
struct LoopFindings {
  int unstable_poles = 0;
  bool marginal = false;
  std::optional<double> phase_margin_deg;  // the smallest; none if some loop has no crossover
  bool some_without_crossover = false;
  double max_sensitivity = 0.0;
};

LoopFindings loop_findings(const Gains& gains, const std::vector<Scenario>& scenarios, const LoopElements& loop) {
  std::set<double> sample_times;
  for (const Scenario& s : scenarios) sample_times.insert(s.sample_time_s);
  LoopFindings out;
  for (const double T0 : sample_times) {
    const LoopMargins d = stability_margins(gains, T0, loop).discrete;
    out.unstable_poles = std::max(out.unstable_poles, d.nyquist.unstable_closed_loop_poles);
    out.marginal = out.marginal || d.nyquist.marginal || d.nyquist.uncontrolled_origin;
    if (!d.phase_margin_deg) {
      out.some_without_crossover = true;
    } else if (!out.phase_margin_deg || *d.phase_margin_deg < *out.phase_margin_deg) {
      out.phase_margin_deg = d.phase_margin_deg;
    }
    out.max_sensitivity = std::max(out.max_sensitivity, d.max_sensitivity);
  }
  if (out.some_without_crossover) out.phase_margin_deg.reset();
  return out;
}

std::vector<DeploymentCheck> loop_checks(const DeploymentCase& judged, const DeploymentThresholds& t) {
  const LoopFindings f = loop_findings(judged.gains, judged.scenarios, judged.options.loop);
  const std::string law = judged.options.controller.structure == ControlStructure::paper
                              ? "; the paper's law adds the lateral mode m d v / I of erratum E8, which the probes judge"
                              : "";
  std::vector<DeploymentCheck> out;
  const std::optional<double> poles = f.marginal ? std::nullopt : std::optional<double>(f.unstable_poles);
  out.push_back(check("linear loop stable", poles, 0.0, true, "",
                      (f.marginal ? std::string("poles on the stability boundary (a marginal loop)")
                       : f.unstable_poles == 0
                           ? std::string("no unstable closed-loop pole (Nyquist, the discrete loop without the limit)")
                           : std::to_string(f.unstable_poles) +
                                 " unstable closed-loop poles: without the limit the loop grows, so it could hold only "
                                 "through saturation") +
                          law));
  out.push_back(check("discrete phase margin", f.phase_margin_deg, t.min_phase_margin_deg, false, "deg",
                      f.phase_margin_deg ? num(*f.phase_margin_deg) + "° at the gain crossover"
                                         : std::string("no gain crossover: the loop gain never falls through 1")));
  const std::optional<double> ms =
      std::isfinite(f.max_sensitivity) ? std::optional<double>(f.max_sensitivity) : std::nullopt;
  out.push_back(check("discrete Ms", ms, t.max_sensitivity, true, "",
                      ms ? "the largest |1/(1 + L)| is " + num(*ms) : std::string("1 + L vanishes on the band")));
  return out;
}

// The run of every scenario with the judged limit, and its profile.
struct LimitedRun {
  Scenario scenario;
  RunProfile profile;
  double cost = 0.0;
};

std::vector<DeploymentCheck> torque_checks(const std::vector<LimitedRun>& runs, const DeploymentTorqueLimit& limit,
                                           const DeploymentThresholds& t) {
  double settled_peak = 0.0, peak = 0.0, saturated = 0.0;
  std::string settled_peak_at, peak_at, saturated_at;
  std::vector<std::string> diverged;
  for (const LimitedRun& r : runs) {
    const RunProfile& p = r.profile;
    if (p.settled_peak_demand_N_m >= settled_peak) {
      settled_peak = p.settled_peak_demand_N_m;
      settled_peak_at = r.scenario.id;
    }
    if (p.peak_demand_N_m >= peak) {
      peak = p.peak_demand_N_m;
      peak_at = r.scenario.id;
    }
    if (p.saturated_fraction() >= saturated) {
      saturated = p.saturated_fraction();
      saturated_at = r.scenario.id;
    }
    if (p.diverged) diverged.push_back(r.scenario.id);
  }
  const std::string against = " (" + limit.source + ")";
  std::vector<DeploymentCheck> out;
  out.push_back(check("peak torque after settling", settled_peak, limit.limit_N_m, true, "N m",
                      num(settled_peak) + " N·m demanded per wheel once settled (" + settled_peak_at + "); " +
                          num(peak) + " N·m at the most (" + peak_at + "), against the limit of " +
                          num(limit.limit_N_m) + " N·m" + against));
  out.push_back(check("saturated samples", saturated, t.max_saturated_fraction, true, "",
                      percent(saturated) + " of the samples of " + saturated_at +
                          " ask a wheel for more than the limit, the most of any scenario"));
  out.push_back(check("runs diverging with the torque limit", static_cast<double>(diverged.size()), 0.0, true, "",
                      diverged.empty() ? "every scenario's run with the limit applied converges"
                                       : "with the limit applied, " + join(diverged) + " diverge" +
                                             (diverged.size() == 1 ? "s" : "")));
  return out;
}

DeploymentCheck probe_check(const ProbeResult& p) {
  std::string detail;
  if (p.diverged) {
    detail = "diverges" + (p.diverged_at_s ? " at " + seconds(*p.diverged_at_s) : std::string()) + " of " +
             seconds(p.horizon_s);
  } else if (!p.growth_rate_per_s) {
    detail = "no window could be fitted";
  } else if (p.stable) {
    detail = "stable over " + seconds(p.horizon_s) + " (lateral error growth rate " + num(*p.growth_rate_per_s) +
             " /s)";
  } else {
    detail = "unstable over " + seconds(p.horizon_s) + ": the lateral error " +
             (p.doubling_time_s ? "doubles every " + seconds(*p.doubling_time_s) : std::string("grows"));
  }
  DeploymentCheck c = check("long-horizon probe: " + p.scenario, p.growth_rate_per_s, p.tolerance_per_s, true,
                            "1/s", detail);
  c.ok = p.stable;  // below the tolerance and never diverged
  return c;
}

DeploymentCheck integral_check(const Gains& gains, double sample_time_s, double limit) {
  const std::optional<double> t = integral_time_s(gains, sample_time_s);
  std::string detail;
  if (t) {
    detail = "the response to a constant error doubles (the integral term's growth) in " + seconds(*t);
  } else if (gains.Ki == 0.0) {
    detail = "none: Ki = 0";
  } else if (gains.a == 0.0) {
    detail = "none: with a = 0, Ki I^a e = Ki e is a second proportional term";
  } else {
    detail = "none to speak of: the response to a constant error would take longer than 1e300 s to double";
  }
  return check("integral action", t, limit, true, "s", detail);
}

}  // namespace

const std::vector<std::string>& deployment_threshold_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ThresholdField& f : threshold_fields()) out.emplace_back(f.name);
    out.insert(out.begin() + 1, kTorqueLimitName);
    return out;
  }();
  return names;
}

void DeploymentThresholds::validate() const {
  for (const ThresholdField& f : threshold_fields()) {
    const double value = this->*f.member;
    if (!f.rule.accepts(value)) {
      throw InputError("DeploymentThresholds::" + std::string(f.name) + " = " + format_double(value) + ": " +
                       f.rule_text);  // named by its key, as --verdict-thresholds takes it
    }
  }
  if (torque_limit_N_m && !(std::isfinite(*torque_limit_N_m) && *torque_limit_N_m > 0)) {
    throw InputError("DeploymentThresholds::torque_limit_N_m = " + format_double(*torque_limit_N_m) +
                     ": must be > 0");
  }
}

void DeploymentThresholds::apply_overrides(const std::string& text, const std::string& where) {
  DeploymentThresholds changed = *this;  // unchanged if the text is bad
  if (trim(text).empty()) throw InputError(where + " = \"\": expected NAME=VALUE[,...]");
  std::set<std::string> seen;
  for (const std::string& item : split(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError(where + " item \"" + item + "\": expected NAME=VALUE");
    const std::string name = trim(item.substr(0, eq));
    if (!seen.insert(name).second) throw InputError(where + " " + name + ": given twice");
    const double value = parse_double(trim(item.substr(eq + 1)), where + " " + name);
    if (name == kTorqueLimitName) {
      changed.torque_limit_N_m = value;
      continue;
    }
    const auto& fields = threshold_fields();
    const auto field = std::find_if(fields.begin(), fields.end(), [&](const ThresholdField& f) { return name == f.name; });
    if (field == fields.end()) {
      std::string names;
      for (const std::string& n : deployment_threshold_names()) names += (names.empty() ? "" : ", ") + n;
      throw InputError(where + " \"" + name + "\": unknown threshold (expected one of: " + names + ")");
    }
    changed.*(field->member) = value;
  }
  *this = changed;
}

nlohmann::json DeploymentThresholds::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const ThresholdField& f : threshold_fields()) j[f.name] = this->*f.member;
  j[kTorqueLimitName] = torque_limit_N_m ? nlohmann::json(*torque_limit_N_m) : nlohmann::json(nullptr);
  return j;
}

DeploymentThresholds DeploymentThresholds::from_json(const nlohmann::json& j, const std::string& where) {
  const ObjectReader reader(j, where, "");
  DeploymentThresholds t;
  for (const ThresholdField& f : threshold_fields()) t.*(f.member) = reader.number(f.name, f.rule);
  t.torque_limit_N_m = reader.optional_number(kTorqueLimitName, NumberRule::positive());
  reader.finish();
  return t;
}

DeploymentTorqueLimit deployment_torque_limit(const DeploymentThresholds& thresholds,
                                              const std::vector<Scenario>& scenarios,
                                              const std::optional<UncertaintySet>& uncertainty) {
  if (thresholds.torque_limit_N_m) return {*thresholds.torque_limit_N_m, "the threshold torque_limit_N_m"};
  if (!scenarios.empty() && scenarios.front().robot.tau_max_N_m &&
      std::all_of(scenarios.begin(), scenarios.end(), [&](const Scenario& s) {
        return s.robot.tau_max_N_m == scenarios.front().robot.tau_max_N_m;
      })) {
    return {*scenarios.front().robot.tau_max_N_m, "the robot's limit, as tuned"};
  }
  if (uncertainty && uncertainty->defaults.tau_max_N_m) {
    if (const auto* fixed = std::get_if<FixedValue>(&*uncertainty->defaults.tau_max_N_m)) {
      return {fixed->value, "the uncertainty set's limit"};
    }
  }
  return {kDefaultDeploymentTorqueLimit_N_m, "the default limit: the default uncertainty set's"};
}

std::optional<double> integral_time_s(const Gains& g, double sample_time_s) {
  if (!(g.Ki > 0.0) || !(g.a > 0.0)) return std::nullopt;
  const double log_time =
      std::log(g.Kp * std::tgamma(1.0 + g.a) / g.Ki + 2.0 * std::pow(sample_time_s, g.a)) / g.a;
  if (!(log_time < std::log(1e300))) return std::nullopt;
  return std::exp(log_time);
}

std::size_t Deployability::failed() const {
  return static_cast<std::size_t>(
      std::count_if(checks.begin(), checks.end(), [](const DeploymentCheck& c) { return !c.ok; }));
}

Deployability judge_deployability(const DeploymentCase& judged, const DeploymentThresholds& thresholds,
                                  int threads) {
  thresholds.validate();
  check_simulation_gains(judged.gains, "DeploymentCase::gains");
  if (judged.scenarios.empty()) throw InputError("DeploymentCase::scenarios: empty (nothing to judge)");
  Deployability out;
  out.thresholds = thresholds;
  out.torque_limit = deployment_torque_limit(thresholds, judged.scenarios, judged.uncertainty);

  // The robot as it would be deployed: every scenario with the judged limit.
  std::vector<LimitedRun> runs;
  for (Scenario s : judged.scenarios) {
    s.robot.tau_max_N_m = out.torque_limit.limit_N_m;
    runs.push_back({std::move(s), {}, 0.0});
  }
  SimOptions traced = judged.options;
  traced.record_trace = true;
  std::vector<std::optional<ProbeResult>> probes(runs.size());
  std::vector<std::string> probe_refused(runs.size());
  // Runs first, probes after: item i < n is scenario i's run, n + i its probe.
  const std::size_t n = runs.size();
  parallel_for(2 * n, std::max(1, threads), [&](std::size_t item) {
    LimitedRun& r = runs[item % n];
    if (item < n) {
      const SimResult result = simulate(CompiledScenario(r.scenario), judged.gains, traced);
      r.profile = profile_run(r.scenario, result, thresholds.settle_time_s, out.torque_limit.limit_N_m);
      r.cost = result.cost;
      return;
    }
    const ProbeSettings settings{thresholds.probe_horizon_s};
    try {
      settings.validate(r.scenario);
    } catch (const InputError& e) {
      probe_refused[item - n] = e.what();
      return;
    }
    probes[item - n] = probe_scenario(r.scenario, judged.gains, judged.options, settings);
  });

  if (judged.box) out.checks.push_back(box_check(judged.gains, *judged.box, thresholds.bound_margin));
  for (DeploymentCheck& c : torque_checks(runs, out.torque_limit, thresholds)) out.checks.push_back(std::move(c));
  for (DeploymentCheck& c : loop_checks(judged, thresholds)) out.checks.push_back(std::move(c));
  for (std::size_t i = 0; i < n; ++i) {
    if (probes[i]) {
      out.checks.push_back(probe_check(*probes[i]));
    } else {
      out.checks.push_back(check("long-horizon probe: " + runs[i].scenario.id, std::nullopt, 0.0, true, "1/s",
                                 "not run: " + probe_refused[i]));
    }
  }
  for (const LimitedRun& r : runs) {
    const RunProfile& p = r.profile;
    const std::optional<double> error = p.diverged ? std::nullopt : std::optional<double>(p.settled_error_m);
    out.checks.push_back(check("steady error: " + r.scenario.id, error, thresholds.max_steady_error_m, true, "m",
                               p.diverged ? "the run with the limit diverges"
                                          : "the largest position error after " + seconds(p.settle_time_s) +
                                                " is " + num(p.settled_error_m) + " m"));
  }
  double slowest_T0 = 0.0;  // the longest integral time: the scenarios' largest T0 (T0^a grows with T0)
  for (const Scenario& s : judged.scenarios) slowest_T0 = std::max(slowest_T0, s.sample_time_s);
  out.checks.push_back(integral_check(judged.gains, slowest_T0, thresholds.max_integral_time_s));
  for (const LimitedRun& r : runs) out.nominal_cost += r.cost;  // in scenario order, as a draw's cost is summed
  if (judged.held_out) {
    const double nominal = out.nominal_cost;
    const HeldOutScore& h = *judged.held_out;
    const double limit = thresholds.max_worst_draw_ratio * nominal;
    out.checks.push_back(check("held-out worst draw", h.worst_cost, limit, true, "",
                               "the worst of " + std::to_string(h.draws) + " held-out draws costs " +
                                   num(h.worst_cost) + ", " + num(h.worst_cost / nominal) +
                                   " times the nominal robot's " + num(nominal) + " (with the limit)"));
    out.checks.push_back(check("held-out diverged draws", h.diverged_fraction, thresholds.max_diverged_fraction, true,
                               "", percent(h.diverged_fraction) + " of " + std::to_string(h.draws) +
                                       " held-out draws diverge on some scenario"));
  }
  out.deployable = out.failed() == 0;
  return out;
}

nlohmann::json deployability_to_json(const Deployability& verdict) {
  nlohmann::json checks = nlohmann::json::array();
  for (const DeploymentCheck& c : verdict.checks) {
    checks.push_back({{"name", c.name},
                      {"value", c.value ? nlohmann::json(*c.value) : nlohmann::json(nullptr)},
                      {"limit", c.limit},
                      {"rule", c.at_most ? "at most" : "at least"},
                      {"ok", c.ok},
                      {"unit", c.unit},
                      {"detail", c.detail}});
  }
  return {{"verdict", verdict.deployable ? "deployable" : "not deployable"},
          {"checks", checks},
          {"torque_limit_N_m", verdict.torque_limit.limit_N_m},
          {"torque_limit_source", verdict.torque_limit.source},
          {"nominal_cost", verdict.nominal_cost},
          {"thresholds", verdict.thresholds.to_json()}};
}

Deployability deployability_from_json(const nlohmann::json& j, const std::string& where) {
  const ObjectReader reader(j, where, "deployability");
  Deployability out;
  const std::string verdict = reader.string("verdict");
  if (verdict != "deployable" && verdict != "not deployable") {
    reader.fail("verdict", " = \"" + verdict + "\": must be \"deployable\" or \"not deployable\"");
  }
  out.deployable = verdict == "deployable";
  for (const ObjectReader& c : reader.object_array("checks")) {
    DeploymentCheck check;
    check.name = c.string("name");
    check.value = c.optional_number("value", NumberRule::any());
    check.limit = c.number("limit", NumberRule::any());
    const std::string rule = c.string("rule");
    if (rule != "at most" && rule != "at least") c.fail("rule", " = \"" + rule + "\": must be \"at most\" or \"at least\"");
    check.at_most = rule == "at most";
    const nlohmann::json& ok = c.field("ok");
    if (!ok.is_boolean()) c.fail("ok", ": must be true or false");
    check.ok = ok.get<bool>();
    check.unit = c.string("unit");
    check.detail = c.string("detail");
    c.finish();
    out.checks.push_back(std::move(check));
  }
  if (out.deployable != (out.failed() == 0)) {
    reader.fail("verdict", " = \"" + verdict + "\": disagrees with its checks (" + std::to_string(out.failed()) +
                               " fail)");
  }
  out.torque_limit.limit_N_m = reader.number("torque_limit_N_m", NumberRule::positive());
  out.torque_limit.source = reader.string("torque_limit_source");
  out.nominal_cost = reader.number("nominal_cost", NumberRule::non_negative());
  out.thresholds = DeploymentThresholds::from_json(reader.field("thresholds"), reader.where("thresholds"));
  reader.finish();
  return out;
}

}  // namespace fopid
