#pragma once
// Where the lanes of a lock-step run get their plant, torque limit, disturbance and pose noise
// (internal to src/sim/). LaneSimulation (simulate.cpp) takes one of these types as a template
// parameter, chosen once per run, so that the nominal runs of tuning pay nothing for the draws of
// robust tuning: their plant's coefficients are loop constants of the RK4 step, their clip one
// number, and their controller reads the true error without a second copy of it.
//
// Both types have the shape LaneSimulation needs of them:
//
//   Lanes(const CompiledScenario&, const DrawnScenario* const* draws, std::size_t count);
//   static constexpr bool kPoseNoise;                  // the controller sees a noisy pose
//   const double* noise(std::size_t l, std::size_t k); // n_k = (nx, ny, nθ) of lane l (kPoseNoise)
//   double limit(std::size_t l);                       // lane l's per-wheel clip, N·m (+∞: none)
//   LoopElements loop(std::size_t l, const LoopElements& nominal);  // lane l's (docs/model.md §11)
//   bool draws_derivative_filter();                    // the lanes' draws set the filter
//   void integrate(std::size_t k, StateLanes<W>&, const double* tau_right, const double* tau_left);
//                                                      // every lane's plant over [t_k, t_k+1]
//
//  * NominalLanes<W>  every lane the scenario's robot: one Plant, the robot's limit, the
//                     scenario's disturbance, no pose noise (`draws` must be null).
//  * DrawnLanes<W>    lane l the draw draws[l] (lanes from `count` on repeat draws[0]): its plant,
//                     limit, disturbance, noise and the loop elements it draws (docs/model.md §7).
//
// A drawn lane of no spread, no noise and the nominal limit computes the nominal lane's numbers
// bit for bit: its noise is 0.0 (x + 0.0 = x), its limit the robot's (+∞ for none: clamping to ±∞
// changes nothing), its plant's coefficients the nominal ones with cross terms ±0
// (advance_plant_lanes gives a lane the same bits whether its plant is shared or its own).
#include <cassert>
#include <cstddef>
#include <limits>

#include "fopid/control/loop_elements.hpp"
#include "fopid/model/plant.hpp"
#include "fopid/sim/drawn_scenario.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid::sim {

inline constexpr double kUnlimited_N_m = std::numeric_limits<double>::infinity();

template <std::size_t W>
class NominalLanes {
 public:
  static constexpr bool kPoseNoise = false;

  NominalLanes(const CompiledScenario& compiled, [[maybe_unused]] const DrawnScenario* const* draws,
               std::size_t /*count*/)
      : compiled_(compiled),
        plant_(compiled.scenario().robot),
        limit_N_m_(compiled.scenario().robot.tau_max_N_m.value_or(kUnlimited_N_m)),
        step_s_(compiled.scenario().sample_time_s / compiled.scenario().substeps),
        substeps_(compiled.scenario().substeps) {
    assert(draws == nullptr);
  }

  double limit(std::size_t /*lane*/) const { return limit_N_m_; }
  LoopElements loop(std::size_t /*lane*/, const LoopElements& nominal) const { return nominal; }
  bool draws_derivative_filter() const { return false; }

  void integrate(std::size_t k, StateLanes<W>& state, const double* tau_right, const double* tau_left) const {
    plant_.advance_lanes<W>(state, tau_right, tau_left, compiled_.disturbance_at_sample(k), step_s_, substeps_);
  }

 private:
  const CompiledScenario& compiled_;
  const Plant plant_;
  const double limit_N_m_;
  const double step_s_;
  const int substeps_;
};

template <std::size_t W>
class DrawnLanes {
 public:
  static constexpr bool kPoseNoise = true;

  DrawnLanes(const CompiledScenario& compiled, const DrawnScenario* const* draws, std::size_t count)
      : step_s_(compiled.scenario().sample_time_s / compiled.scenario().substeps),
        substeps_(compiled.scenario().substeps) {
    assert(draws != nullptr && count >= 1 && count <= W);
    for (std::size_t l = 0; l < W; ++l) {
      const DrawnScenario* draw = draws[l < count ? l : 0];
      assert(draw != nullptr && &draw->compiled() == &compiled);
      draws_[l] = draw;
      plants_.set(l, draw->plant());
      limit_N_m_[l] = draw->tau_max_N_m().value_or(kUnlimited_N_m);
      // A lane without noise reads the same zeros at every sample: no branch in `measure`.
      const double* noise = draw->pose_noise_at_sample(0);
      noise_[l] = noise != nullptr ? noise : kNoNoise;
      noise_stride_[l] = noise != nullptr ? 3 : 0;
      disturbed_ = disturbed_ || draw->disturbance_at_sample(0) != nullptr;
    }
  }

  const double* noise(std::size_t l, std::size_t k) const { return noise_[l] + noise_stride_[l] * k; }
  double limit(std::size_t l) const { return limit_N_m_[l]; }
  LoopElements loop(std::size_t l, const LoopElements& nominal) const { return draws_[l]->loop_elements(nominal); }
  // One set's draws: all set the filter, or none.
  bool draws_derivative_filter() const { return draws_[0]->draws_derivative_filter(); }

  void integrate(std::size_t k, StateLanes<W>& state, const double* tau_right, const double* tau_left) const {
    const double* disturbance[W];
    if (disturbed_) {
      for (std::size_t l = 0; l < W; ++l) disturbance[l] = draws_[l]->disturbance_at_sample(k);
    }
    advance_plant_lanes<W>(plants_, state, tau_right, tau_left, disturbed_ ? disturbance : nullptr, step_s_,
                           substeps_);
  }

 private:
  static constexpr double kNoNoise[3] = {0.0, 0.0, 0.0};

  const double step_s_;
  const int substeps_;
  const DrawnScenario* draws_[W];  // each lane's draw
  PlantLanes<W> plants_;           // each lane's plant
  double limit_N_m_[W];            // each lane's clip, N·m (+∞: none)
  const double* noise_[W];         // each lane's n_0 (kNoNoise without noise) …
  std::size_t noise_stride_[W];    // … and n_k at noise_[l] + stride · k (0: kNoNoise)
  bool disturbed_ = false;         // some lane has a disturbance
};

}  // namespace fopid::sim
