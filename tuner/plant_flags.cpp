#include <algorithm>
#include <cmath>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/sim/siso_scenario.hpp"
#include "fopid/support/errors.hpp"

namespace fopid::cli {

namespace {

// The value of a given option as typed, quoted as the messages quote values.
std::string typed(const CLI::Option* option) { return option->get_name() + " = \"" + option->as<std::string>() + "\""; }

bool is_plant_form(const std::string& name) {
  const auto& forms = siso_controller_form_names();
  return std::find(forms.begin(), forms.end(), name) != forms.end();
}

}  // namespace

const std::vector<std::string>& robot_model_flags() {
  static const std::vector<std::string> flags = {
      "--scenario",   "--robot",        "--substeps",        "--tau-max",   "--fractional",
      "--memory-length", "--block-length", "--oustaloup-order", "--band-low", "--band-high",
      "--lookahead",  "--latency", "--torque-rate-limit", "--channel-weights", "--uncertainty"};
  return flags;
}

void PlantFlags::add_to(CLI::App& app) {
  command = &app;
  plant_option = app.add_option("--plant", plant,
                                "a transfer-function plant instead of the robot (docs/plants.md): an expression "
                                "in s (\"66.16*exp(-1.93*s)/(12.72*s^0.5+1)\"), a plant .json file, or a "
                                "built-in name (third_order_lag, fluid_tank, dc_servo, podlubny, "
                                "padula_visioli_tau01/03/05/07)")
                     ->check(not_empty());
  loop_options.push_back(app.add_option("--task", task,
                                        "with --plant: setpoint (unit step of the reference), load (unit "
                                        "step disturbance at the plant input) or both (two runs, costs summed)")
                             ->capture_default_str());
  loop_options.push_back(app.add_option("--horizon", horizon_s,
                                        "with --plant: simulated seconds (default: 20 time scales of the plant)")
                             ->check(finite_number()));
  loop_options.push_back(app.add_option("--sample-time", sample_time_s,
                                        "with --plant: the simulation and controller step in s (default: the "
                                        "horizon / 4000, reduced to divide the dead time)")
                             ->check(finite_number()));
}

void PlantFlags::check_mode(const ModelFlags& model, const std::vector<std::string>& robot_only) const {
  if (given()) {
    for (const std::string& name : robot_only) {
      const CLI::Option* option = command->get_option(name);
      if (option->count() > 0) {
        throw InputError(typed(option) + ": a flag of the robot, not used with --plant (the plant's loop is set by "
                         "--task, --horizon, --sample-time, --controller, --derivative-filter); leave it out");
      }
    }
    if (model.given("--controller") && !is_plant_form(model.controller)) {
      throw InputError(typed(command->get_option("--controller")) +
                       ": with --plant the controller is a plant controller's form (expected one of: fopid, fopid_series)");
    }
    return;
  }
  for (const CLI::Option* option : loop_options) {
    if (option->count() > 0) {
      throw InputError(typed(option) + ": a flag of a plant's loop, only used with --plant; give --plant too, or "
                       "leave it out");
    }
  }
  if (model.given("--controller") && is_plant_form(model.controller)) {
    throw InputError(typed(command->get_option("--controller")) +
                     ": a plant controller's form, only used with --plant (the robot's control laws: paper, "
                     "offset_point); give --plant too");
  }
}

void refuse_flags_outside(const CLI::App& command, const std::vector<std::string>& allowed, const std::string& name) {
  for (const CLI::Option* option : command.get_options()) {
    if (option->count() > 0 && option->get_name().rfind("--", 0) == 0 &&
        std::find(allowed.begin(), allowed.end(), option->get_name()) == allowed.end()) {
      std::string list;
      for (const std::string& flag : allowed) list += (list.empty() ? "" : ", ") + flag;
      throw InputError(typed(option) + ": not used with --plant (" + name + " --plant takes " + list + "); leave it out");
    }
  }
}

std::optional<PlantRobustSettings> plant_robust_settings(const PlantFlags& plant, const std::string& uncertainty,
                                                         const RobustFlags& robust, std::uint64_t default_draw_seed,
                                                         const SisoScenario& nominal) {
  if (uncertainty.empty() || uncertainty == "none") {
    robust.settings(std::nullopt);  // refuses a robust flag given without --uncertainty
    return std::nullopt;
  }
  PlantRobustSettings r;
  r.uncertainty = parse_plant_uncertainty(uncertainty, nominal.plant.transfer, "--uncertainty");
  r.grid.horizon_s = plant.loop_options[1]->count() > 0
                         ? plant.horizon_s
                         : default_horizon_s(nominal.plant.transfer);
  if (plant.loop_options[2]->count() > 0) r.grid.sample_time_s = plant.sample_time_s;
  r.samples = robust.samples;
  r.risk = parse_risk(robust.risk, "--risk");
  r.validation_draws = robust.validate;
  const bool seeded = robust.draw_seed_option != nullptr && robust.draw_seed_option->count() > 0;
  r.draw_seed = seeded ? robust.draw_seed : default_draw_seed;
  r.validate();
  return r;
}

std::vector<SisoScenario> PlantFlags::scenarios() const {
  std::vector<SisoTask> tasks;
  if (task == "both") {
    tasks = {SisoTask::setpoint, SisoTask::load};
  } else {
    if (task != "setpoint" && task != "load") {
      throw InputError("--task = \"" + task + "\": unknown task (expected one of: setpoint, load, both)");
    }
    tasks = {siso_task_from_string(task, "--task")};
  }
  const SisoPlant siso_plant = parse_siso_plant(plant, "--plant");
  const auto given_number = [this](std::size_t index, double value) {
    return loop_options[index]->count() > 0 ? std::optional<double>(value) : std::nullopt;
  };
  std::vector<SisoScenario> out;
  for (SisoTask t : tasks) out.push_back(make_siso_scenario(siso_plant, t, given_number(1, horizon_s), given_number(2, sample_time_s)));
  return out;
}

SisoController plant_gains(const PlantFlags& plant, const std::string& gains_text, const SisoControllerSpec& spec) {
  if (plant.command->get_option("--gains")->count() == 0) {
    const auto& names = siso_parameter_names(spec.form);
    std::string example;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i > 0) example += ',';
      example += std::string(names[i]) + "=..";
    }
    throw InputError("--gains: with --plant the controller's gains must be given (" + example + ")");
  }
  return parse_siso_controller(gains_text, spec, "--gains");
}

