#pragma once
// One draw of an uncertainty set (model/draw.hpp) prepared for the simulator on one compiled
// scenario: what every candidate's run on this (draw, scenario) shares, made once and read by
// every lane that runs it (docs/model.md §7).
//
// - the plant's coefficients (the mismatched robot) and its torque limit;
// - the disturbance at every RK4 stage time: the scenario's own (CompiledScenario's table, shared,
//   not copied) when the draw adds none, otherwise the scenario's plus the draw's extra sinusoid,
//   added after the clip like the scenario's own;
// - the pose noise n_k of every sample, filled once (PoseNoise::fill);
// - the loop elements the draw sets (docs/model.md §11), over the run's own (loop_elements).
// A DrawnScenario refers to its CompiledScenario, which must outlive it. Immutable after
// construction: any number of threads may read one at once.
#include <cstddef>
#include <optional>
#include <vector>

#include "fopid/control/loop_elements.hpp"
#include "fopid/model/draw.hpp"
#include "fopid/model/plant.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

class DrawnScenario {
 public:
  DrawnScenario(const CompiledScenario& compiled, const ScenarioDraw& draw);

  const CompiledScenario& compiled() const { return *compiled_; }
  const ScenarioDraw& draw() const { return draw_; }
  const PlantCoefficients& plant() const { return plant_; }
  // The per-wheel limit of the actuators (N·m); none: unlimited.
  const std::optional<double>& tau_max_N_m() const { return draw_.plant.tau_max_N_m; }
  // Null (no disturbance at all) or the layout Plant::advance takes, for sample k.
  const double* disturbance_at_sample(std::size_t k) const;
  // Null (no noise) or n_k = (nx, ny, nθ) of sample k.
  const double* pose_noise_at_sample(std::size_t k) const;
  // The run's loop elements `nominal` with those the draw sets in their place.
  LoopElements loop_elements(const LoopElements& nominal) const;
  // The draw sets the derivative filter (then a run keeps the derivative term apart, even for a
  // draw of τf = 0, so that every draw of the set is run alike).
  bool draws_derivative_filter() const { return draw_.derivative_filter_s.has_value(); }

 private:
  const CompiledScenario* compiled_;
  ScenarioDraw draw_;
  PlantCoefficients plant_;
  std::vector<double> disturbances_;  // empty: the compiled scenario's own
  std::vector<double> pose_noise_;    // 3 per sample, or empty
};

}  // namespace fopid
