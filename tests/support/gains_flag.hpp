#pragma once
// A result's gains object {name: value} as --gains takes it back, every digit kept (%.17g), in
// the order of `names` (default: the parallel fopid's Kp, Ki, Kd, a, b).
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fopid::testing_support {

inline std::string gains_flag(const nlohmann::json& gains,
                              const std::vector<std::string>& names = {"Kp", "Ki", "Kd", "a", "b"}) {
  std::string out;
  for (const std::string& name : names) {
    char value[40];
    std::snprintf(value, sizeof value, "%.17g", gains[name].get<double>());
    out += (out.empty() ? "" : ",") + name + "=" + value;
  }
  return out;
}

}  // namespace fopid::testing_support
