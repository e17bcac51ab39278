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
// advance_plant_lanes integrates W robots in lock-step with the same arithmetic per lane, so that
// the compiler vectorises across robots and lane l equals Plant::advance of lane l bit for bit.
// Where the lanes' plants come from is fixed at compile time by the overload: one plant and one
// disturbance table shared by every lane (PlantCoefficients: the nominal runs, whose coefficients
// stay in registers), or each lane its own (PlantLanes: the draws of an uncertainty set,
// docs/model.md §7). A lane of the nominal robot gives the same bits whichever form is used.
#include <cstddef>

#include "fopid/model/robot.hpp"

namespace fopid {

// W robot states as a structure of arrays.
template <std::size_t W>
struct StateLanes {
  double x[W], y[W], theta[W], v[W], omega[W];
};

// The coefficients of the speed rates (docs/model.md §7, robot.hpp's speed_rates(PlantRobot)) as the
// RK4 step uses them, with S = τR + τL and D = τR − τL (disturbance included):
//   v' = S·sum_per_mass_radius + D·difference_per_mass − cg_offset·ω²
//   ω' = D·difference_axle_inertia + S·sum_axle_inertia + coupling·v·ω
// For equal wheel radii the two cross terms are ±0 and change no bit of the nominal plant's rates.
struct PlantCoefficients {
  double sum_per_mass_radius = 0.0;      // 1 / (m̃ r_c), 1/(kg m)
  double difference_per_mass = 0.0;      // g / m̃, 1/(kg m); 0 for equal radii
  double cg_offset = 0.0;                // d̃, m
  double difference_axle_inertia = 0.0;  // L / (r_c Ĩ), 1/(kg m²)
  double sum_axle_inertia = 0.0;         // L g / Ĩ, 1/(kg m²); 0 for equal radii
  double coupling = 0.0;                 // m̃ d̃ / Ĩ, 1/m

  static PlantCoefficients of(const PlantRobot& robot);
};

// W plants, one per lane: coefficient c of lane l at c[l].
template <std::size_t W>
struct PlantLanes {
  double sum_per_mass_radius[W], difference_per_mass[W], cg_offset[W], difference_axle_inertia[W],
      sum_axle_inertia[W], coupling[W];

  void set(std::size_t lane, const PlantCoefficients& c) {
    sum_per_mass_radius[lane] = c.sum_per_mass_radius;
    difference_per_mass[lane] = c.difference_per_mass;
    cg_offset[lane] = c.cg_offset;
    difference_axle_inertia[lane] = c.difference_axle_inertia;
    sum_axle_inertia[lane] = c.sum_axle_inertia;
    coupling[lane] = c.coupling;
  }
};

// Advances W robots of one plant by n_substeps RK4 steps of size h (seconds) under their torques.
// `disturbance` is null (none) or 2 (2 n_substeps + 1) values as Plant::advance takes them, the
// same for every lane. Instantiated for W = 1, 4 and 8.
template <std::size_t W>
void advance_plant_lanes(const PlantCoefficients& plant, StateLanes<W>& state, const double* torque_right,
                         const double* torque_left, const double* disturbance, double h, int n_substeps);

// The same with lane l being plant l. `disturbance` is null (no lane has one) or W pointers, lane
// l's null (none) or its own table. Lane l equals Plant::advance of its own plant and disturbance
// bit for bit. Instantiated for W = 1, 4 and 8.
template <std::size_t W>
void advance_plant_lanes(const PlantLanes<W>& plants, StateLanes<W>& state, const double* torque_right,
                         const double* torque_left, const double* const* disturbance, double h,
                         int n_substeps);

class Plant {
 public:
  explicit Plant(const Robot& robot);
  // A mismatched plant (docs/model.md §7); Plant(robot) is Plant(PlantRobot::from(robot)) bit for bit.
  explicit Plant(const PlantRobot& robot);

  // Advances `state` by n_substeps RK4 steps of size h (seconds) under `torques`.
  // `disturbance` is null (none) or points to 2 (2 n_substeps + 1) values: the [right, left]
  // disturbance torques at t + i h/2 for i = 0 … 2 n_substeps, t being the sample's start.
  void advance(RobotState& state, WheelTorques torques, const double* disturbance, double h,
               int n_substeps) const;

  // The same for W robots at once (same disturbance for all); lane l of the result equals
  // advance() of lane l bit for bit. Instantiated for W = 1, 4 and 8.
  template <std::size_t W>
  void advance_lanes(StateLanes<W>& state, const double* torque_right, const double* torque_left,
                     const double* disturbance, double h, int n_substeps) const {
    advance_plant_lanes<W>(coefficients_, state, torque_right, torque_left, disturbance, h, n_substeps);
  }

 private:
  PlantCoefficients coefficients_;
};

}  // namespace fopid
