// The module `fopid._fopid` (docs/python.md): the library's version, its errors as Python's, and
// the parts bound in the other files of this folder. python/fopid/__init__.py re-exports it.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_fopid, m) {
  m.doc() = "fopid-tune's engine: fractional-order PID tuning, simulation and loop analysis";
  m.attr("__version__") = std::string(fopid::version());
  // A value the user got wrong is a ValueError with the library's one-line message (the CLI's
  // words: "name = value: rule", the field named as the argument that sets it); a file that cannot be read is raised as OSError where it is read
  // (fopid::python::read_file). Broken invariants (std::logic_error) stay RuntimeError.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const fopid::InputError& e) {
      PyErr_SetString(PyExc_ValueError, fopid::python::in_argument_names(e.what()).c_str());
    }
  });
  fopid::python::bind_problem(m);
  fopid::python::bind_tune(m);
  fopid::python::bind_simulate(m);
  fopid::python::bind_analyze(m);
  fopid::python::bind_catalogue(m);
}
