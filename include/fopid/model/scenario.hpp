#pragma once
// A scenario: robot, reference, start pose, horizon, sampling and disturbance (docs/model.md §1–§4),
// read from JSON with every field checked.
//
// File format (scenarios/circle.json is an example; every field is required unless noted):
//   {"id": "circle", "description": "...",
//    "robot": {"mass_kg", "inertia_kg_m2", "half_axle_m", "wheel_radius_m", "cg_offset_m",
//              "tau_max_N_m" (optional, null = unlimited)},
//    "start": {"x_m", "y_m", "theta_rad", "v_m_s" (optional, 0), "omega_rad_s" (optional, 0)},
//    "horizon_s", "sample_time_s", "substeps",
//    "reference": {"type": "circle", "center_x_m", "center_y_m", "radius_m", "rate_rad_s", "phase_rad"}
//               | {"type": "lemniscate", "center_x_m", "center_y_m", "amplitude_x_m", "amplitude_y_m", "period_s"}
//               | {"type": "segments", "start": {"x_m", "y_m", "theta_rad"},
//                  "segments": [{"v_m_s", "omega_rad_s", "duration_s"}, ...]},
//    "disturbance": {"type": "none"}
//                 | {"type": "sinusoid", "amplitude_right_N_m", "amplitude_left_N_m",
//                    "frequency_rad_s", "phase_rad"}}
// Limits: horizon_s / sample_time_s a whole number in [1, 2e6], substeps in [1, 10000], and
// their product (the RK4 steps of one run) <= 1e7, which bounds a run's time and memory.
// Errors are InputError naming the file, the field, the value and the rule, e.g.
//   "circle.json: horizon_s = -3: must be > 0".
#include <array>
#include <optional>
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/robot.hpp"
#include "fopid/model/trajectory.hpp"

namespace fopid {

// Additive wheel-torque disturbance τd(t) = [A_R, A_L] sin(ω t + φ) (errata E7 in docs/errata.md).
struct Disturbance {
  bool active = false;  // false: "none"
  double amplitude_right_N_m = 0.0;
  double amplitude_left_N_m = 0.0;
  double frequency_rad_s = 0.0;
  double phase_rad = 0.0;

  std::array<double, 2> at(double t) const;  // [right, left], N·m
  bool operator==(const Disturbance&) const = default;
};

struct Scenario {
  std::string id;
  std::string description;
  Robot robot;
  Pose start;
  double start_speed_m_s = 0.0;        // v(0); optional field "start.v_m_s", default 0 (docs/model.md §3)
  double start_yaw_rate_rad_s = 0.0;   // ω(0); optional field "start.omega_rad_s", default 0
  double horizon_s = 0.0;
  double sample_time_s = 0.1;  // T0
  int substeps = 10;           // n_sub: RK4 steps per sample
  Reference reference;
  Disturbance disturbance;

  // N = horizon / T0 control samples, k = 0 … N−1.
  std::size_t sample_count() const;
  bool operator==(const Scenario&) const = default;
};

// `file` names the source in messages. Throws InputError.
Scenario scenario_from_json(const nlohmann::json& j, const std::string& file);
nlohmann::json scenario_to_json(const Scenario& scenario);
Robot robot_from_json(const nlohmann::json& j, const std::string& file, const std::string& path);
nlohmann::json robot_to_json(const Robot& robot);

// Reads a scenario file. Throws InputError (missing file, directory, bad JSON, bad field).
Scenario load_scenario(const std::string& path);
// Reads a robot file (the "robot" object of a scenario alone, as scenarios/robot.json).
Robot load_robot(const std::string& path);

// The paper's five scenarios, in the order of `--scenario all`.
const std::vector<std::string>& paper_scenario_ids();
// A paper scenario by id, from the copy of scenarios/<id>.json compiled into the library.
// Throws InputError "<where> = "id": unknown scenario (expected all, circle, ...)".
Scenario builtin_scenario(const std::string& id, const std::string& where = "scenario id");
// The default robot (scenarios/robot.json).
Robot default_robot();

// RK4 steps per control sample, for a scenario file and for ScenarioOverrides::substeps alike.
inline constexpr int kMaxSubsteps = 10000;

// Changes applied to every selected scenario (the program's --robot, --substeps, --tau-max).
struct ScenarioOverrides {
  std::string robot_file;        // replace the robot (keeping its tau_max unless set)
  std::optional<int> substeps;   // RK4 steps per sample, in [1, kMaxSubsteps], <= 1e7 per run
  std::optional<double> tau_max_N_m;  // per-wheel torque limit, > 0
  // Throws InputError naming the field, e.g. "ScenarioOverrides::substeps = 0: must be in
  // [1, 10000]".
  void apply(Scenario& scenario) const;
};

// A scenario selector: "all", an id, a path to a .json file, or a comma-separated list of
// these. Throws InputError prefixed by `where` (what the text came from), naming the bad item
// and the valid ids. Duplicate ids are an error.
std::vector<Scenario> resolve_scenarios(const std::string& selector,
                                        const std::string& where = "scenario selector");

}  // namespace fopid
