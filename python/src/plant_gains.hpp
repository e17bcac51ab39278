#pragma once
// A plant controller's gains from Python: a dict of the form's names ({"Kp":..,"Ti":..,...} for
// fopid_series), five numbers in that order, or the CLI's --gains text ("Kp=1,Ki=0.5,...").
#include <string>

#include <pybind11/pybind11.h>

#include "fopid/control/siso_controller.hpp"

namespace fopid::python {

// Throws InputError (ValueError) naming `name` and the gain that breaks the form's rule.
SisoController plant_controller(const pybind11::handle& value, const SisoControllerSpec& spec, const std::string& name);

}  // namespace fopid::python
