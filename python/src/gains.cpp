// Gains between Python and the library, and input files read with Python's errors.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/input_file.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace py = pybind11;

namespace fopid::python {

Gains gains_from_python(const py::handle& value, const std::string& name) {
  Gains gains;
  if (py::isinstance<py::str>(value)) {
    // The CLI's --gains text: "paper", "initial", "Kp=..,..", five values or a JSON file.
    gains = parse_gains(py::cast<std::string>(value), name, paper_gains_names());
  } else if (py::isinstance<py::dict>(value)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(value);
    for (const auto& [key, _] : d) {
      const std::string k = py::cast<std::string>(key);
      parameter_index(k, name);  // an unknown name is refused with the valid ones
    }
    for (const std::string_view key : kParameterNames) {
      if (!d.contains(std::string(key))) throw InputError(name + ": " + std::string(key) + " is missing (give Kp, Ki, Kd, a, b)");
    }
    gains = {py::cast<double>(d["Kp"]), py::cast<double>(d["Ki"]), py::cast<double>(d["Kd"]), py::cast<double>(d["a"]),
             py::cast<double>(d["b"])};
  } else {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(value);
    if (s.size() != kParameterCount) {
      throw InputError(name + ": " + std::to_string(s.size()) + " values, expected 5 (Kp, Ki, Kd, a, b)");
    }
    ParameterVector p{};
    for (std::size_t i = 0; i < kParameterCount; ++i) p[i] = py::cast<double>(s[i]);
    gains = Gains::from_vector(p);
  }
  check_simulation_gains(gains, name);
  return gains;
}

py::dict gains_to_python(const Gains& gains) {
  py::dict d;
  const ParameterVector p = gains.to_vector();
  for (std::size_t i = 0; i < kParameterCount; ++i) d[py::str(std::string(kParameterNames[i]))] = p[i];
  return d;
}

std::string read_file(const std::string& path, const char* expected) {
  try {
    return read_input_file(path, expected);
  } catch (const InputError& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

}  // namespace fopid::python
