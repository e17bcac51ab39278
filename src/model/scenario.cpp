#include "fopid/model/scenario.hpp"

#include <cmath>
#include <set>

#include "fopid/support/errors.hpp"
#include "model/builtin_scenarios.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// Long enough for the paper's horizons at T0 = 1 ms, short enough that the full-memory history
// fits in memory.
constexpr double kMaxSamples = 2e6;
// RK4 steps of one run (samples x substeps): bounds the time of a run and the memory of the
// disturbance table, 2 (2 n_sub + 1) doubles per sample, to 20 * 1e7 * 8 B = 1.6 GB at worst.
constexpr double kMaxSteps = 1e7;

std::string steps_rule(double samples, int substeps) {
  return "horizon_s / sample_time_s * substeps = " + format_double(samples * substeps) +
         " RK4 steps must be <= " + format_double(kMaxSteps);
}

Pose pose_from(const ObjectReader& r) {
  Pose p{r.number("x_m", NumberRule::any()), r.number("y_m", NumberRule::any()),
         r.number("theta_rad", NumberRule::any())};
  r.finish();
  return p;
}

nlohmann::json pose_to_json(const Pose& p) {
  return {{"x_m", p.x}, {"y_m", p.y}, {"theta_rad", p.theta}};
}

Reference reference_from(const ObjectReader& r) {
  const std::string type = r.string("type");
  if (type == "circle") {
    CircleReference c{r.number("center_x_m", NumberRule::any()),
                      r.number("center_y_m", NumberRule::any()),
                      r.number("radius_m", NumberRule::positive()),
                      r.number("rate_rad_s", NumberRule::any()),
                      r.number("phase_rad", NumberRule::any())};
    if (c.rate_rad_s == 0.0) r.fail("rate_rad_s", " = 0: must be non-zero (its sign is the direction)");
    r.finish();
    return c;
  }
  if (type == "lemniscate") {
    LemniscateReference l{r.number("center_x_m", NumberRule::any()),
                          r.number("center_y_m", NumberRule::any()),
                          r.number("amplitude_x_m", NumberRule::positive()),
                          r.number("amplitude_y_m", NumberRule::positive()),
                          r.number("period_s", NumberRule::positive())};
    r.finish();
    return l;
  }
  if (type == "segments") {
    SegmentReference s;
    s.start = pose_from(r.object("start"));
    for (const ObjectReader& seg : r.object_array("segments")) {
      s.segments.push_back({seg.number("v_m_s", NumberRule::non_negative()),
                            seg.number("omega_rad_s", NumberRule::any()),
                            seg.number("duration_s", NumberRule::positive())});
      seg.finish();
    }
    r.finish();
    return s;
  }
  r.fail("type", " = \"" + type + "\": unknown reference type (expected one of: circle, lemniscate, segments)");
}

nlohmann::json reference_to_json(const Reference& reference) {
  if (const auto* c = std::get_if<CircleReference>(&reference)) {
    return {{"type", "circle"}, {"center_x_m", c->center_x_m}, {"center_y_m", c->center_y_m},
            {"radius_m", c->radius_m}, {"rate_rad_s", c->rate_rad_s}, {"phase_rad", c->phase_rad}};
  }
  if (const auto* l = std::get_if<LemniscateReference>(&reference)) {
    return {{"type", "lemniscate"}, {"center_x_m", l->center_x_m}, {"center_y_m", l->center_y_m},
            {"amplitude_x_m", l->amplitude_x_m}, {"amplitude_y_m", l->amplitude_y_m},
            {"period_s", l->period_s}};
  }
  const auto& s = std::get<SegmentReference>(reference);
  nlohmann::json segments = nlohmann::json::array();
  for (const Segment& seg : s.segments) {
    segments.push_back({{"v_m_s", seg.v_m_s}, {"omega_rad_s", seg.omega_rad_s},
                        {"duration_s", seg.duration_s}});
  }
  return {{"type", "segments"}, {"start", pose_to_json(s.start)}, {"segments", segments}};
}

Disturbance disturbance_from(const ObjectReader& r) {
  const std::string type = r.string("type");
  if (type == "none") {
    r.finish();
    return {};
  }
  if (type == "sinusoid") {
    Disturbance d{true, r.number("amplitude_right_N_m", NumberRule::any()),
                  r.number("amplitude_left_N_m", NumberRule::any()),
                  r.number("frequency_rad_s", NumberRule::non_negative()),
                  r.number("phase_rad", NumberRule::any())};
    r.finish();
    return d;
  }
  r.fail("type", " = \"" + type + "\": unknown disturbance type (expected one of: none, sinusoid)");
}

