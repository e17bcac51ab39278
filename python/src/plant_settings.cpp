#include "plant_settings.hpp"

#include <string>

#include "fopid/model/plant_uncertainty.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"

namespace py = pybind11;

namespace fopid::python {

namespace {

bool given(const py::dict& arguments, const char* key) { return arguments.contains(key) && !arguments[key].is_none(); }

}  // namespace

PlantConstraints plant_constraints_of(const py::dict& arguments) {
  PlantConstraints c;
  if (given(arguments, "max_sensitivity")) c.max_sensitivity = py::cast<double>(arguments["max_sensitivity"]);
  if (given(arguments, "require_stable")) c.require_stable = py::cast<bool>(arguments["require_stable"]);
  if (given(arguments, "min_phase_margin")) c.min_phase_margin_deg = py::cast<double>(arguments["min_phase_margin"]);
  return c;
}

std::optional<PlantRobustSettings> plant_robust_of(const py::dict& arguments, const SisoScenario& nominal) {
  const std::string text = given(arguments, "uncertainty") ? py::cast<std::string>(arguments["uncertainty"]) : "";
  if (text.empty() || text == "none") {
    if (given(arguments, "draw_seed")) {
      throw InputError("draw_seed = " + py::cast<std::string>(py::repr(arguments["draw_seed"])) +
                       ": only used with uncertainty (robust tuning); give uncertainty too, or leave it out");
    }
    return std::nullopt;
  }
  PlantRobustSettings r;
  r.uncertainty = parse_plant_uncertainty(text, nominal.plant.transfer, "uncertainty");
  r.grid.horizon_s = given(arguments, "horizon")
                         ? py::cast<double>(arguments["horizon"])
                         : default_horizon_s(nominal.plant.transfer);
  if (given(arguments, "sample_time")) r.grid.sample_time_s = py::cast<double>(arguments["sample_time"]);
  r.samples = py::cast<std::int64_t>(arguments["samples"]);
  r.risk = parse_risk(py::cast<std::string>(arguments["risk"]), "risk");
  r.validation_draws = given(arguments, "validate") ? py::cast<std::int64_t>(arguments["validate"]) : 0;
  r.draw_seed = given(arguments, "draw_seed") ? py::cast<std::uint64_t>(arguments["draw_seed"])
                                              : py::cast<std::uint64_t>(arguments["seed"]);
  r.validate();
  return r;
}

void refuse_plant_settings(const py::dict& arguments) {
  for (const char* key : {"max_sensitivity", "require_stable", "min_phase_margin", "draw_seed"}) {
    if (!given(arguments, key)) continue;
    if (py::isinstance<py::bool_>(arguments[key]) && !py::cast<bool>(arguments[key])) continue;
    throw InputError(std::string(key) + " = " + py::cast<std::string>(py::repr(arguments[key])) +
                     ": an argument of a plant's tuning, only used with plant; give plant too, or leave it out");
  }
}

}  // namespace fopid::python
