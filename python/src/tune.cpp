// fopid.tune: the robot's tuning job of `fopid_tune tune` (tuning/tuning.hpp's run_tune_job), its
// result file (outputs/results.hpp's tune_result_json) and Table 1 (tune_markdown), built from the
// same library calls as the command, so that the same seed gives the command's result bit for bit.
// A callback sees every generation and may stop the run; Ctrl-C (KeyboardInterrupt) stops it
// after the batch in progress, through the library's one stop channel (RunObserver::
// stop_requested), and the best found so far is returned, marked interrupted.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "model_choice.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/results.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/fixed_parameters.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning.hpp"

namespace py = pybind11;

namespace fopid::python {

namespace {

py::array_t<double> point_array(const ParameterVector& p) { return py::array_t<double>(p.size(), p.data()); }

// The job's observer: the Python callback after every generation, Ctrl-C before every batch. It
// runs on the job's thread, which holds no GIL while the batches run: it takes the GIL for its
// Python calls only.
class PythonObserver final : public RunObserver {
 public:
  explicit PythonObserver(py::object callback) : callback_(std::move(callback)) {}
  ~PythonObserver() override {
    py::gil_scoped_acquire gil;
    error_.reset();
    callback_ = py::object();
  }

  void generation_finished(const GenerationReport& report) override {
    if (stop_ || callback_.is_none()) return;
    py::gil_scoped_acquire gil;
    const GenerationStats& last = report.generations.back();
    py::dict state;
    state["optimizer"] = std::string(report.optimizer);
    state["generation"] = last.generation;
    state["evaluations"] = last.evaluations;
    state["best_cost"] = last.best;
    state["median_cost"] = last.median;
    state["worst_cost"] = last.worst;
    state["best_point"] = point_array(report.problem.best_point());
    try {
      if (py::bool_(callback_(state))) stop_ = true;
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      stop_ = true;
    }
  }

  bool stop_requested() override {
    if (stop_) return true;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
        PyErr_Clear();
        keyboard_interrupt_ = true;
      } else {
        error_.emplace();  // takes the pending exception
      }
      stop_ = true;
    }
    return stop_;
  }

  bool keyboard_interrupt() const { return keyboard_interrupt_; }
  // Raises what the callback or a signal handler raised, if anything (with the GIL held).
  void raise_pending() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }

 private:
  py::object callback_;
  bool stop_ = false;
  bool keyboard_interrupt_ = false;
  std::optional<py::error_already_set> error_;
};

std::vector<std::string> optimizer_names_of(const py::handle& value) {
  std::string text;
  if (py::isinstance<py::str>(value)) {
    text = py::cast<std::string>(value);
  } else {
    for (const py::handle item : value) text += (text.empty() ? "" : ",") + py::cast<std::string>(item);
  }
  if (text == "all") return classic_optimizer_names();
  if (text == "every") return optimizer_names();
  std::vector<std::string> names;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    names.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}

std::string optional_text(const py::dict& arguments, const char* key) {
  return arguments[key].is_none() ? "" : py::cast<std::string>(arguments[key]);
}

