#include "fopid/model/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "fopid/support/counter_random.hpp"
#include "fopid/support/errors.hpp"
#include "model/builtin_scenarios.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// ---- distributions -----------------------------------------------------------------------------

double clamp_to(double x, double low, double high) { return std::min(std::max(x, low), high); }

double truncated_normal_quantile(const TruncatedNormal& n, double u) {
  if (n.sd == 0.0) return n.mean;
  // Φ at the bounds; the file rules put the mean inside, so lower <= 1/2 <= upper.
  const double lower = standard_normal_cdf((n.low - n.mean) / n.sd);
  const double upper = standard_normal_cdf((n.high - n.mean) / n.sd);
  double p = lower + u * (upper - lower);
  // Far bounds make Φ 0 or 1 in doubles; keep p inside (0, 1), where the quantile is finite.
  p = clamp_to(p, 0x1p-1022, std::nextafter(1.0, 0.0));
  return clamp_to(n.mean + n.sd * standard_normal_quantile(p), n.low, n.high);
}

// The smallest and largest values a distribution can give.
std::array<double, 2> support_of(const Distribution& distribution) {
  if (const auto* f = std::get_if<FixedValue>(&distribution)) return {f->value, f->value};
  if (const auto* u = std::get_if<UniformRange>(&distribution)) return {u->low, u->high};
  if (const auto* l = std::get_if<LogUniformRange>(&distribution)) return {l->low, l->high};
  const auto& n = std::get<TruncatedNormal>(distribution);
  return {n.low, n.high};
}

// The range of a robot parameter over every draw, for the scenario's nominal value.
std::array<double, 2> range_of(const std::optional<ParameterSpec>& spec, double nominal) {
  if (!spec) return {nominal, nominal};
  const auto [low, high] = support_of(spec->distribution);
  if (!spec->scale) return {low, high};
  return {std::min(nominal * low, nominal * high), std::max(nominal * low, nominal * high)};
}

Distribution distribution_from(const ObjectReader& r, const NumberRule& support) {
  const std::string type = r.string("type");
  const auto ordered = [&r](double low, double high) {
    if (!(low < high)) {
      r.fail("high", " = " + format_double(high) + ": must be > low (" + format_double(low) +
                         "): the range is empty or inverted (a single value is {\"type\": \"fixed\"})");
    }
  };
  Distribution d;
  if (type == "fixed") {
    d = FixedValue{r.number("value", support)};
  } else if (type == "uniform") {
    const UniformRange u{r.number("low", support), r.number("high", support)};
    ordered(u.low, u.high);
    if (!std::isfinite(u.high - u.low)) {
      r.fail("high", " = " + format_double(u.high) + ": high - low must be a finite number");
    }
    d = u;
  } else if (type == "log_uniform") {
    const LogUniformRange l{r.number("low", support), r.number("high", support)};
    if (!(l.low > 0.0)) {
      r.fail("low", " = " + format_double(l.low) + ": must be > 0 (a log-uniform range)");
    }
    ordered(l.low, l.high);
    d = l;
  } else if (type == "normal") {
    const TruncatedNormal n{r.number("mean", support), r.number("sd", NumberRule::non_negative()),
                            r.number("low", support), r.number("high", support)};
    ordered(n.low, n.high);
    if (n.mean < n.low || n.mean > n.high) {
      r.fail("mean", " = " + format_double(n.mean) + ": must lie in [low, high] = [" +
                         format_double(n.low) + ", " + format_double(n.high) + "]");
    }
    d = n;
  } else {
    r.fail("type", " = \"" + type +
                       "\": unknown distribution (expected one of: fixed, uniform, log_uniform, normal)");
  }
  r.finish();
  return d;
}

