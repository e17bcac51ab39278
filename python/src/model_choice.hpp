#pragma once
// The loop a Python call names (docs/python.md, "Arguments"): the robot's scenarios and settings,
// or a transfer-function plant's tasks and settings, from the keyword arguments that
// python/fopid/__init__.py passes on as one dict. The values go through the library's own parsers
// (resolve_scenarios, parse_siso_plant, criterion_from_string, ...), the ones the CLI's flags use,
// so a call and the command with the same values build the same problem and refuse the same
// values with the same rule (the argument named as Python spells it: `criterion = "x": ...`).
#include <optional>
#include <vector>

#include <pybind11/pybind11.h>

#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/sim/siso_simulate.hpp"

namespace fopid::python {

struct ModelChoice {
  bool plant = false;
  // The robot (plant false): `fopid_tune ... --scenario S --criterion C ...`.
  std::vector<Scenario> scenarios;
  SimOptions options;
  std::optional<UncertaintySet> uncertainty;  // none: the nominal robot
  // A plant (plant true): `--plant P --task T ...`, the tasks setpoint, load or both in that order.
  std::vector<SisoScenario> plant_scenarios;
  SisoOptions plant_options;
};

// Keys: scenario (None, a selector or a list of them), plant (None or text), task, horizon,
// sample_time, criterion, fractional (None: gl), controller (None: the kind's default), lookahead,
// derivative_filter, latency, error_cap (None: the kind's default), uncertainty (None or a
// selector; a plant's is left to plant_settings.hpp). A robot's argument given with a plant, or a
// plant's without one, is refused. Throws InputError (ValueError).
ModelChoice model_choice(const pybind11::dict& arguments);

}  // namespace fopid::python