py::dict run_tune(const py::dict& arguments) {
  const ModelChoice choice = model_choice(arguments);
  if (choice.plant) {
    throw InputError("plant: fopid.tune tunes the robot; for a plant, drive fopid.Problem(plant=...) with an "
                     "optimiser (docs/python.md) or run fopid_tune tune --plant");
  }
  // As run_tune (tuner/tune_command.cpp) builds the job from its flags.
  TuneJob job;
  job.scenarios = choice.scenarios;
  job.simulation = choice.options;
  if (const std::string bounds = optional_text(arguments, "bounds"); !bounds.empty()) {
    job.bounds.apply_overrides(bounds, "bounds");
  }
  job.run.budget = py::cast<std::int64_t>(arguments["budget"]);
  job.run.seed = py::cast<std::uint64_t>(arguments["seed"]);
  job.run.population = py::cast<int>(arguments["population"]);
  const FixedParameters fixed = parse_fixed_parameters(optional_text(arguments, "fix"), "fix");
  fixed.apply_to_bounds(job.bounds, "fix");
  job.run.initial = fixed.apply_to_point(
      parse_gains(py::cast<std::string>(arguments["initial"]), "initial", paper_gains_names()).to_vector());
  job.optimizers = optimizer_names_of(arguments["optimizer"]);
  job.threads = py::cast<int>(arguments["threads"]);
  job.constraints.settle_time_s = job.deployment.settle_time_s;
  if (choice.uncertainty) {
    RobustSettings robust;
    robust.uncertainty = *choice.uncertainty;
    robust.samples = py::cast<std::int64_t>(arguments["samples"]);
    robust.risk = parse_risk(py::cast<std::string>(arguments["risk"]), "risk");
    robust.validation_draws = py::cast<std::int64_t>(arguments["validate"]);
    robust.validate();
    job.robust = robust;
  }
  job.validate();

  PythonObserver observer(arguments["callback"]);
  job.observer = &observer;
  std::vector<std::string> warnings;
  job.warn = [&warnings](const std::string& message) { warnings.push_back(message); };
  TuneOutcome outcome;
  {
    py::gil_scoped_release released;
    outcome = run_tune_job(job);
  }
  observer.raise_pending();
  if (outcome.runs.empty()) {
    if (observer.keyboard_interrupt()) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
      throw py::error_already_set();
    }
    throw InputError("budget: the run stopped before any evaluation");
  }
  const nlohmann::json result = tune_result_json(job, outcome, py::cast<std::string>(arguments["command"]));
  const ResultFile recorded = result_file_from_json(result, "the run");
  const OptimizerRun& best = outcome.runs[outcome.best_run];

  py::dict out;
  out["json"] = result.dump(2) + "\n";
  out["table1"] = tune_markdown(recorded);
  out["interrupted"] = outcome.interrupted;
  out["keyboard_interrupt"] = observer.keyboard_interrupt();
  out["gains"] = gains_to_python(Gains::from_vector(best.result.best_point));
  out["cost"] = best.result.best_cost;
  out["optimizer"] = best.result.optimizer;
  out["evaluations"] = best.result.evaluations;
  out["stop_reason"] = std::string(to_string(best.result.stop_reason));
  const std::vector<HistoryEntry>& history = best.result.history;
  py::array_t<std::int64_t> evaluation(static_cast<py::ssize_t>(history.size()));
  py::array_t<double> best_cost(static_cast<py::ssize_t>(history.size()));
  py::array_t<double> points({static_cast<py::ssize_t>(history.size()), static_cast<py::ssize_t>(kParameterCount)});
  for (std::size_t i = 0; i < history.size(); ++i) {
    evaluation.mutable_at(i) = history[i].evaluation;
    best_cost.mutable_at(i) = history[i].best_cost;
    for (std::size_t j = 0; j < kParameterCount; ++j) points.mutable_at(i, j) = history[i].point[j];
  }
  py::dict h;
  h["evaluation"] = evaluation;
  h["best_cost"] = best_cost;
  h["point"] = points;
  out["history"] = h;
  const std::vector<GenerationStats>& generations = best.result.generations;
  py::array_t<std::int64_t> gen_evaluations(static_cast<py::ssize_t>(generations.size()));
  py::array_t<double> gen_best(static_cast<py::ssize_t>(generations.size()));
  py::array_t<double> gen_median(static_cast<py::ssize_t>(generations.size()));
  for (std::size_t i = 0; i < generations.size(); ++i) {
    gen_evaluations.mutable_at(i) = generations[i].evaluations;
    gen_best.mutable_at(i) = generations[i].best;
    gen_median.mutable_at(i) = generations[i].median;
  }
  py::dict g;
  g["evaluations"] = gen_evaluations;
  g["best_cost"] = gen_best;
  g["median_cost"] = gen_median;
  out["generations"] = g;
  out["warnings"] = warnings;
  return out;
}

}  // namespace

void bind_tune(py::module_& m) { m.def("_tune", &run_tune, py::arg("arguments")); }

}  // namespace fopid::python
