#pragma once
// The problem's description as the result and study files both record it (internal): the
// scenario ids in their order, every scenario as run, and the search box.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/scenario.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

inline nlohmann::json scenario_ids_json(const std::vector<Scenario>& scenarios) {
  nlohmann::json ids = nlohmann::json::array();
  for (const Scenario& s : scenarios) ids.push_back(s.id);
  return ids;
}

inline nlohmann::json scenario_definitions_json(const std::vector<Scenario>& scenarios) {
  nlohmann::json definitions = nlohmann::json::object();
  for (const Scenario& s : scenarios) definitions[s.id] = scenario_to_json(s);
  return definitions;
}

// {"Kp": [low, high], ...}
inline nlohmann::json bounds_json(const Bounds& bounds) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    j[std::string(kParameterNames[i])] = {bounds.lower[i], bounds.upper[i]};
  }
  return j;
}

}  // namespace fopid
