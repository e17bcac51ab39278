// fopid.tune: the robot's tuning job of `fopid_tune tune` (tuning/tuning.hpp's run_tune_job), its
// result file (outputs/results.hpp's tune_result_json) and Table 1 (tune_markdown), or a plant's
// search of `tune --plant` and its result file (outputs/plant_result_file.hpp), built from the
// same library calls as the command, so that the same seed gives the command's result bit for bit.
// A callback sees every generation and may stop the run; Ctrl-C (KeyboardInterrupt) stops it
// after the batch in progress, through the library's one stop channel (RunObserver::
// stop_requested): the robot's best found so far is returned, marked interrupted; a plant's
// search raises KeyboardInterrupt, as `tune --plant` writes nothing then.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "model_choice.hpp"
#include "plant_settings.hpp"
#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/outputs/plant_result_file.hpp"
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

  bool stop_requested() override { return stop_ || signalled(); }

  // Whether Ctrl-C (or a signal handler's exception) came, checked now: what stops the held-out
  // validation, which a callback's stop of the search does not cut short.
  bool signalled() {
    if (keyboard_interrupt_ || error_) return true;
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
    return keyboard_interrupt_ || error_.has_value();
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

// NAME, "NAME,NAME" or a list of names; "all" gives `all` (tune's classic optimisers for the
// robot, every optimiser for a plant, as the command's --optimizer all), "every" every optimiser.
std::vector<std::string> optimizer_names_of(const py::handle& value, const std::vector<std::string>& all) {
  std::string text;
  if (py::isinstance<py::str>(value)) {
    text = py::cast<std::string>(value);
  } else {
    for (const py::handle item : value) text += (text.empty() ? "" : ",") + py::cast<std::string>(item);
  }
  if (text == "all") return all;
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

// The fields every Result has, from the run that is the result: its gains (named by `names`),
// cost, history and per-generation statistics.
void add_run(py::dict& out, const RunResult& run, std::span<const std::string_view> names) {
  py::dict gains;
  for (std::size_t i = 0; i < kParameterCount; ++i) gains[py::str(std::string(names[i]))] = run.best_point[i];
  out["gains"] = gains;
  out["cost"] = run.best_cost;
  out["optimizer"] = run.optimizer;
  out["evaluations"] = run.evaluations;
  out["stop_reason"] = std::string(to_string(run.stop_reason));
  const std::vector<HistoryEntry>& history = run.history;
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
  const std::vector<GenerationStats>& generations = run.generations;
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
}

void raise_keyboard_interrupt() {
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

// tune --plant (tuner/tune_plant.cpp) from the same library calls: the box of plant_bounds, every
// optimiser of the list on the whole budget from the same seed (the first best optimum the
// result), the held-out draws of a robust objective, and the result file of plant_result_file.
// Ctrl-C raises KeyboardInterrupt (the command writes nothing then); a callback's stop keeps the
// runs so far, each with its stop reason.
py::dict run_tune_plant(const py::dict& arguments, const ModelChoice& choice) {
  const std::vector<SisoScenario>& scenarios = choice.plant_scenarios;
  const SisoOptions& options = choice.plant_options;
  const SisoControllerForm form = options.controller.form;
  const Bounds bounds = plant_bounds(plant_default_bounds(scenarios.front().plant.transfer, form), form,
                                     optional_text(arguments, "bounds"), optional_text(arguments, "fix"));
  RunOptions run;
  run.budget = py::cast<std::int64_t>(arguments["budget"]);
  run.seed = py::cast<std::uint64_t>(arguments["seed"]);
  run.population = py::cast<int>(arguments["population"]);
  if (!arguments["initial"].is_none()) {
    run.initial = parse_siso_controller(py::cast<std::string>(arguments["initial"]), options.controller, "initial").gains;
  }
  run.validate();
  std::vector<std::unique_ptr<Optimizer>> optimizers;
  for (const std::string& name : optimizer_names_of(arguments["optimizer"], optimizer_names())) {
    optimizers.push_back(make_optimizer(name, "optimizer"));
  }
  const int threads = resolve_thread_count(py::cast<int>(arguments["threads"]), "threads");
  const PlantConstraints constraints = plant_constraints_of(arguments);
  PlantTuningProblem problem(scenarios, options, bounds, run.budget, threads, constraints,
                             plant_robust_of(arguments, scenarios.front()));

  PythonObserver observer(arguments["callback"]);
  std::vector<RunResult> results;
  std::optional<PlantValidation> validation;
  {
    py::gil_scoped_release released;
    for (const std::unique_ptr<Optimizer>& optimizer : optimizers) {
      problem.reset(run.budget);
      results.push_back(optimizer->run(problem, run, &observer));
      if (observer.stop_requested()) break;  // the callback's stop or Ctrl-C: no further optimiser
    }
  }
  observer.raise_pending();
  if (observer.keyboard_interrupt()) raise_keyboard_interrupt();
  std::size_t best_run = 0;
  for (std::size_t i = 1; i < results.size(); ++i) {
    if (results[i].best_cost < results[best_run].best_cost) best_run = i;
  }
  const RunResult& result = results[best_run];
  if (result.evaluations == 0) throw InputError("budget: the run stopped before any evaluation");
  if (problem.robust()) {
    {
      py::gil_scoped_release released;
      validation = problem.validate(result.best_point,
                                    [&](std::size_t, std::size_t) { return !observer.signalled(); });
    }
    observer.raise_pending();
    if (observer.keyboard_interrupt()) raise_keyboard_interrupt();
  }
  const std::optional<PlantParetoProblem> pareto;
  const std::optional<TrackingEffortObjectives> objectives;
  const std::optional<FrequencySpecs> specs;
  const PlantResultFile file =
      plant_result_file({problem, scenarios, options, bounds, constraints, run, threads, results, best_run, pareto,
                         objectives, specs, validation},
                        py::cast<std::string>(arguments["command"]));
  py::dict out;
  out["json"] = file.json.dump(2) + "\n";
  out["table1"] = file.tables;
  out["interrupted"] = result.stop_reason == StopReason::interrupted;
  out["keyboard_interrupt"] = false;
  add_run(out, result, siso_parameter_names(form));
  // What the gains cannot do, as the command prints it: every warning line of the tables.
  out["warnings"] = warning_lines(file.tables);
  out["feasible"] = file.json["feasible"].get<bool>();
  out["bounds_hit"] = file.json["bounds_hit"].get<std::vector<std::string>>();
  return out;
}

py::dict run_tune(const py::dict& arguments) {
  const ModelChoice choice = model_choice(arguments);
  if (choice.plant) return run_tune_plant(arguments, choice);
  refuse_plant_settings(arguments);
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
      parse_gains(arguments["initial"].is_none() ? std::string("initial") : py::cast<std::string>(arguments["initial"]),
                  "initial", paper_gains_names()).to_vector());
  job.optimizers = optimizer_names_of(arguments["optimizer"], classic_optimizer_names());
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
    if (observer.keyboard_interrupt()) raise_keyboard_interrupt();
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
  add_run(out, best.result, kParameterNames);
  out["warnings"] = warnings;
  return out;
}

}  // namespace

void bind_tune(py::module_& m) { m.def("_tune", &run_tune, py::arg("arguments")); }

}  // namespace fopid::python
