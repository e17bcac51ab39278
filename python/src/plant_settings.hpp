#pragma once
// A plant's tuning settings from Python (docs/python.md, "Plants"): the constraints of
// `tune --plant --max-sensitivity/--require-stable/--min-phase-margin` and its robust objective
// (`--uncertainty --samples --risk --draw-seed --validate`), read from the keyword arguments as
// the command reads its flags (tuner/tune_plant.cpp), so that fopid.Problem(plant=...) and
// fopid.tune(plant=...) minimise the command's cost. The library checks every value (the
// command's messages; an argument is named as Python spells it: `risk = "x": ...`).
#include <optional>

#include <pybind11/pybind11.h>

#include "fopid/sim/siso_scenario.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/plant_robust.hpp"

namespace fopid::python {

// Keys max_sensitivity (None or a number), require_stable (bool), min_phase_margin (None or
// degrees). Validated by the problem that takes them (PlantConstraints::validate).
PlantConstraints plant_constraints_of(const pybind11::dict& arguments);

// None when the key uncertainty is None or "none" (then samples, risk, draw_seed and validate
// are not used: given other than their defaults, they are refused, as the command refuses them
// without --uncertainty). Keys: uncertainty ("K=0.2,T=0.2,L=0.1"), samples, risk, draw_seed (None:
// the key seed), validate (held-out draws; absent: 0), horizon and sample_time (None: the
// defaults of the drawn plant, as without --horizon and --sample-time). Throws InputError.
std::optional<PlantRobustSettings> plant_robust_of(const pybind11::dict& arguments, const SisoScenario& nominal);

// For the robot: max_sensitivity, require_stable (true), min_phase_margin or draw_seed given is
// refused (the robot's constraints are the command's, not yet the module's).
void refuse_plant_settings(const pybind11::dict& arguments);

}  // namespace fopid::python
