// fopid.analyze: the loop margins (continuous and discrete) and, for the robot, the long-horizon
// probes of `fopid_tune analyze` (analysis/stability, analysis/plant_loop), as the dict its
// --out file holds under "margins" (and "probes").
#include <string>

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "model_choice.hpp"
#include "plant_gains.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/support/errors.hpp"

namespace py = pybind11;

namespace fopid::python {

namespace {

// The JSON text of the analysis (Python's json module makes it a dict).
std::string run_analyze(const py::handle& gains_value, const py::dict& arguments) {
  const ModelChoice choice = model_choice(arguments);
  if (choice.plant) {
    const SisoScenario& scenario = choice.plant_scenarios.front();
    const SisoController controller = plant_controller(gains_value, choice.plant_options.controller, "gains");
    nlohmann::json out;
    {
      py::gil_scoped_release released;
      out["margins"] = plant_loop_analysis_to_json(
          analyze_plant_loop(controller, scenario.plant.transfer, scenario.timing.sample_time_s));
    }
    return out.dump();
  }
  if (choice.uncertainty) {
    throw InputError("uncertainty: analyze studies the nominal loop, not draws; leave it out");
  }
  const Gains gains = gains_from_python(gains_value, "gains");
  ProbeSettings probe;
  probe.horizon_s = py::cast<double>(arguments["probe_horizon"]);
  for (const Scenario& s : choice.scenarios) probe.validate(s);
  const int threads = resolve_thread_count(py::cast<int>(arguments["threads"]), "threads");
  common_sample_time(choice.scenarios, "scenario");
  const bool probes = py::cast<bool>(arguments["probes"]);
  py::gil_scoped_release released;
  return stability_to_json(analyze_stability(choice.scenarios, gains, choice.options, probe, probes, threads)).dump();
}

}  // namespace

void bind_analyze(py::module_& m) { m.def("_analyze", &run_analyze, py::arg("gains"), py::arg("arguments")); }

}  // namespace fopid::python