nlohmann::json disturbance_to_json(const Disturbance& d) {
  if (!d.active) return {{"type", "none"}};
  return {{"type", "sinusoid"}, {"amplitude_right_N_m", d.amplitude_right_N_m},
          {"amplitude_left_N_m", d.amplitude_left_N_m}, {"frequency_rad_s", d.frequency_rad_s},
          {"phase_rad", d.phase_rad}};
}

Robot robot_from_reader(const ObjectReader& r) {
  Robot robot;
  robot.mass_kg = r.number("mass_kg", NumberRule::positive());
  robot.inertia_kg_m2 = r.number("inertia_kg_m2", NumberRule::positive());
  robot.half_axle_m = r.number("half_axle_m", NumberRule::positive());
  robot.wheel_radius_m = r.number("wheel_radius_m", NumberRule::positive());
  robot.cg_offset_m = r.number("cg_offset_m", NumberRule::any());
  robot.tau_max_N_m = r.optional_number("tau_max_N_m", NumberRule::positive());
  // I = Ic + m d² with Ic >= 0 (errata E1 in docs/errata.md: the paper's 0.36 kg·cm² breaks this).
  const double md2 = robot.mass_kg * robot.cg_offset_m * robot.cg_offset_m;
  if (robot.inertia_kg_m2 < md2) {
    r.fail("inertia_kg_m2", " = " + format_double(robot.inertia_kg_m2) +
                                ": must be >= m d^2 = " + format_double(md2) +
                                " (I = Ic + m d^2 is the inertia about the axle midpoint)");
  }
  r.finish();
  return robot;
}

}  // namespace

std::array<double, 2> Disturbance::at(double t) const {
  if (!active) return {0.0, 0.0};
  const double s = std::sin(frequency_rad_s * t + phase_rad);
  return {amplitude_right_N_m * s, amplitude_left_N_m * s};
}

std::size_t Scenario::sample_count() const {
  return static_cast<std::size_t>(std::llround(horizon_s / sample_time_s));
}

Robot robot_from_json(const nlohmann::json& j, const std::string& file, const std::string& path) {
  return robot_from_reader(ObjectReader(j, file, path));
}

nlohmann::json robot_to_json(const Robot& robot) {
  nlohmann::json j = {{"mass_kg", robot.mass_kg},         {"inertia_kg_m2", robot.inertia_kg_m2},
                      {"half_axle_m", robot.half_axle_m}, {"wheel_radius_m", robot.wheel_radius_m},
                      {"cg_offset_m", robot.cg_offset_m}, {"tau_max_N_m", nullptr}};
  if (robot.tau_max_N_m) j["tau_max_N_m"] = *robot.tau_max_N_m;
  return j;
}

Scenario scenario_from_json(const nlohmann::json& j, const std::string& file) {
  const ObjectReader r(j, file, "");
  // The program's other files (uncertainty sets, results, checkpoints) start with a schema id; a
  // scenario has none. Say what the file is rather than "id: missing".
  if (r.has("schema")) {
    r.fail("schema", " = " + json_excerpt(j["schema"]) +
                         ": not a scenario file (scenarios have no schema field; this is another "
                         "kind of fopid_tune file)");
  }
  Scenario s;
  s.id = r.string("id");
  if (s.id.empty() || s.id.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos) {
    r.fail("id", " = \"" + s.id + "\": must be non-empty lower-case letters, digits, '_' or '-'");
  }
  s.description = r.optional_string("description").value_or("");
  s.robot = robot_from_reader(r.object("robot"));
  {
    const ObjectReader start = r.object("start");
    s.start = {start.number("x_m", NumberRule::any()), start.number("y_m", NumberRule::any()),
               start.number("theta_rad", NumberRule::any())};
    s.start_speed_m_s = start.optional_number("v_m_s", NumberRule::any()).value_or(0.0);
    s.start_yaw_rate_rad_s = start.optional_number("omega_rad_s", NumberRule::any()).value_or(0.0);
    start.finish();
  }
  s.horizon_s = r.number("horizon_s", NumberRule::positive());
  s.sample_time_s = r.number("sample_time_s", NumberRule::positive());
  s.substeps = static_cast<int>(r.integer("substeps", 1, kMaxSubsteps));
  const double samples = s.horizon_s / s.sample_time_s;
  if (samples > kMaxSamples) {
    r.fail("horizon_s", " = " + format_double(s.horizon_s) + ": horizon_s / sample_time_s = " +
                            format_double(samples) + " must be <= " + format_double(kMaxSamples));
  }
  if (std::abs(samples - std::round(samples)) > 1e-9 * std::max(1.0, samples) || std::round(samples) < 1) {
    r.fail("horizon_s", " = " + format_double(s.horizon_s) +
                            ": must be a whole, non-zero number of sample_time_s (" +
                            format_double(s.sample_time_s) + ")");
  }
  if (std::round(samples) * s.substeps > kMaxSteps) {
    r.fail("substeps",
           " = " + std::to_string(s.substeps) + ": " + steps_rule(std::round(samples), s.substeps));
  }
  s.reference = reference_from(r.object("reference"));
  s.disturbance = disturbance_from(r.object("disturbance"));
  r.finish();
  return s;
}

