#pragma once
// The five tuned parameters of the FOPID controller, u = Kp e + Ki I^a e + Kd D^b e.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace fopid {

inline constexpr std::size_t kParameterCount = 5;

// The optimisers see the parameters as a plain vector in this order: Kp, Ki, Kd, a, b.
using ParameterVector = std::array<double, kParameterCount>;
inline constexpr std::array<std::string_view, kParameterCount> kParameterNames = {"Kp", "Ki", "Kd",
                                                                                  "a", "b"};

// Index of "Kp", "Ki", "Kd", "a" or "b"; InputError naming the valid names otherwise.
std::size_t parameter_index(const std::string& name, const std::string& where);

struct Gains {
  double Kp = 0.0;  // proportional gain, 1/s^2
  double Ki = 0.0;  // integral gain
  double Kd = 0.0;  // derivative gain
  double a = 1.0;   // integral order (errata E2 in docs/errata.md)
  double b = 1.0;   // derivative order

  ParameterVector to_vector() const { return {Kp, Ki, Kd, a, b}; }
  static Gains from_vector(const ParameterVector& p) { return {p[0], p[1], p[2], p[3], p[4]}; }
  bool operator==(const Gains&) const = default;
};

// The rule every parameter value follows, in the box of a search as in gains to simulate:
// gains (Kp, Ki, Kd) >= 0 and orders (a, b) in [0, 2], any finite value. "" if `value` keeps
// the rule as parameter `index` (kParameterNames order), else the rule it breaks, e.g.
// "gains must be >= 0" (Bounds::validate and check_simulation_gains both apply it).
std::string parameter_rule_error(std::size_t index, double value);

// Gains known by a name, for the text forms below (e.g. the paper's Table 1: paper_problem.hpp).
struct NamedGains {
  std::string_view name;
  Gains gains;
};

// JSON object {"Kp":..,"Ki":..,"Kd":..,"a":..,"b":..}: all five fields, finite numbers, no other
// key. `where` names the source in error messages (a file name, "--gains", ...).
// Throws InputError.
Gains gains_from_json(const nlohmann::json& j, const std::string& where);
nlohmann::json gains_to_json(const Gains& g);

// Gains written as text: one of the `named` gains by its name, a list
// "Kp=5.7,Ki=0.1,Kd=3,a=0.9,b=0.4" naming all five, the five values alone "5.7,0.1,3,0.9,0.4"
// (in the order Kp, Ki, Kd, a, b; unless a file of that name exists), or the path of a JSON file:
// one gains object (of an export, the gains alone: what else it records, kExportedControllerKeys
// of export.hpp, is read by outputs/recorded_controller.hpp), a result file of `tune` (its table1.optimal) or a metrics file of `simulate` (its
// gains). `where` names the text's source in messages (a flag, a file). Throws InputError.
Gains parse_gains(const std::string& text, const std::string& where = "gains",
                  std::span<const NamedGains> named = {});
// Whether parse_gains takes `text` as the path of a JSON file (not a name, a list or five values).
bool names_a_gains_file(const std::string& text, std::span<const NamedGains> named = {});
// The gains of the JSON document `j` read from the file `path`, as parse_gains takes them from a
// file (for a caller that reads the file once for more than its gains: a pipe reads only once).
Gains gains_in_json(const nlohmann::json& j, const std::string& path);

// Gains that can be simulated: finite, and the rule of parameter_rule_error (any box). Throws
// InputError prefixed by `where`, naming the parameter, e.g. "gains Kp = -1: gains must be >= 0".
void check_simulation_gains(const Gains& g, const std::string& where);

// "Kp=5.7632, Ki=0.005596, ..." with enough digits to read back the same doubles.
std::string to_string(const Gains& g);

}  // namespace fopid
