// --verdict-thresholds: the thresholds of the deployability verdict (docs/deploying.md).
#include "commands.hpp"
#include "flag_checks.hpp"

#include <cstdio>
#include <filesystem>

#include "fopid/outputs/result_file.hpp"

namespace fopid::cli {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// "bound_margin=0.01, torque_limit_N_m=(the run's limit, else 0.5), ...": the defaults, from
// the library's own, so that --help cannot drift from them.
std::string defaults_text() {
  const nlohmann::json defaults = DeploymentThresholds{}.to_json();
  std::string out;
  for (const std::string& name : deployment_threshold_names()) {
    const nlohmann::json& value = defaults.at(name);
    out += (out.empty() ? "" : ", ") + name + "=" +
           (value.is_null() ? "(the robot's limit as tuned, else " + number(kDefaultDeploymentTorqueLimit_N_m) + ")"
                            : number(value.get<double>()));
  }
  return out;
}

}  // namespace

void VerdictFlags::add_to(CLI::App& command) {
  command
      .add_option("--verdict-thresholds", thresholds,
                  "thresholds of the deployability verdict, NAME=VALUE,... over the defaults " + defaults_text() +
                      " (docs/deploying.md)")
      ->check(not_empty());
}

DeploymentThresholds VerdictFlags::deployment() const {
  DeploymentThresholds out;
  if (!thresholds.empty()) out.apply_overrides(thresholds, "--verdict-thresholds");
  out.validate();
  return out;
}

}  // namespace fopid::cli