nlohmann::json distribution_to_json(const Distribution& distribution) {
  if (const auto* f = std::get_if<FixedValue>(&distribution)) {
    return {{"type", "fixed"}, {"value", f->value}};
  }
  if (const auto* u = std::get_if<UniformRange>(&distribution)) {
    return {{"type", "uniform"}, {"low", u->low}, {"high", u->high}};
  }
  if (const auto* l = std::get_if<LogUniformRange>(&distribution)) {
    return {{"type", "log_uniform"}, {"low", l->low}, {"high", l->high}};
  }
  const auto& n = std::get<TruncatedNormal>(distribution);
  return {{"type", "normal"}, {"mean", n.mean}, {"sd", n.sd}, {"low", n.low}, {"high", n.high}};
}

// ---- blocks ------------------------------------------------------------------------------------

// A robot parameter of a block: its two keys and what values make sense.
struct RobotField {
  const char* value_key;  // the value itself, in the unit the key names
  const char* scale_key;  // a factor of the scenario's nominal value
  NumberRule support;     // of the value and of the factor
  std::optional<ParameterSpec> UncertaintyBlock::*member;
};

const std::array<RobotField, 5>& robot_fields() {
  static const std::array<RobotField, 5> fields = {{
      {"mass_kg", "mass_scale", NumberRule::positive(), &UncertaintyBlock::mass},
      {"inertia_kg_m2", "inertia_scale", NumberRule::positive(), &UncertaintyBlock::inertia},
      {"cg_offset_m", "cg_offset_scale", NumberRule::any(), &UncertaintyBlock::cg_offset},
      {"wheel_radius_right_m", "wheel_radius_right_scale", NumberRule::positive(),
       &UncertaintyBlock::wheel_radius_right},
      {"wheel_radius_left_m", "wheel_radius_left_scale", NumberRule::positive(),
       &UncertaintyBlock::wheel_radius_left},
  }};
  return fields;
}

// A loop element of a block (docs/model.md §11): its key and what values make sense.
struct LoopField {
  const char* key;
  NumberRule support;
  std::optional<Distribution> UncertaintyBlock::*member;
};

const std::array<LoopField, 3>& loop_fields() {
  static const std::array<LoopField, 3> fields = {{
      {"derivative_filter_s", NumberRule::non_negative(), &UncertaintyBlock::derivative_filter_s},
      {"latency_samples", NumberRule::closed(0.0, kMaxDrawnLatencySamples), &UncertaintyBlock::latency_samples},
      {"torque_rate_limit_N_m_s", NumberRule::positive(), &UncertaintyBlock::torque_rate_limit_N_m_s},
  }};
  return fields;
}

ExtraDisturbanceSpec extra_disturbance_from(const ObjectReader& r) {
  const std::string type = r.string("type");
  ExtraDisturbanceSpec spec;
  if (type == "sinusoid") {
    spec.active = true;
    spec.amplitude_right_N_m = distribution_from(r.object("amplitude_right_N_m"), NumberRule::any());
    spec.amplitude_left_N_m = distribution_from(r.object("amplitude_left_N_m"), NumberRule::any());
    spec.frequency_rad_s = distribution_from(r.object("frequency_rad_s"), NumberRule::non_negative());
    spec.phase_rad = distribution_from(r.object("phase_rad"), NumberRule::any());
  } else if (type != "none") {
    r.fail("type", " = \"" + type + "\": unknown disturbance type (expected one of: none, sinusoid)");
  }
  r.finish();
  return spec;
}

nlohmann::json extra_disturbance_to_json(const ExtraDisturbanceSpec& spec) {
  if (!spec.active) return {{"type", "none"}};
  return {{"type", "sinusoid"},
          {"amplitude_right_N_m", distribution_to_json(spec.amplitude_right_N_m)},
          {"amplitude_left_N_m", distribution_to_json(spec.amplitude_left_N_m)},
          {"frequency_rad_s", distribution_to_json(spec.frequency_rad_s)},
          {"phase_rad", distribution_to_json(spec.phase_rad)}};
}

