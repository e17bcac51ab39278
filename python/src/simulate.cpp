// fopid.simulate: the closed loop of given gains, every scenario (robot) or task (plant) with its
// trace as NumPy arrays and the metrics of `fopid_tune simulate`'s metrics.json, from the same
// library calls (sim/simulate, sim/siso_simulate; outputs/simulation_report, outputs/siso_report).
// The verdict (`deployability`) that the command adds to metrics.json is left to fopid.analyze's
// caller and the CLI.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "model_choice.hpp"
#include "plant_gains.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/support/errors.hpp"

namespace py = pybind11;

namespace fopid::python {

namespace {

// Columns of `rows` picked by `field`, as an (n,) array or (n, k) for k fields.
template <typename Row, std::size_t K>
py::array_t<double> columns(const std::vector<Row>& rows, const std::array<double Row::*, K>& fields) {
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::array_t<double> out = K == 1 ? py::array_t<double>(n) : py::array_t<double>({n, static_cast<py::ssize_t>(K)});
  double* data = out.mutable_data();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < K; ++k) data[i * K + k] = rows[i].*fields[k];
  }
  return out;
}

py::dict robot_trace(const std::vector<TraceRow>& trace) {
  py::dict d;
  d["t"] = columns(trace, std::array{&TraceRow::t});
  d["reference"] = columns(trace, std::array{&TraceRow::x_d, &TraceRow::y_d, &TraceRow::theta_d});
  d["state"] = columns(trace, std::array{&TraceRow::x, &TraceRow::y, &TraceRow::theta});
  d["error"] = columns(trace, std::array{&TraceRow::e_x, &TraceRow::e_y, &TraceRow::e_theta});
  d["velocity"] = columns(trace, std::array{&TraceRow::v, &TraceRow::omega});
  d["control"] = columns(trace, std::array{&TraceRow::tau_R, &TraceRow::tau_L});
  d["control_demand"] = columns(trace, std::array{&TraceRow::tau_R_demand, &TraceRow::tau_L_demand});
  return d;
}

py::dict plant_trace(const std::vector<SisoTraceRow>& trace) {
  py::dict d;
  d["t"] = columns(trace, std::array{&SisoTraceRow::t});
  d["reference"] = columns(trace, std::array{&SisoTraceRow::r});
  d["state"] = columns(trace, std::array{&SisoTraceRow::y});
  d["error"] = columns(trace, std::array{&SisoTraceRow::e});
  d["control"] = columns(trace, std::array{&SisoTraceRow::u});
  d["load"] = columns(trace, std::array{&SisoTraceRow::d});
  return d;
}

py::dict run_simulate(const py::handle& gains_value, const py::dict& arguments) {
  const ModelChoice choice = model_choice(arguments);
  py::dict out;
  py::dict traces;
  if (choice.plant) {
    const SisoController controller = plant_controller(gains_value, choice.plant_options.controller, "gains");
    SisoOptions options = choice.plant_options;
    options.record_trace = true;
    std::vector<SisoRun> runs;
    {
      py::gil_scoped_release released;
      for (const SisoScenario& s : choice.plant_scenarios) {
        runs.push_back({std::string(to_string(s.task)), s, simulate_siso(CompiledSisoScenario(s), controller.gains, options)});
      }
    }
    for (const SisoRun& run : runs) traces[py::str(run.id)] = plant_trace(run.result.trace);
    out["metrics_json"] = siso_metrics_file_json(controller, choice.plant_options, runs).dump(2) + "\n";
  } else {
    if (choice.uncertainty) throw InputError("uncertainty: fopid.simulate runs the nominal robot; leave it out");
    const Gains gains = gains_from_python(gains_value, "gains");
    SimOptions options = choice.options;
    options.record_trace = true;
    std::vector<ScenarioRun> runs;
    {
      py::gil_scoped_release released;
      for (const Scenario& s : choice.scenarios) runs.push_back({s.id, simulate(CompiledScenario(s), gains, options)});
    }
    for (const ScenarioRun& run : runs) traces[py::str(run.id)] = robot_trace(run.result.trace);
    // The settings as `simulate` records them (ModelFlags::to_json).
    nlohmann::json settings = choice.options.to_json();
    nlohmann::json definitions = nlohmann::json::object();
    for (const Scenario& s : choice.scenarios) definitions[s.id] = scenario_to_json(s);
    settings["scenario_selector"] = py::cast<std::string>(arguments["scenario_selector"]);
    settings["scenario_definitions"] = definitions;
    out["metrics_json"] = simulation_metrics_json(gains, settings, runs).dump(2) + "\n";
  }
  out["runs"] = traces;
  return out;
}

}  // namespace

void bind_simulate(py::module_& m) { m.def("_simulate", &run_simulate, py::arg("gains"), py::arg("arguments")); }

}  // namespace fopid::python
