#include "model_choice.hpp"

#include <string>

#include "fopid/control/control_structure.hpp"
#include "fopid/control/fractional.hpp"
#include "fopid/model/siso_plant.hpp"
#include "fopid/sim/cost.hpp"
#include "fopid/sim/siso_scenario.hpp"
#include "fopid/support/errors.hpp"

namespace py = pybind11;

namespace fopid::python {

namespace {

bool given(const py::dict& arguments, const char* key) {
  return arguments.contains(key) && !arguments[key].is_none();
}

std::string text(const py::dict& arguments, const char* key) { return py::cast<std::string>(arguments[key]); }

std::optional<double> number(const py::dict& arguments, const char* key) {
  if (!given(arguments, key)) return std::nullopt;
  return py::cast<double>(arguments[key]);
}

// "circle,line" from "circle,line" or ["circle", "line"].
std::string scenario_selector(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return py::cast<std::string>(value);
  std::string selector;
  for (const py::handle item : value) selector += (selector.empty() ? "" : ",") + py::cast<std::string>(item);
  return selector;
}

void refuse(const py::dict& arguments, const char* key, const std::string& why) {
  if (given(arguments, key)) {
    throw InputError(std::string(key) + " = " + py::cast<std::string>(py::repr(arguments[key])) + ": " + why);
  }
}

}  // namespace

ModelChoice model_choice(const py::dict& arguments) {
  ModelChoice choice;
  choice.plant = given(arguments, "plant");
  if (choice.plant) {
    // uncertainty is a plant's too (plant_settings.hpp reads it where it is used).
    for (const char* key : {"scenario", "fractional", "lookahead", "latency"}) {
      refuse(arguments, key, "an argument of the robot, not used with plant; leave it out");
    }
    const std::string task = text(arguments, "task");
    std::vector<SisoTask> tasks;
    if (task == "both") {
      tasks = {SisoTask::setpoint, SisoTask::load};
    } else {
      tasks = {siso_task_from_string(task, "task")};
    }
    const SisoPlant plant = parse_siso_plant(text(arguments, "plant"), "plant");
    for (const SisoTask t : tasks) {
      choice.plant_scenarios.push_back(
          make_siso_scenario(plant, t, number(arguments, "horizon"), number(arguments, "sample_time")));
    }
    SisoOptions& o = choice.plant_options;
    if (given(arguments, "controller")) {
      o.controller.form = siso_controller_form_from_string(text(arguments, "controller"), "controller");
    }
    if (const std::optional<double> filter = number(arguments, "derivative_filter")) {
      if (o.controller.form != SisoControllerForm::fopid) {
        throw InputError("derivative_filter = " + std::to_string(*filter) +
                         ": the derivative filter is fopid's (fopid_series filters by N)");
      }
      if (!(*filter > 0)) throw InputError("derivative_filter = " + std::to_string(*filter) + ": must be > 0");
      o.controller.derivative_filter_s = *filter;
    }
    o.criterion = criterion_from_string(text(arguments, "criterion"), "criterion");
    if (const std::optional<double> cap = number(arguments, "error_cap")) o.error_cap = *cap;
    o.validate();
    return choice;
  }
  for (const char* key : {"task", "horizon", "sample_time"}) {
    refuse(arguments, key, "an argument of a plant's loop, only used with plant; give plant too, or leave it out");
  }
  choice.scenarios = resolve_scenarios(given(arguments, "scenario") ? scenario_selector(arguments["scenario"]) : "all",
                                       "scenario");
  SimOptions& o = choice.options;
  o.criterion = criterion_from_string(text(arguments, "criterion"), "criterion");
  if (given(arguments, "fractional")) {
    o.fractional.method = fractional_method_from_string(text(arguments, "fractional"), "fractional");
  }
  if (given(arguments, "controller")) {
    o.controller.structure = control_structure_from_string(text(arguments, "controller"), "controller");
  }
  if (const std::optional<double> lookahead = number(arguments, "lookahead")) o.controller.lookahead_m = *lookahead;
  if (const std::optional<double> filter = number(arguments, "derivative_filter")) o.loop.derivative_filter_s = *filter;
  if (given(arguments, "latency")) o.loop.latency_samples = py::cast<int>(arguments["latency"]);
  if (const std::optional<double> cap = number(arguments, "error_cap")) o.error_cap = *cap;
  for (const Scenario& s : choice.scenarios) o.validate(s.sample_time_s);
  if (given(arguments, "uncertainty")) {
    const std::string selector = text(arguments, "uncertainty");
    if (selector != "none") {
      choice.uncertainty = resolve_uncertainty(selector, "uncertainty");
      choice.uncertainty->check_for_run(choice.scenarios);
    }
  }
  return choice;
}

}  // namespace fopid::python
