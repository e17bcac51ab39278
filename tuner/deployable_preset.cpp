// tune --deployable (issue 20, item 4; docs/deploying.md): a preset that tunes for the
// deployability verdict. It sets the offset-point law (the paper's cannot hold a line: docs/errata.md
// E8), the robot's torque limit (the verdict's: --tau-max, the threshold torque_limit_N_m, else
// 0.5 N m), the default uncertainty set with held-out validation (unless --uncertainty names
// another), and the verdict's thresholds as the run's constraints; the flags it sets itself are
// refused beside it, so that the run is what the verdict judges.
#include "commands.hpp"

#include <algorithm>

#include "fopid/support/errors.hpp"

namespace fopid::cli {

namespace {

// The probes of the preset's stability constraint (--probe-horizon changes it): a 1000 s line
// shows the paper's drift 5 times over its tolerance, at a third of a 3600 s probe's cost. The
// verdict re-checks the optimum at its own probe_horizon_s.
constexpr double kDeployableProbeHorizon_s = 1000.0;

// The preset's box (--bounds changes it): the paper's with Ki up to 20 and the derivative order up
// to 2 (the orders' whole range). In the paper's box the constraints push Ki and b onto its edges
// (measured: Ki = 5, b = 0.9993, docs/deploying.md), and the box, not the requirements, would
// decide the gains.
constexpr double kDeployableKiHigh = 20.0;
constexpr double kDeployableDerivativeOrderHigh = 2.0;

// "--min-phase-margin = 30 with --deployable: <why>" (a flag without a value: its name alone; a
// text value in quotes).
void refuse(const CLI::Option* option, const std::string& why, bool text = false) {
  if (option == nullptr || option->count() == 0) return;
  const std::string typed = option->as<std::string>();
  const std::string value =
      option->get_expected_max() == 0 ? "" : " = " + (text ? "\"" + typed + "\"" : typed);
  throw InputError(option->get_name() + value + " with --deployable: " + why);
}

}  // namespace

std::optional<UncertaintySet> deployable_uncertainty(const TuneCommand& command, const std::vector<Scenario>& scenarios) {
  std::optional<UncertaintySet> set = command.model.uncertainty_set(scenarios);
  if (set || !command.deployable) return set;
  UncertaintySet fallback = resolve_uncertainty("default", "--deployable");
  fallback.check_for_run(scenarios);
  return fallback;
}

void apply_deployable_preset(const TuneCommand& command, TuneJob& job) {
  if (!command.deployable) return;
  if (command.model.controller != "offset_point" && command.controller_option->count() > 0) {
    refuse(command.controller_option,
           "the preset tunes the offset-point law (the paper's law cannot hold a straight line, docs/errata.md E8)",
           true);
  }
  const std::string constraints_why =
      "the preset's constraints are the verdict's thresholds; set them with --verdict-thresholds";
  refuse(command.require_stable_option, constraints_why);
  refuse(command.min_phase_margin_option, constraints_why);
  refuse(command.max_sensitivity_option, constraints_why);
  refuse(command.max_torque_option, constraints_why);
  refuse(command.max_steady_error_option, constraints_why);
  if (job.robust->validation_draws == 0) {
    throw InputError("--validate = 0 with --deployable: the verdict judges the optimum on held-out draws "
                     "(its worst draw, the diverged ones); give at least one");
  }
  job.simulation.controller.structure = ControlStructure::offset_point;
  if (command.bounds.empty()) {
    // A parameter held by --fix keeps its collapsed box.
    Bounds& box = job.bounds;
    if (box.lower[1] < box.upper[1]) box.upper[1] = std::max(box.upper[1], kDeployableKiHigh);
    if (box.lower[4] < box.upper[4]) box.upper[4] = std::max(box.upper[4], kDeployableDerivativeOrderHigh);
  }
  // The robot as it will be deployed: the verdict's torque limit on every scenario, unless
  // --tau-max gave the robot one.
  const DeploymentThresholds& t = job.deployment;
  if (command.model.tau_max_option->count() == 0) {
    const double limit = t.torque_limit_N_m.value_or(kDefaultDeploymentTorqueLimit_N_m);
    for (Scenario& s : job.scenarios) s.robot.tau_max_N_m = limit;
  }
  const DeploymentTorqueLimit limit = deployment_torque_limit(t, job.scenarios, job.robust->uncertainty);
  StabilityConstraints& c = job.constraints;
  c.require_stable = true;
  if (command.probe_horizon_option->count() == 0) c.probe_horizon_s = kDeployableProbeHorizon_s;
  c.min_phase_margin_deg = t.min_phase_margin_deg;
  c.max_sensitivity = t.max_sensitivity;
  c.max_torque_N_m = limit.limit_N_m;
  c.max_saturated_fraction = t.max_saturated_fraction;
  c.max_steady_error_m = t.max_steady_error_m;
  c.max_integral_time_s = t.max_integral_time_s;
  c.settle_time_s = t.settle_time_s;
  // Beside the deployable gains: the paper's, under the paper's own law.
  job.paper_controller = ControllerSettings{ControlStructure::paper, job.simulation.controller.lookahead_m};
}

}  // namespace fopid::cli
