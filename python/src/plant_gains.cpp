#include "plant_gains.hpp"

#include "fopid/support/errors.hpp"

namespace py = pybind11;

namespace fopid::python {

SisoController plant_controller(const py::handle& value, const SisoControllerSpec& spec, const std::string& name) {
  if (py::isinstance<py::str>(value)) return parse_siso_controller(py::cast<std::string>(value), spec, name);
  const auto& names = siso_parameter_names(spec.form);
  std::string expected;
  for (std::size_t i = 0; i < names.size(); ++i) expected += (i > 0 ? ", " : "") + std::string(names[i]);
  SisoController controller{spec, {}};
  if (py::isinstance<py::dict>(value)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(value);
    for (const auto& [key, _] : d) {
      const std::string k = py::cast<std::string>(key);
      bool known = false;
      for (const std::string_view n : names) known = known || n == k;
      if (!known) {
        throw InputError(name + ": unknown gain \"" + k + "\" of " + std::string(to_string(spec.form)) + " (expected " +
                         expected + ")");
      }
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string n(names[i]);
      if (!d.contains(n)) throw InputError(name + ": " + n + " is missing (give " + expected + ")");
      controller.gains[i] = py::cast<double>(d[py::str(n)]);
    }
  } else {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(value);
    if (s.size() != kParameterCount) {
      throw InputError(name + ": " + std::to_string(s.size()) + " values, expected 5 (" + expected + ")");
    }
    for (std::size_t i = 0; i < kParameterCount; ++i) controller.gains[i] = py::cast<double>(s[i]);
  }
  controller.validate(name);
  return controller;
}

}  // namespace fopid::python
