// fopid.simulate: the closed loop of given gains, every scenario (robot) or task (plant) with its
// trace as NumPy arrays and the metrics of `fopid_tune simulate`'s metrics.json, from the same
// library calls (sim/simulate, sim/siso_simulate; outputs/simulation_report, outputs/siso_report),
// with what the command prints: for the robot its deployability verdict (tuning/deployability.hpp,
// in the metrics as metrics.json has it, and as text), for a plant its tables' warnings (a run that
// diverged or did not settle, a loop that is unstable).
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "model_choice.hpp"
#include "plant_gains.hpp"
#include "fopid/outputs/deployability_report.hpp"
#include "fopid/outputs/recorded_controller.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/deployability.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace py = pybind11;

namespace fopid::python {

// The lines of `text` that begin with "Warning: ", without it.
std::vector<std::string> warning_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Warning: ", 0) == 0) out.push_back(line.substr(9));
  }
  return out;
}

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

// The thresholds of `verdict_thresholds` ("NAME=VALUE,...", the command's --verdict-thresholds)
// over the defaults.
DeploymentThresholds verdict_thresholds(const py::dict& arguments) {
  DeploymentThresholds thresholds;
  if (!arguments["verdict_thresholds"].is_none()) {
    thresholds.apply_overrides(py::cast<std::string>(arguments["verdict_thresholds"]), "verdict_thresholds");
  }
  thresholds.validate();
  return thresholds;
}

py::dict run_simulate(const py::handle& gains_value, const py::dict& arguments) {
  const ModelChoice choice = model_choice(arguments);
  py::dict out;
  py::dict traces;
  if (choice.plant) {
    if (!arguments["verdict_thresholds"].is_none()) {
      throw InputError("verdict_thresholds = " + py::cast<std::string>(py::repr(arguments["verdict_thresholds"])) +
                       ": the robot's deployability verdict, not used with plant; leave it out");
    }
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
    const std::string text = "Plant: " + siso_plant_label(choice.plant_scenarios.front().plant) + "\n" +
                             siso_metrics_table(controller, choice.plant_options, runs);
    out["text"] = text;
    out["warnings"] = warning_lines(text);
  } else {
    if (choice.uncertainty) throw InputError("uncertainty: fopid.simulate runs the nominal robot; leave it out");
    const Gains gains = gains_from_python(gains_value, "gains");
    // The box the verdict checks: the paper's for "paper", a result file's search box (tuned_box).
    std::optional<Bounds> box;
    if (py::isinstance<py::str>(gains_value)) {
      const std::string text = py::cast<std::string>(gains_value);
      box = tuned_box(text, read_recorded_controller(text, "gains", paper_gains_names()));
    }
    const DeploymentThresholds thresholds = verdict_thresholds(arguments);
    SimOptions options = choice.options;
    options.record_trace = true;
    std::vector<ScenarioRun> runs;
    {
      py::gil_scoped_release released;
      for (const Scenario& s : choice.scenarios) runs.push_back({s.id, simulate(CompiledScenario(s), gains, options)});
    }
    // As `simulate` judges the gains (tuner/simulate_command.cpp): the nominal runs, one thread.
    const DeploymentCase judged{choice.scenarios, choice.options, gains, box, std::nullopt, std::nullopt};
    Deployability verdict;
    {
      py::gil_scoped_release released;
      verdict = judge_deployability(judged, thresholds, 1);
    }
    for (const ScenarioRun& run : runs) traces[py::str(run.id)] = robot_trace(run.result.trace);
    // The settings as `simulate` records them (ModelFlags::to_json).
    nlohmann::json settings = choice.options.to_json();
    nlohmann::json definitions = nlohmann::json::object();
    for (const Scenario& s : choice.scenarios) definitions[s.id] = scenario_to_json(s);
    settings["scenario_selector"] = py::cast<std::string>(arguments["scenario_selector"]);
    settings["scenario_definitions"] = definitions;
    nlohmann::json metrics = simulation_metrics_json(gains, settings, runs);
    metrics["deployability"] = deployability_to_json(verdict);
    out["metrics_json"] = metrics.dump(2) + "\n";
    out["text"] = "Gains: " + to_string(gains) + "\n\n" + metrics_table(runs, choice.options.criterion) + "\n" +
                  deployability_text(verdict, "these gains");
    std::vector<std::string> failed;
    for (const DeploymentCheck& check : verdict.checks) {
      if (!check.ok) failed.push_back(check.name + ": " + check.detail);
    }
    out["warnings"] = failed;
  }
  out["runs"] = traces;
  return out;
}

}  // namespace

void bind_simulate(py::module_& m) { m.def("_simulate", &run_simulate, py::arg("gains"), py::arg("arguments")); }

}  // namespace fopid::python
