#pragma once
// Integration of the robot over one control sample (docs/model.md §3): classic RK4 on the state
// (x, y, θ, v, ω) with a fixed step h = T0 / n_sub, the controller's torques held constant
// (zero-order hold), the disturbance evaluated at each RK4 stage's own time, and cos θ, sin θ of
// each stage's own heading.
//
// Speed without a trigonometric call per stage: the rates of v and ω do not depend on θ, and
// each stage's heading is the step's start plus δ = f·ω_stage (f = h/2, h/2, h), each step's
// start the previous one's plus its increment Δ. So sin and cos are computed once per sample, at
// its start (fopid::sin_cos_lanes), and rotated exactly by every δ and Δ
// (fopid::sin_cos_shifted_lanes; |δ| > 1/8, a yaw rate above 12.5 rad/s over h = 0.01 s, gets
// its own sin_cos instead). This is classic RK4 up to rounding: each stage sees cos and sin of
// its heading within a few ulps, where classic RK4 evaluated with std::cos has the rounding of
// the heading itself (tests/model/plant_test.cpp checks it against a plain classic RK4 with
// std::sin and std::cos, at ordinary and at very high yaw rates, and its order 4).
//
// advance_lanes integrates W robots in lock-step with the same arithmetic per lane, so that the
// compiler vectorises across robots and lane l equals advance() of lane l bit for bit.
#include <cstddef>

#include "fopid/model/robot.hpp"

namespace fopid {

// W robot states as a structure of arrays.
template <std::size_t W>
struct StateLanes {
  double x[W], y[W], theta[W], v[W], omega[W];
};

class Plant {
 public:
  explicit Plant(const Robot& robot);

  // Advances `state` by n_substeps RK4 steps of size h (seconds) under `torques`.
  // `disturbance` is null (none) or points to 2 (2 n_substeps + 1) values: the [right, left]
  // disturbance torques at t + i h/2 for i = 0 … 2 n_substeps, t being the sample's start.
  void advance(RobotState& state, WheelTorques torques, const double* disturbance, double h,
               int n_substeps) const;

  // The same for W robots at once (same disturbance for all); lane l of the result equals
  // advance() of lane l bit for bit. Instantiated for W = 1, 4 and 8.
  template <std::size_t W>
  void advance_lanes(StateLanes<W>& state, const double* torque_right, const double* torque_left,
                     const double* disturbance, double h, int n_substeps) const;

 private:
  double inverse_mass_radius_;       // 1 / (m r)
  double cg_offset_;                 // d
  double axle_over_radius_inertia_;  // L / (r I)
  double coupling_;                  // m d / I
};

}  // namespace fopid
