#include "fopid/tuning/fixed_parameters.hpp"

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

bool FixedParameters::empty() const {
  for (const auto& v : value) {
    if (v) return false;
  }
  return true;
}

void FixedParameters::apply_to_bounds(Bounds& bounds, const std::string& where) const {
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!value[i]) continue;
    const double v = *value[i];
    if (v < bounds.lower[i] || v > bounds.upper[i]) {
      throw InputError(where + " " + std::string(kParameterNames[i]) + " = " + format_double(v) +
                       ": must lie inside the bounds [" + format_double(bounds.lower[i]) + ", " +
                       format_double(bounds.upper[i]) + "]");
    }
    bounds.lower[i] = v;
    bounds.upper[i] = v;
  }
}

ParameterVector FixedParameters::apply_to_point(ParameterVector point) const {
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (value[i]) point[i] = *value[i];
  }
  return point;
}

FixedParameters FixedParameters::merged_with(const FixedParameters& other,
                                             const std::string& where) const {
  FixedParameters merged = *this;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!other.value[i]) continue;
    if (merged.value[i]) {
      throw InputError(where + " " + std::string(kParameterNames[i]) +
                       ": fixed twice (by StudyJob::fixed and by the variant)");
    }
    merged.value[i] = other.value[i];
  }
  return merged;
}

nlohmann::json FixedParameters::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (value[i]) j[std::string(kParameterNames[i])] = *value[i];
  }
  return j;
}

std::string FixedParameters::to_string() const {
  std::string text;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!value[i]) continue;
    // Appended piece by piece: GCC 12 warns of an overlapping memcpy (-Wrestrict, a known false
    // alarm of its string inlining) for `const char* + std::string` here.
    if (!text.empty()) text += ',';
    text.append(kParameterNames[i]).append("=").append(format_double(*value[i]));
  }
  return text;
}

FixedParameters parse_fixed_parameters(const std::string& text, const std::string& where) {
  FixedParameters fixed;
  if (trim(text).empty()) return fixed;
  for (const std::string& item : split(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError(where + " item \"" + trim(item) + "\": expected NAME=VALUE (e.g. a=1)");
    }
    const std::string name = trim(item.substr(0, eq));
    const std::size_t index = parameter_index(name, where);
    if (fixed.value[index]) throw InputError(where + " " + name + ": given twice");
    const double v = parse_double(trim(item.substr(eq + 1)), where + " " + name);
    const std::string rule = parameter_rule_error(index, v);
    if (!rule.empty()) throw InputError(where + " " + name + " = " + format_double(v) + ": " + rule);
    fixed.value[index] = v;
  }
  return fixed;
}

}  // namespace fopid
