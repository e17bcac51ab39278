// The robot's reduced dynamics with a wheel-radius mismatch (docs/model.md §7):
//   m̃ (v' + d̃ ω²) = τR/r̃R + τL/r̃L,   Ĩ ω' − m̃ d̃ v ω = L (τR/r̃R − τL/r̃L).
#include <gtest/gtest.h>

#include <cmath>

#include "fopid/model/robot.hpp"

namespace fopid {
namespace {

// A plant whose wheels differ: r̃R = 32 mm, r̃L = 34 mm.
PlantRobot mismatched() {
  PlantRobot p;
  p.mass_kg = 0.7;
  p.inertia_kg_m2 = 0.3;
  p.half_axle_m = 0.105;
  p.wheel_radius_right_m = 0.032;
  p.wheel_radius_left_m = 0.034;
  p.cg_offset_m = 0.015;
  return p;
}

TEST(PlantRobot, MismatchedWheelsGiveTheHandComputedForceAndMoment) {
  const PlantRobot p = mismatched();
  const double v = 0.1, omega = 0.2;
  const SpeedRates rates = speed_rates(p, v, omega, {0.2, 0.1});
  // By hand: τR/r̃R = 0.2/0.032 = 6.25 N, τL/r̃L = 0.1/0.034 = 50/17 = 2.941176470588235 N;
  // force 9.191176470588236 N, moment 0.105 (6.25 − 2.941176470588235) = 0.347426470588235 N·m.
  const double force_N = 9.191176470588236;
  const double moment_N_m = 0.3474264705882353;
  EXPECT_NEAR(p.mass_kg * (rates.v_dot + p.cg_offset_m * omega * omega), force_N, 1e-14);
  EXPECT_NEAR(p.inertia_kg_m2 * rates.omega_dot - p.mass_kg * p.cg_offset_m * v * omega,
              moment_N_m, 1e-15);
  // v' = F/m̃ − d̃ ω² = 13.130252100840336 − 0.0006; ω' = (M + m̃ d̃ v ω)/Ĩ = (M + 0.00021)/0.3.
  EXPECT_NEAR(rates.v_dot, 13.129652100840337, 1e-13);
  EXPECT_NEAR(rates.omega_dot, 1.1587882352941177, 1e-14);
}

TEST(PlantRobot, EqualTorquesOnUnequalWheelsTurnTheRobot) {
  // The nominal model sees no moment from equal torques; the plant with r̃R < r̃L turns left:
  // M = L τ (1/r̃R − 1/r̃L) = 0.105 · 0.1 · (31.25 − 29.411764705882355) = 0.019301470588235 N·m.
  const PlantRobot p = mismatched();
  const SpeedRates rates = speed_rates(p, 0.0, 0.0, {0.1, 0.1});
  EXPECT_NEAR(p.inertia_kg_m2 * rates.omega_dot, 0.019301470588235295, 1e-15);
  // And the forward force is that of wheels of the harmonic-mean radius r_c: 2 τ / r_c.
  EXPECT_NEAR(p.common_radius_m(), 2 * 0.032 * 0.034 / 0.066, 1e-17);
  EXPECT_NEAR(p.mass_kg * rates.v_dot, 0.2 / p.common_radius_m(), 1e-14);
  Robot nominal;
  EXPECT_EQ(speed_rates(nominal, 0.0, 0.0, {0.1, 0.1}).omega_dot, 0.0);
}

TEST(PlantRobot, EqualRadiiAreTheNominalDynamicsBitForBit) {
  Robot robot;
  robot.mass_kg = 0.61;
  robot.inertia_kg_m2 = 0.41;
  robot.cg_offset_m = 0.017;
  robot.wheel_radius_m = 0.0331;
  robot.tau_max_N_m = 0.5;
  const PlantRobot plant = PlantRobot::from(robot);
  EXPECT_EQ(plant.wheel_radius_right_m, robot.wheel_radius_m);
  EXPECT_EQ(plant.wheel_radius_left_m, robot.wheel_radius_m);
  EXPECT_EQ(plant.tau_max_N_m, robot.tau_max_N_m);
  EXPECT_EQ(plant.common_radius_m(), robot.wheel_radius_m);
  EXPECT_EQ(plant.differential_inverse_radius_per_m(), 0.0);
  for (const double v : {-0.3, 0.0, 0.1, 0.7}) {
    for (const double omega : {-1.1, 0.0, 0.25}) {
      for (const WheelTorques tau : {WheelTorques{0.2, 0.1}, WheelTorques{-0.37, 0.05}, WheelTorques{0.0, 0.0}}) {
        const SpeedRates a = speed_rates(plant, v, omega, tau);
        const SpeedRates b = speed_rates(robot, v, omega, tau);
        EXPECT_EQ(a.v_dot, b.v_dot) << v << " " << omega;
        EXPECT_EQ(a.omega_dot, b.omega_dot) << v << " " << omega;
      }
    }
  }
}

TEST(PlantRobot, ZeroTorqueConservesTheKineticEnergyWithAnyWheels) {
  // The mismatch enters through the inputs only: d/dt (½ m̃ v² + ½ Ĩ ω²) = m̃ v v' + Ĩ ω ω' = 0.
  const PlantRobot p = mismatched();
  const double v = 0.4, omega = -0.9;
  const SpeedRates r = speed_rates(p, v, omega, {0.0, 0.0});
  EXPECT_NEAR(p.mass_kg * v * r.v_dot + p.inertia_kg_m2 * omega * r.omega_dot, 0.0, 1e-17);
}

}  // namespace
}  // namespace fopid
