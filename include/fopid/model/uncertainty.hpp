#pragma once
// Uncertainty sets (docs/model.md §7): how the robot that the controller drives may differ from the
// scenario's nominal robot, how noisy its pose sensor is, and what extra disturbance it meets.
// A draw (draw.hpp) turns a set into numbers.
//
// File format (scenarios/uncertainty.json, built in as "default", is docs/model.md §7's set):
//   {"schema": "fopid-tune/uncertainty/1",
//    "description": "..."                                   (optional),
//    "default": BLOCK                                       (for every scenario),
//    "scenarios": {"<scenario id>": BLOCK, ...}             (optional: per-scenario changes)}
// BLOCK: an object whose fields are all optional; a field that is absent leaves that part of the
// scenario nominal (its own robot field, no noise, no extra disturbance):
//   "mass_kg" | "mass_scale":                     DISTRIBUTION   m̃
//   "inertia_kg_m2" | "inertia_scale":            DISTRIBUTION   Ĩ, about the axle midpoint
//   "cg_offset_m" | "cg_offset_scale":            DISTRIBUTION   d̃
//   "wheel_radius_right_m" | "..._right_scale":   DISTRIBUTION   r̃R
//   "wheel_radius_left_m" | "..._left_scale":     DISTRIBUTION   r̃L
//   "tau_max_N_m":                                DISTRIBUTION   per-wheel torque limit, N·m
//   "derivative_filter_s":                        DISTRIBUTION   the derivative filter's τf, s
//   "latency_samples":                            DISTRIBUTION   latency, samples: the variate
//                                                 rounded down (uniform low 0, high 3: 0, 1 or 2,
//                                                 each a third of the draws)
//   "torque_rate_limit_N_m_s":                    DISTRIBUTION   per-wheel torque-rate limit, N·m/s
//   (the last three are the loop elements of docs/model.md §11; left out, the run's own)
//   "pose_noise": {"x_m", "y_m", "theta_rad"}     standard deviations σx, σy, σθ (>= 0)
//   "extra_disturbance": {"type": "none"}
//                      | {"type": "sinusoid", "amplitude_right_N_m", "amplitude_left_N_m",
//                         "frequency_rad_s", "phase_rad"}   each a DISTRIBUTION; the wheel
//                         torques [A_R, A_L] sin(ω t + φ) added to the scenario's disturbance
// A key with the unit gives the value itself; the "_scale" key of the same parameter gives a
// factor of the scenario's nominal value (dimensionless): one of the two at most.
// DISTRIBUTION: {"type": "fixed", "value"} | {"type": "uniform", "low", "high"}
//             | {"type": "log_uniform", "low", "high"}           (log x uniform; 0 < low)
//             | {"type": "normal", "mean", "sd", "low", "high"}  (truncated to [low, high])
// Rules: low < high (an empty or inverted range is an error: a single value is "fixed"),
// sd >= 0, low <= mean <= high; every number finite and inside its parameter's support (masses,
// inertias, radii, scales of those, torque limits > 0; a frequency >= 0; a CG offset, amplitudes
// and phases any; a filter τf >= 0; a latency in [0, kMaxDrawnLatencySamples]). A scenario's block replaces the default's fields that it gives and keeps the
// others. Errors are InputError naming the file, the field, the value and the rule, e.g.
//   "u.json: default.mass_kg.high = 0.5: must be > low (0.78)".
#include <array>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/scenario.hpp"