UncertaintyBlock block_from(const ObjectReader& r) {
  UncertaintyBlock block;
  for (const RobotField& field : robot_fields()) {
    if (r.has(field.value_key) && r.has(field.scale_key)) {
      r.fail(field.scale_key, std::string(": given with ") + field.value_key +
                                  ": give one of them (the value itself, or a factor of the "
                                  "scenario's nominal value)");
    }
    if (const auto value = r.optional_object(field.value_key)) {
      block.*field.member = ParameterSpec{distribution_from(*value, field.support), false};
    }
    if (const auto scale = r.optional_object(field.scale_key)) {
      block.*field.member = ParameterSpec{distribution_from(*scale, field.support), true};
    }
  }
  if (const auto tau = r.optional_object("tau_max_N_m")) {
    block.tau_max_N_m = distribution_from(*tau, NumberRule::positive());
  }
  for (const LoopField& field : loop_fields()) {
    if (const auto spec = r.optional_object(field.key)) block.*field.member = distribution_from(*spec, field.support);
  }
  if (const auto noise = r.optional_object("pose_noise")) {
    block.pose_noise = PoseNoiseSigma{noise->number("x_m", NumberRule::non_negative()),
                                      noise->number("y_m", NumberRule::non_negative()),
                                      noise->number("theta_rad", NumberRule::non_negative())};
    noise->finish();
  }
  if (const auto extra = r.optional_object("extra_disturbance")) {
    block.extra_disturbance = extra_disturbance_from(*extra);
  }
  r.finish();
  return block;
}

nlohmann::json block_to_json(const UncertaintyBlock& block) {
  nlohmann::json j = nlohmann::json::object();
  for (const RobotField& field : robot_fields()) {
    if (const auto& spec = block.*field.member) {
      j[spec->scale ? field.scale_key : field.value_key] = distribution_to_json(spec->distribution);
    }
  }
  if (block.tau_max_N_m) j["tau_max_N_m"] = distribution_to_json(*block.tau_max_N_m);
  for (const LoopField& field : loop_fields()) {
    if (const auto& spec = block.*field.member) j[field.key] = distribution_to_json(*spec);
  }
  if (block.pose_noise) {
    j["pose_noise"] = {{"x_m", block.pose_noise->x_m},
                       {"y_m", block.pose_noise->y_m},
                       {"theta_rad", block.pose_noise->theta_rad}};
  }
  if (block.extra_disturbance) j["extra_disturbance"] = extra_disturbance_to_json(*block.extra_disturbance);
  return j;
}

template <typename T>
std::optional<T> first_given(const std::optional<T>& own, const std::optional<T>& base) {
  return own ? own : base;
}

}  // namespace

double distribution_quantile(const Distribution& distribution, double u) {
  if (const auto* f = std::get_if<FixedValue>(&distribution)) return f->value;
  if (const auto* r = std::get_if<UniformRange>(&distribution)) {
    return clamp_to(r->low + u * (r->high - r->low), r->low, r->high);
  }
  if (const auto* l = std::get_if<LogUniformRange>(&distribution)) {
    return clamp_to(l->low * std::exp(u * std::log(l->high / l->low)), l->low, l->high);
  }
  return truncated_normal_quantile(std::get<TruncatedNormal>(distribution), u);
}

double ParameterSpec::value(double nominal, double u) const {
  const double x = distribution_quantile(distribution, u);
  return scale ? nominal * x : x;
}

UncertaintyBlock UncertaintyBlock::over(const UncertaintyBlock& base) const {
  return {first_given(mass, base.mass),
          first_given(inertia, base.inertia),
          first_given(cg_offset, base.cg_offset),
          first_given(wheel_radius_right, base.wheel_radius_right),
          first_given(wheel_radius_left, base.wheel_radius_left),
          first_given(tau_max_N_m, base.tau_max_N_m),
          first_given(derivative_filter_s, base.derivative_filter_s),
          first_given(latency_samples, base.latency_samples),
          first_given(torque_rate_limit_N_m_s, base.torque_rate_limit_N_m_s),
          first_given(pose_noise, base.pose_noise),
          first_given(extra_disturbance, base.extra_disturbance)};
}

UncertaintyBlock UncertaintySet::for_scenario(const std::string& id) const {
  const auto own = scenarios.find(id);
  return own == scenarios.end() ? defaults : own->second.over(defaults);
}