std::string plant_label(const SisoPlant& plant) { return siso_plant_label(plant); }

SisoOptions PlantFlags::options(const ModelFlags& model) const {
  SisoOptions options;
  if (model.given("--controller")) {
    options.controller.form = siso_controller_form_from_string(model.controller, "--controller");
  }
  if (model.given("--derivative-filter")) {
    const CLI::Option* filter = command->get_option("--derivative-filter");
    if (options.controller.form != SisoControllerForm::fopid) {
      throw InputError(typed(filter) + ": the derivative filter is fopid's (fopid_series filters by N)");
    }
    if (!(model.derivative_filter_s > 0)) throw InputError(typed(filter) + ": must be > 0");
    options.controller.derivative_filter_s = model.derivative_filter_s;
  }
  options.criterion = criterion_from_string(model.criterion, "--criterion");
  if (model.given("--error-cap")) options.error_cap = model.error_cap;
  options.validate();
  return options;
}

PlantRecord plant_record_of_flags(const PlantFlags& plant, const ModelFlags& model, const std::string& gains_text) {
  PlantRecord record;
  record.source = "--plant " + plant.plant;
  record.scenarios = plant.scenarios();
  record.options = plant.options(model);
  record.controller = plant_gains(plant, gains_text, record.options.controller);
  return record;
}

}  // namespace fopid::cli
