#pragma once
// The differential-drive robot of docs/model.md §1: parameters, state and reduced dynamics.
//
//   m (v' + d ω²)  = (τR + τL) / r
//   I ω' − m d v ω = L (τR − τL) / r
//
// With zero torque the kinetic energy ½ m v² + ½ I ω² is conserved exactly.
#include <optional>

namespace fopid {

struct Robot {
  double mass_kg = 0.65;          // m, total mass
  double inertia_kg_m2 = 0.36;    // I = Ic + m d², yaw inertia about c (errata E1 in docs/errata.md)
  double half_axle_m = 0.105;     // L, half the distance between the wheels
  double wheel_radius_m = 0.033;  // r
  double cg_offset_m = 0.01;      // d, centre of mass behind c on the heading axis
  // Per-wheel torque limit: computed torques are clipped to ±tau_max before the plant; none means
  // unlimited (the paper).
  std::optional<double> tau_max_N_m;

  bool operator==(const Robot&) const = default;
};

// Pose of the axle midpoint c and its speeds.
struct RobotState {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, continuous (not wrapped)
  double v = 0.0;      // m/s, forward speed
  double omega = 0.0;  // rad/s, yaw rate
};

struct WheelTorques {
  double right = 0.0;  // N·m
  double left = 0.0;   // N·m
};

// v' and ω' for the given torques (disturbance already added).
struct SpeedRates {
  double v_dot = 0.0;
  double omega_dot = 0.0;
};
SpeedRates speed_rates(const Robot& robot, double v, double omega, WheelTorques torques);

// The robot as the plant integrates it when it differs from the model the controller uses
// (docs/model.md §7): a radius per wheel, every other field as in Robot (the half axle L stays the
// model's). Units as in Robot.
struct PlantRobot {
  double mass_kg = 0.65;                // m̃
  double inertia_kg_m2 = 0.36;          // Ĩ, about c
  double half_axle_m = 0.105;           // L
  double wheel_radius_right_m = 0.033;  // r̃R
  double wheel_radius_left_m = 0.033;   // r̃L
  double cg_offset_m = 0.01;            // d̃
  std::optional<double> tau_max_N_m;    // per-wheel clip before the disturbance; none: unlimited

  // The model's robot as a plant: both wheels of radius r, every other field copied exactly.
  static PlantRobot from(const Robot& robot);

  // The wheel-torque sum S = τR + τL and difference D = τR − τL reach the plant as
  //   τR/r̃R + τL/r̃L = S / r_c + D g,    τR/r̃R − τL/r̃L = D / r_c + S g,
  // with the common radius r_c, the harmonic mean (1/r_c = (1/r̃R + 1/r̃L)/2: exactly r̃R when the
  // radii are equal), and the differential inverse radius g = (1/r̃R − 1/r̃L)/2 (1/m; exactly 0
  // then). Written so, the mismatched plant is the nominal one bit for bit when r̃R = r̃L.
  double common_radius_m() const;
  double differential_inverse_radius_per_m() const;

  bool operator==(const PlantRobot&) const = default;
};

// v' and ω' of the mismatched plant (docs/model.md §7):
//   m̃ (v' + d̃ ω²)     = τR/r̃R + τL/r̃L              (the forward force, N)
//   Ĩ ω' − m̃ d̃ v ω    = L (τR/r̃R − τL/r̃L)          (the yaw moment, N·m)
// Bit for bit speed_rates(Robot) of the same robot when r̃R = r̃L.
SpeedRates speed_rates(const PlantRobot& robot, double v, double omega, WheelTorques torques);

double kinetic_energy(const Robot& robot, double v, double omega);

}  // namespace fopid
