#include "fopid/control/gains.hpp"

#include "fopid/control/export.hpp"

#include <cmath>
#include <filesystem>

#include "fopid/support/errors.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

std::size_t parameter_index(const std::string& name, const std::string& where) {
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (name == kParameterNames[i]) return i;
  }
  throw InputError(where + ": unknown parameter \"" + name + "\" (expected Kp, Ki, Kd, a, b)");
}

std::string parameter_rule_error(std::size_t index, double value) {
  if (!std::isfinite(value)) return "must be a finite number";
  const bool is_gain = index < 3;  // Kp, Ki, Kd; then the orders a and b
  if (is_gain && value < 0) return "gains must be >= 0";
  if (!is_gain && (value < 0 || value > 2)) return "orders must lie in [0, 2]";
  return "";
}

Gains gains_from_json(const nlohmann::json& j, const std::string& where) {
  const ObjectReader reader(j, where, "");
  ParameterVector p{};
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    p[i] = reader.number(std::string(kParameterNames[i]), NumberRule::any());
  }
  reader.finish();
  return Gains::from_vector(p);
}

nlohmann::json gains_to_json(const Gains& g) {
  return {{"Kp", g.Kp}, {"Ki", g.Ki}, {"Kd", g.Kd}, {"a", g.a}, {"b", g.b}};
}

namespace {

Gains parse_gains_list(const std::string& text, const std::string& where) {
  ParameterVector p{};
  std::array<bool, kParameterCount> given{};
  for (const std::string& item : split(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError(where + " item \"" + item + "\": expected NAME=VALUE (e.g. Kp=5.7)");
    }
    const std::string name = trim(item.substr(0, eq));
    const std::size_t index = parameter_index(name, where);
    if (given[index]) throw InputError(where + ": " + name + " is given twice");
    p[index] = parse_double(item.substr(eq + 1), where + " " + name);
    given[index] = true;
  }
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!given[i]) {
      throw InputError(where + " = \"" + text + "\": " + std::string(kParameterNames[i]) +
                       " is missing (give all of Kp, Ki, Kd, a, b)");
    }
  }
  return Gains::from_vector(p);
}

// "5,0,3,0.9,0.4": the five values in the order Kp, Ki, Kd, a, b.
Gains parse_bare_list(const std::string& text, const std::string& where) {
  const std::vector<std::string> items = split(text, ',');
  if (items.size() != kParameterCount) {
    throw InputError(where + " = \"" + text + "\": expected five values Kp,Ki,Kd,a,b (e.g. 5,0,3,0.9,0.4), got " +
                     std::to_string(items.size()));
  }
  ParameterVector p{};
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    p[i] = parse_double(items[i], where + " " + std::string(kParameterNames[i]));
  }
  return Gains::from_vector(p);
}

}  // namespace

// A result file's table1.optimal, a `simulate` metrics file's gains, or a gains object (an
// exported one may say in "tuned" where it comes from).
Gains gains_in_json(const nlohmann::json& j, const std::string& path) {
  if (j.is_object() && j.contains("table1") && j["table1"].is_object() && j["table1"].contains("optimal")) {
    return gains_from_json(j["table1"]["optimal"], path + ": table1.optimal");
  }
  if (j.is_object() && j.contains("gains") && j.contains("total_cost")) {
    return gains_from_json(j["gains"], path + ": gains");
  }
  if (j.is_object() && (j.contains("tuned") || j.contains("controller_spec"))) {
    // An export of gains from no result says "tuned": null.
    if (j.contains("tuned") && !j["tuned"].is_object() && !(j["tuned"].is_null() && j.contains("controller_spec"))) {
      throw InputError(path + ": tuned = " + json_excerpt(j["tuned"]) + ": must be an object");
    }
    // An export: the gains beside what it says of them (read by recorded_controller.hpp).
    nlohmann::json gains = j;
    for (const char* key : kExportedControllerKeys) gains.erase(key);
    return gains_from_json(gains, path);
  }
  return gains_from_json(j, path);
}

bool names_a_gains_file(const std::string& text, std::span<const NamedGains> named) {
  const std::string t = trim(text);
  for (const NamedGains& known : named) {
    if (t == known.name) return false;
  }
  if (t.empty() || t.find('=') != std::string::npos) return false;
  std::error_code ec;
  return t.find(',') == std::string::npos || std::filesystem::exists(t, ec);
}

Gains parse_gains(const std::string& text, const std::string& where,
                  std::span<const NamedGains> named) {
  const std::string t = trim(text);
  for (const NamedGains& known : named) {
    if (t == known.name) return known.gains;
  }
  if (t.find('=') != std::string::npos) return parse_gains_list(t, where);
  if (t.empty()) {
    std::string names;
    for (const NamedGains& known : named) names += std::string(known.name) + ", ";
    throw InputError(where + " = \"\": expected " + names +
                     "Kp=..,Ki=..,Kd=..,a=..,b=.., five values Kp,Ki,Kd,a,b or a JSON file");
  }
  std::error_code ec;
  if (t.find(',') != std::string::npos && !std::filesystem::exists(t, ec)) return parse_bare_list(t, where);
  return gains_in_json(read_json_file(t), t);
}

void check_simulation_gains(const Gains& g, const std::string& where) {
  const ParameterVector p = g.to_vector();
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const std::string name =
        where + " " + std::string(kParameterNames[i]) + " = " + format_double(p[i]);
    const std::string broken = parameter_rule_error(i, p[i]);
    if (!broken.empty()) throw InputError(name + ": " + broken);
  }
}

std::string to_string(const Gains& g) {
  return "Kp=" + format_double(g.Kp) + ", Ki=" + format_double(g.Ki) + ", Kd=" +
         format_double(g.Kd) + ", a=" + format_double(g.a) + ", b=" + format_double(g.b);
}

}  // namespace fopid
