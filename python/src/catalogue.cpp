// What the library knows by name: the built-in scenarios, the paper's gains, and result files
// read back with the library's strict reader (outputs/result_file).
#include <string>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/input_file.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace py = pybind11;

namespace fopid::python {

namespace {

std::vector<std::string> scenario_ids() {
  std::vector<std::string> ids;
  for (const Scenario& s : resolve_scenarios("all")) ids.push_back(s.id);
  return ids;
}

// The text of a result file of `tune`, checked by the reader `report` and `plot` use: OSError if
// it cannot be read, ValueError (its one line) if it is not a result file.
std::string read_result_text(const std::string& path) {
  const std::string text = read_file(path, "result file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  result_file_from_json(j, path);
  return text;
}

}  // namespace

void bind_catalogue(py::module_& m) {
  m.def("scenarios", &scenario_ids, "The ids of the built-in scenarios, in the order of scenario='all'.");
  m.attr("paper_gains") = gains_to_python(paper_optimal_gains());
  m.attr("paper_initial_gains") = gains_to_python(paper_initial_gains());
  m.def("_read_result_text", &read_result_text, py::arg("path"));
}

}  // namespace fopid::python
