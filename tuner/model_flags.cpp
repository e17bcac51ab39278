#include "commands.hpp"
#include "flag_checks.hpp"

#include "fopid/sim/cost.hpp"
#include "fopid/support/errors.hpp"

namespace fopid::cli {

void ModelFlags::add_to(CLI::App& command) {
  command.add_option("--scenario", scenario,
                     "all, an id (circle, s_shape, lemniscate, line, line_disturbed; ids are "
                     "lower-case letters, digits, _ and -), a scenario .json file (an item with a / "
                     "or ending in .json), or a comma-separated list of these")
      ->capture_default_str();
  command.add_option("--robot", robot_file, "robot .json file replacing every scenario's robot")
      ->check(not_empty());
  substeps_option = command.add_option("--substeps", substeps,
                                       "RK4 steps per control sample (default: the scenario's, 10)")
                        ->check(whole_number_of<int>());
  tau_max_option = command.add_option("--tau-max", tau_max,
                                      "per-wheel torque limit in N m (default: the robot's, none)")
                       ->check(finite_number());
  criterion_option = command.add_option("--criterion", criterion, "cost criterion: iae, ise, itae, itse")
                         ->capture_default_str();
  command.add_option("--fractional", fractional, "fractional operator: gl, gl_short, gl_blocked, gl_fft, oustaloup")
      ->capture_default_str();
  command.add_option("--memory-length", fractional_settings.memory_length,
                     "gl_short, gl_blocked: samples summed exactly")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  command.add_option("--block-length", fractional_settings.block_length,
                     "gl_blocked: lags per block of the older history")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  command.add_option("--oustaloup-order", fractional_settings.oustaloup_order,
                     "oustaloup: N (2N+1 sections)")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  command.add_option("--band-low", fractional_settings.band_low_rad_s, "oustaloup: band low end, rad/s")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--band-high", fractional_settings.band_high_rad_s,
                     "oustaloup: band high end, rad/s")
      ->check(finite_number())
      ->capture_default_str();
  controller_option = command.add_option("--controller", controller,
                     "control law: paper (the paper's computed torque on the axle point) or "
                     "offset_point (exact linearisation of a point --lookahead ahead of the axle); with --plant: "
                     "fopid (default) or fopid_series")
      ->capture_default_str();
  command.add_option("--lookahead", lookahead_m, "offset_point: look-ahead l in m, > 0")
      ->check(finite_number())
      ->capture_default_str();
  error_cap_option = command.add_option("--error-cap", error_cap,
                                        "cap on |e| and divergence threshold (m, rad; with --plant: the "
                                        "plant output's units, default 1000)")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--uncertainty", uncertainty,
                     "the robot as it will be (plant mismatch, pose noise, torque limit): default "
                     "(docs/model.md section 7's set, scenarios/uncertainty.json) or an uncertainty "
                     ".json file; not given: the nominal robot")
      ->check(not_empty());
}

std::vector<Scenario> ModelFlags::scenarios() const {
  ScenarioOverrides overrides;
  overrides.robot_file = robot_file;
  if (substeps_option->count() > 0) overrides.substeps = substeps;
  if (tau_max_option->count() > 0) overrides.tau_max_N_m = tau_max;
  std::vector<Scenario> selected = resolve_scenarios(scenario, "--scenario");
  for (Scenario& s : selected) overrides.apply(s);
  return selected;
}

SimOptions ModelFlags::sim_options(const std::vector<Scenario>& selected) const {
  SimOptions options;
  options.criterion = criterion_from_string(criterion, "--criterion");
  options.fractional = fractional_settings;
  options.fractional.method = fractional_method_from_string(fractional, "--fractional");
  options.error_cap = error_cap;
  options.controller.structure = control_structure_from_string(controller, "--controller");
  options.controller.lookahead_m = lookahead_m;
  for (const Scenario& s : selected) options.validate(s.sample_time_s);
  return options;
}

nlohmann::json ModelFlags::to_json(const std::vector<Scenario>& selected,
                                   const SimOptions& options) const {
  nlohmann::json j = options.to_json();
  nlohmann::json scenario_settings = nlohmann::json::object();
  for (const Scenario& s : selected) scenario_settings[s.id] = scenario_to_json(s);
  j["scenario_selector"] = scenario;
  j["scenario_definitions"] = scenario_settings;
  return j;
}

}  // namespace fopid::cli