void UncertaintySet::check_for_run(const std::vector<Scenario>& run) const {
  std::set<std::string> ids;
  std::string listed;
  for (const Scenario& s : run) {
    ids.insert(s.id);
    listed += (listed.empty() ? "" : ", ") + s.id;
  }
  for (const auto& [id, block] : scenarios) {
    if (ids.count(id) == 0) {
      throw InputError(file + ": scenarios." + id + ": no scenario \"" + id +
                       "\" in this run (the run has: " + listed + ")");
    }
  }
  for (const Scenario& s : run) {
    const UncertaintyBlock block = for_scenario(s.id);
    const double mass_max = range_of(block.mass, s.robot.mass_kg)[1];
    const auto [d_low, d_high] = range_of(block.cg_offset, s.robot.cg_offset_m);
    const double inertia_min = range_of(block.inertia, s.robot.inertia_kg_m2)[0];
    const double md2_max = mass_max * std::max(d_low * d_low, d_high * d_high);
    if (inertia_min < md2_max) {
      const std::string where = scenarios.count(s.id) != 0 ? "scenarios." + s.id : "default";
      throw InputError(file + ": " + where + ": for scenario " + s.id +
                       ", draws can give I = " + format_double(inertia_min) + " < m d^2 = " +
                       format_double(md2_max) + " (m up to " + format_double(mass_max) +
                       ", |d| up to " + format_double(std::max(std::abs(d_low), std::abs(d_high))) +
                       "): I = Ic + m d^2 must hold for every draw");
    }
  }
}

bool UncertaintySet::operator==(const UncertaintySet& other) const {
  return description == other.description && defaults == other.defaults &&
         scenarios == other.scenarios;
}

UncertaintySet uncertainty_from_json(const nlohmann::json& j, const std::string& file) {
  const ObjectReader r(j, file, "");
  const std::string schema = r.string("schema");
  if (schema != kUncertaintySchema) {
    r.fail("schema", " = \"" + schema + "\": not an uncertainty file of this program (expected \"" +
                         kUncertaintySchema + "\")");
  }
  UncertaintySet set;
  set.file = file;
  set.description = r.optional_string("description").value_or("");
  set.defaults = block_from(r.object("default"));
  if (const auto scenarios = r.optional_object("scenarios")) {
    for (const auto& [id, value] : j.at("scenarios").items()) {
      if (id.empty() || id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos) {
        scenarios->fail(id, ": \"" + id +
                                "\" is not a scenario id (ids are non-empty lower-case letters, "
                                "digits, '_' or '-')");
      }
      set.scenarios.emplace(id, block_from(scenarios->object(id)));
    }
  }
  r.finish();
  return set;
}

nlohmann::json uncertainty_to_json(const UncertaintySet& set) {
  nlohmann::json scenarios = nlohmann::json::object();
  for (const auto& [id, block] : set.scenarios) scenarios[id] = block_to_json(block);
  return {{"schema", kUncertaintySchema},
          {"description", set.description},
          {"default", block_to_json(set.defaults)},
          {"scenarios", scenarios}};
}

UncertaintySet load_uncertainty(const std::string& path) {
  return uncertainty_from_json(read_json_file(path), path);
}

const std::vector<std::string>& builtin_uncertainty_names() {
  static const std::vector<std::string> names = {"default"};
  return names;
}

UncertaintySet resolve_uncertainty(const std::string& selector, const std::string& where) {
  if (selector.find('/') != std::string::npos || selector.ends_with(".json")) {
    return load_uncertainty(selector);
  }
  if (selector == "default") {
    return uncertainty_from_json(nlohmann::json::parse(detail::builtin_text("uncertainty")),
                                 "scenarios/uncertainty.json");
  }
  std::string names;
  for (const std::string& name : builtin_uncertainty_names()) names += name + ", ";
  throw InputError(where + " = \"" + selector + "\": unknown uncertainty set (expected " +
                   names + "or the path of a .json file)");
}

}  // namespace fopid
