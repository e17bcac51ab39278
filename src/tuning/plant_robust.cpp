#include "fopid/tuning/plant_robust.hpp"

#include <algorithm>

namespace fopid {

void PlantRobustSettings::validate() const {
  RobustSettings robot;  // the same ranges and messages as the robot's robust settings
  robot.samples = samples;
  robot.risk = risk;
  robot.validation_draws = validation_draws;
  robot.validate();
}

nlohmann::json PlantRobustSettings::to_json() const {
  return {{"uncertainty", uncertainty.to_json()},
          {"samples", samples},
          {"risk", risk.to_string()},
          {"draw_seed", draw_seed},
          {"horizon_s", grid.horizon_s},
          {"sample_time_s", grid.sample_time_s ? nlohmann::json(*grid.sample_time_s) : nlohmann::json()}};
}

PlantValidation summarize_plant_validation(std::vector<double> costs, std::vector<char> diverged) {
  PlantValidation v;
  v.costs = std::move(costs);
  v.diverged = std::move(diverged);
  if (v.costs.empty()) return v;
  v.summary = summarize_costs(v.costs);
  v.diverged_fraction = static_cast<double>(std::count(v.diverged.begin(), v.diverged.end(), char{1})) /
                        static_cast<double>(v.costs.size());
  v.worst_draw = static_cast<std::size_t>(std::max_element(v.costs.begin(), v.costs.end()) - v.costs.begin());
  return v;
}

}  // namespace fopid