nlohmann::json scenario_to_json(const Scenario& s) {
  return {{"id", s.id},
          {"description", s.description},
          {"robot", robot_to_json(s.robot)},
          {"start", {{"x_m", s.start.x}, {"y_m", s.start.y}, {"theta_rad", s.start.theta},
                     {"v_m_s", s.start_speed_m_s}, {"omega_rad_s", s.start_yaw_rate_rad_s}}},
          {"horizon_s", s.horizon_s},
          {"sample_time_s", s.sample_time_s},
          {"substeps", s.substeps},
          {"reference", reference_to_json(s.reference)},
          {"disturbance", disturbance_to_json(s.disturbance)}};
}

Scenario load_scenario(const std::string& path) { return scenario_from_json(read_json_file(path), path); }

Robot load_robot(const std::string& path) { return robot_from_json(read_json_file(path), path, ""); }

const std::vector<std::string>& paper_scenario_ids() {
  static const std::vector<std::string> ids = {"circle", "s_shape", "lemniscate", "line",
                                               "line_disturbed"};
  return ids;
}

namespace {

std::string valid_ids() {
  std::string list = "all";
  for (const std::string& id : paper_scenario_ids()) list += ", " + id;
  return list;
}

}  // namespace

Scenario builtin_scenario(const std::string& id, const std::string& where) {
  for (const std::string& known : paper_scenario_ids()) {
    if (known == id) {
      const std::string file = "scenarios/" + id + ".json";
      return scenario_from_json(parse_json_text(detail::builtin_text(id), file), file);
    }
  }
  throw InputError(where + " = \"" + id + "\": unknown scenario (expected " + valid_ids() +
                   ", or the path of a .json file; ids are lower-case)");
}

Robot default_robot() {
  return robot_from_json(parse_json_text(detail::builtin_text("robot"), "scenarios/robot.json"),
                         "scenarios/robot.json", "");
}

void ScenarioOverrides::apply(Scenario& scenario) const {
  if (!robot_file.empty()) scenario.robot = load_robot(robot_file);
  if (substeps) {
    const std::string field = "ScenarioOverrides::substeps = " + std::to_string(*substeps);
    if (*substeps < 1 || *substeps > kMaxSubsteps) {
      throw InputError(field + ": must be in [1, " + std::to_string(kMaxSubsteps) + "]");
    }
    const auto samples = static_cast<double>(scenario.sample_count());
    if (samples * *substeps > kMaxSteps) {
      throw InputError(field + ": with scenario " +
                       scenario.id + ", " + steps_rule(samples, *substeps));
    }
    scenario.substeps = *substeps;
  }
  if (tau_max_N_m) {
    if (!(std::isfinite(*tau_max_N_m) && *tau_max_N_m > 0)) {
      throw InputError("ScenarioOverrides::tau_max_N_m = " + format_double(*tau_max_N_m) +
                       ": must be > 0 (N m)");
    }
    scenario.robot.tau_max_N_m = tau_max_N_m;
  }
}

std::vector<Scenario> resolve_scenarios(const std::string& selector, const std::string& where) {
  std::vector<Scenario> out;
  std::set<std::string> seen;
  const auto add = [&](Scenario s) {
    if (!seen.insert(s.id).second) {
      throw InputError(where + " = \"" + selector + "\": scenario id \"" + s.id + "\" appears twice");
    }
    out.push_back(std::move(s));
  };
  if (trim(selector).empty()) {
    throw InputError(where + " = \"\": expected " + valid_ids() + ", or the path of a .json file");
  }
  for (const std::string& raw : split(selector, ',')) {
    const std::string item = trim(raw);
    if (item == "all") {
      for (const std::string& id : paper_scenario_ids()) add(builtin_scenario(id));
    } else if (item.find('/') != std::string::npos || item.ends_with(".json")) {
      add(load_scenario(item));
    } else {
      add(builtin_scenario(item, where));
    }
  }
  return out;
}

}  // namespace fopid
