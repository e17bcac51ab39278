#pragma once
// What each file of python/src binds, and the conversions they share.
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "fopid/control/gains.hpp"

namespace fopid::python {

void bind_problem(pybind11::module_& m);    // problem.cpp: Problem (evaluate, bounds, pygmo face)
void bind_tune(pybind11::module_& m);       // tune.cpp: tune, Result's fields
void bind_simulate(pybind11::module_& m);   // simulate.cpp: simulate
void bind_analyze(pybind11::module_& m);    // analyze.cpp: analyze
void bind_catalogue(pybind11::module_& m);  // catalogue.cpp: scenarios, paper_gains, read_result

// The robot's gains from a Python dict {"Kp":..,"Ki":..,"Kd":..,"a":..,"b":..}, a sequence of
// five numbers, or a string the CLI's --gains takes ("paper", "Kp=..,..", a file). `name` names
// the argument in messages. Throws InputError (ValueError).
Gains gains_from_python(const pybind11::handle& value, const std::string& name);
// {"Kp":..,...} of `gains`.
pybind11::dict gains_to_python(const Gains& gains);

// The lines of a command's printed `text` that begin with "Warning: ", without it (simulate.cpp):
// what the gains cannot do, as the terminal says it.
std::vector<std::string> warning_lines(const std::string& text);

// `message` with the library field it begins with ("StabilityConstraints::max_sensitivity")
// replaced by the argument that sets it ("max_sensitivity"), as the command names its flag
// (argument_names.cpp); other messages as they are.
std::string in_argument_names(const std::string& message);

// The whole file `path` (read_input_file's rules); raises OSError with its message when it
// cannot be read.
std::string read_file(const std::string& path, const char* expected);

}  // namespace fopid::python