namespace fopid {

inline constexpr const char* kUncertaintySchema = "fopid-tune/uncertainty/1";

// The largest latency a set may draw, in samples (LoopElements' limit, control/loop_elements.hpp).
inline constexpr int kMaxDrawnLatencySamples = 1000;

struct FixedValue {
  double value = 0.0;
  bool operator==(const FixedValue&) const = default;
};
struct UniformRange {
  double low = 0.0, high = 1.0;
  bool operator==(const UniformRange&) const = default;
};
struct LogUniformRange {  // ln x uniform on [ln low, ln high]
  double low = 1.0, high = 2.0;
  bool operator==(const LogUniformRange&) const = default;
};
struct TruncatedNormal {  // the normal (mean, sd²) conditioned on [low, high]
  double mean = 0.0, sd = 1.0, low = -1.0, high = 1.0;
  bool operator==(const TruncatedNormal&) const = default;
};
using Distribution = std::variant<FixedValue, UniformRange, LogUniformRange, TruncatedNormal>;

// The value at probability u in (0, 1): the inverse of the distribution function, so monotone
// in u, inside the support for every u (results are clamped to [low, high] against rounding),
// and a uniform u gives the distribution. A fixed value, and a normal with sd 0, ignore u and
// give their value exactly.
double distribution_quantile(const Distribution& distribution, double u);

// How a draw sets one robot parameter.
struct ParameterSpec {
  Distribution distribution;
  bool scale = false;  // true: the variate multiplies the scenario's nominal value

  // The parameter for the nominal value and u in (0, 1). `nominal` itself, bit for bit, for a
  // fixed value equal to it or a fixed scale of 1.
  double value(double nominal, double u) const;
  bool operator==(const ParameterSpec&) const = default;
};

struct PoseNoiseSigma {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
  std::array<double, 3> channels() const { return {x_m, y_m, theta_rad}; }
  bool operator==(const PoseNoiseSigma&) const = default;
};

struct ExtraDisturbanceSpec {
  bool active = false;  // false: {"type": "none"}
  Distribution amplitude_right_N_m, amplitude_left_N_m, frequency_rad_s, phase_rad;
  bool operator==(const ExtraDisturbanceSpec&) const = default;
};

// One block of a file: nullopt leaves the part as the scenario has it.
struct UncertaintyBlock {
  std::optional<ParameterSpec> mass, inertia, cg_offset, wheel_radius_right, wheel_radius_left;
  std::optional<Distribution> tau_max_N_m;
  std::optional<Distribution> derivative_filter_s, latency_samples, torque_rate_limit_N_m_s;
  std::optional<PoseNoiseSigma> pose_noise;
  std::optional<ExtraDisturbanceSpec> extra_disturbance;

  // This block's fields where it gives them, `base`'s elsewhere.
  UncertaintyBlock over(const UncertaintyBlock& base) const;
  bool operator==(const UncertaintyBlock&) const = default;
};

struct UncertaintySet {
  std::string file;  // where it was read from ("scenarios/uncertainty.json" if built in); messages
  std::string description;
  UncertaintyBlock defaults;                          // "default"
  std::map<std::string, UncertaintyBlock> scenarios;  // "scenarios", by id, as written

  // The block that applies to the scenario `id`: its own block over the default.
  UncertaintyBlock for_scenario(const std::string& id) const;

  // Checks the set against the scenarios of a run; throws InputError naming the file and field:
  // a per-scenario block whose id is not among `run` ("scenarios.cirle: no scenario "cirle" in
  // this run (the run has: circle, line)"), and a set whose draws could break I >= m d² (the
  // inertia about c contains m d²; errata E1 in docs/errata.md) for a scenario's nominal robot.
  void check_for_run(const std::vector<Scenario>& run) const;

  // The file's contents: `file` is not compared.
  bool operator==(const UncertaintySet& other) const;
};

// `file` names the source in messages. Throws InputError.
UncertaintySet uncertainty_from_json(const nlohmann::json& j, const std::string& file);
// Reads back as the same set (without `file`).
nlohmann::json uncertainty_to_json(const UncertaintySet& set);
// Reads an uncertainty file. Throws InputError (missing file, directory, bad JSON, bad field).
UncertaintySet load_uncertainty(const std::string& path);
// The sets compiled into the library, by name: "default" is scenarios/uncertainty.json.
const std::vector<std::string>& builtin_uncertainty_names();
// What `--uncertainty` accepts: a built-in name or the path of a .json file (it has a '/' or
// ends with ".json"). Throws InputError naming the text and the valid names.
UncertaintySet resolve_uncertainty(const std::string& selector,
                                   const std::string& where = "uncertainty selector");

}  // namespace fopid
