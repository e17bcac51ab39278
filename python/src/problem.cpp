// fopid.Problem: the cost of candidate gains, batched, on the problem `tune` minimises
// (docs/python.md, "Problem"). The robot's costs come from the EvalSession of `fopid_tune eval`
// (tuning/eval_protocol), a plant's from the PlantTuningProblem of `tune --plant` with its
// constraints and robust objective (plant_settings.hpp): the same library calls, so every cost is
// the command's bit for bit.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "model_choice.hpp"
#include "plant_settings.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/eval_protocol.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/robust_settings.hpp"

namespace py = pybind11;

namespace fopid::python {

namespace {

// `tune --plant`'s problem with its batch cost callable without the budget and box of a search
// (the caller's optimiser chooses its own box, as `eval`'s does). evaluate_batch reads the
// problem's compiled tasks and settings only, so calls from several threads at once are safe.
class PlantCosts final : public PlantTuningProblem {
 public:
  using PlantTuningProblem::PlantTuningProblem;
  void costs(std::span<const ParameterVector> points, std::span<double> out) { evaluate_batch(points, out); }
};

// The array X as (n, 5) float64, refused otherwise with what it is.
py::array_t<double> candidate_array(const py::handle& x) {
  if (!py::isinstance<py::array>(x)) {
    throw InputError("X = " + py::cast<std::string>(py::repr(py::type::of(x))) +
                     ": expected a NumPy array of shape (n, 5) and dtype float64 (np.asarray(X, dtype=float))");
  }
  const py::array array = py::reinterpret_borrow<py::array>(x);
  if (!array.dtype().is(py::dtype::of<double>())) {
    throw InputError("X.dtype = " + py::cast<std::string>(py::str(array.dtype())) +
                     ": expected float64 (X.astype(float) converts it)");
  }
  if (array.ndim() != 2 || array.shape(1) != static_cast<py::ssize_t>(kParameterCount)) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < array.ndim(); ++d) shape += (d > 0 ? ", " : "") + std::to_string(array.shape(d));
    shape += array.ndim() == 1 ? ",)" : ")";
    throw InputError("X.shape = " + shape + ": expected (n, 5), one row (Kp, Ki, Kd, a, b) per candidate" +
                     (array.ndim() == 1 ? " (one candidate: X.reshape(1, 5))" : ""));
  }
  return py::reinterpret_borrow<py::array_t<double>>(array);
}

class PythonProblem {
 public:
  PythonProblem(const py::dict& arguments) : choice_(model_choice(arguments)) {
    const int threads = py::cast<int>(arguments["threads"]);
    const std::string bounds_text = arguments["bounds"].is_none() ? "" : py::cast<std::string>(arguments["bounds"]);
    if (choice_.plant) {
      const SisoControllerForm form = choice_.plant_options.controller.form;
      bounds_ = plant_bounds(plant_default_bounds(choice_.plant_scenarios.front().plant.transfer, form), form,
                             bounds_text, "");
      for (const std::string_view name : siso_parameter_names(form)) names_.emplace_back(name);
      plant_ = std::make_unique<PlantCosts>(choice_.plant_scenarios, choice_.plant_options, bounds_, 0,
                                            resolve_thread_count(threads, "threads"), plant_constraints_of(arguments),
                                            plant_robust_of(arguments, choice_.plant_scenarios.front()));
      return;
    }
    refuse_plant_settings(arguments);
    bounds_ = paper_bounds();
    if (!bounds_text.empty()) bounds_.apply_overrides(bounds_text, "bounds");
    for (const std::string_view name : kParameterNames) names_.emplace_back(name);
    if (choice_.uncertainty) {
      RobustSettings robust;
      robust.uncertainty = *choice_.uncertainty;
      robust.samples = py::cast<std::int64_t>(arguments["samples"]);
      robust.risk = parse_risk(py::cast<std::string>(arguments["risk"]), "risk");
      robust.validate();
      session_ = std::make_unique<EvalSession>(choice_.scenarios, choice_.options, threads, robust,
                                               py::cast<std::uint64_t>(arguments["seed"]));
    } else {
      session_ = std::make_unique<EvalSession>(choice_.scenarios, choice_.options, threads);
    }
  }

  // Costs of the rows of X, read in place (any strides), computed without the GIL.
  py::array_t<double> evaluate(const py::handle& x) const {
    const py::array_t<double> array = candidate_array(x);
    const auto rows = array.unchecked<2>();
    const std::size_t n = static_cast<std::size_t>(rows.shape(0));
    std::vector<ParameterVector> points(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < kParameterCount; ++j) points[i][j] = rows(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j));
      check_row(points[i], i);
    }
    py::array_t<double> out(static_cast<py::ssize_t>(n));
    double* costs = out.mutable_data();
    {
      py::gil_scoped_release released;
      if (plant_) {
        plant_->costs(points, std::span<double>(costs, n));
      } else {
        std::vector<Gains> gains(n);
        for (std::size_t i = 0; i < n; ++i) gains[i] = Gains::from_vector(points[i]);
        const std::vector<CandidateCost> answers = session_->evaluate(gains);
        for (std::size_t i = 0; i < n; ++i) costs[i] = answers[i].cost;
      }
    }
    return out;
  }

  py::list bounds() const {
    py::list out;
    for (std::size_t i = 0; i < kParameterCount; ++i) out.append(py::make_tuple(bounds_.lower[i], bounds_.upper[i]));
    return out;
  }
  py::tuple get_bounds() const {
    std::vector<double> lower(bounds_.lower.begin(), bounds_.lower.end());
    std::vector<double> upper(bounds_.upper.begin(), bounds_.upper.end());
    return py::make_tuple(py::array_t<double>(lower.size(), lower.data()), py::array_t<double>(upper.size(), upper.data()));
  }
  const std::vector<std::string>& names() const { return names_; }
  bool is_plant() const { return choice_.plant; }
  py::list scenario_ids() const {
    py::list out;
    if (choice_.plant) {
      for (const SisoScenario& s : choice_.plant_scenarios) out.append(std::string(to_string(s.task)));
    } else {
      for (const Scenario& s : choice_.scenarios) out.append(s.id);
    }
    return out;
  }

 private:
  // The rule of `eval` (check_simulation_gains) for the robot, the form's rule for a plant.
  void check_row(const ParameterVector& p, std::size_t row) const {
    const std::string where = "X[" + std::to_string(row) + "]";
    if (!plant_) {
      check_simulation_gains(Gains::from_vector(p), where + ":");
      return;
    }
    for (std::size_t j = 0; j < kParameterCount; ++j) {
      const std::string broken = siso_parameter_rule_error(choice_.plant_options.controller.form, j, p[j]);
      if (!broken.empty()) throw InputError(where + ": " + names_[j] + " = " + std::to_string(p[j]) + ": " + broken);
    }
  }

  ModelChoice choice_;
  Bounds bounds_;
  std::vector<std::string> names_;
  std::unique_ptr<EvalSession> session_;
  std::unique_ptr<PlantCosts> plant_;
};

}  // namespace

void bind_problem(py::module_& m) {
  py::class_<PythonProblem>(m, "_Problem")
      .def(py::init<const py::dict&>())
      .def("evaluate", &PythonProblem::evaluate, py::arg("X"))
      .def_property_readonly("bounds", &PythonProblem::bounds)
      .def("get_bounds", &PythonProblem::get_bounds)
      .def_property_readonly("names", &PythonProblem::names)
      .def_property_readonly("is_plant", &PythonProblem::is_plant)
      .def_property_readonly("scenarios", &PythonProblem::scenario_ids);
}

}  // namespace fopid::python
