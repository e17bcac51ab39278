// The robot's dynamics and their RK4 integration (docs/model.md §1, §3).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "fopid/model/plant.hpp"
#include "fopid/model/robot.hpp"
#include "support/classic_rk4.hpp"

namespace fopid {
namespace {

// Integrates `samples` samples of T0 = 0.1 s with constant torques and a smooth disturbance.
RobotState run_open_loop(int substeps, int samples, WheelTorques torques, bool disturbed) {
  const Robot robot;
  const Plant plant(robot);
  const double T0 = 0.1;
  const double h = T0 / substeps;
  RobotState s{0.3, -0.2, 0.4, 0.05, 0.2};
  std::vector<double> disturbance(2 * (2 * substeps + 1));
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i <= 2 * substeps; ++i) {
      const double t = k * T0 + i * 0.5 * h;
      disturbance[2 * i] = disturbed ? 0.002 * std::sin(2.0 * t) : 0.0;
      disturbance[2 * i + 1] = disturbed ? -0.001 * std::cos(3.0 * t) : 0.0;
    }
    plant.advance(s, torques, disturbance.data(), h, substeps);
  }
  return s;
}

TEST(Plant, ZeroTorqueConservesKineticEnergy) {
  const Robot robot;
  const double initial = kinetic_energy(robot, 0.05, 0.2);
  const RobotState s = run_open_loop(10, 600, {0.0, 0.0}, false);
  const double final_energy = kinetic_energy(robot, s.v, s.omega);
  // The exact flow conserves it; RK4 with h = 0.01 s over 60 s keeps it to ~1e-12 relative.
  EXPECT_NEAR(final_energy, initial, 1e-10 * initial);
  // The motion is not trivial: the heading turned and the speed changed through the d-coupling.
  EXPECT_GT(std::abs(s.theta - 0.4), 1.0);
  EXPECT_GT(std::abs(s.v - 0.05), 1e-4);
}

TEST(Plant, ConstantTorqueMatchesAnalyticStraightLine) {
  // With ω = 0 and equal torques: v' = 2τ/(m r), x = x0 + v0 t + τ t²/(m r) along the heading.
  const Robot robot;
  const Plant plant(robot);
  RobotState s{0.0, 0.0, 0.0, 0.1, 0.0};
  const double tau = 0.001;
  for (int k = 0; k < 100; ++k) plant.advance(s, {tau, tau}, nullptr, 0.01, 10);
  const double t = 10.0;
  const double accel = 2.0 * tau / (robot.mass_kg * robot.wheel_radius_m);
  EXPECT_NEAR(s.v, 0.1 + accel * t, 1e-12);
  EXPECT_NEAR(s.x, 0.1 * t + 0.5 * accel * t * t, 1e-10);
  EXPECT_DOUBLE_EQ(s.y, 0.0);
  EXPECT_DOUBLE_EQ(s.omega, 0.0);
}

TEST(Plant, Rk4IsFourthOrder) {
  const WheelTorques torques{0.004, -0.002};
  const RobotState reference = run_open_loop(256, 100, torques, true);
  std::vector<double> errors;
  for (int substeps : {1, 2, 4, 8}) {
    const RobotState s = run_open_loop(substeps, 100, torques, true);
    errors.push_back(std::hypot(s.x - reference.x, s.y - reference.y) + std::abs(s.theta - reference.theta) +
                     std::abs(s.v - reference.v) + std::abs(s.omega - reference.omega));
  }
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    EXPECT_GT(ratio, 13.0) << "halving " << i;
    EXPECT_LT(ratio, 19.0) << "halving " << i;
  }
}

// Every component of `actual` within `relative` of `expected` (relative to 1 + |expected|).
void expect_state_near(const RobotState& actual, const RobotState& expected, double relative,
                       const std::string& what) {
  const auto near = [&](double a, double e, const char* name) {
    EXPECT_NEAR(a, e, relative * (1.0 + std::abs(e))) << what << " " << name;
  };
  near(actual.x, expected.x, "x");
  near(actual.y, expected.y, "y");
  near(actual.theta, expected.theta, "theta");
  near(actual.v, expected.v, "v");
  near(actual.omega, expected.omega, "omega");
}

// Samples of T0 = 0.1 s by both integrators from `start` under `torques` (and a smooth
// disturbance), the state compared after every sample.
void compare_with_plain_rk4(const Robot& robot, RobotState start, WheelTorques torques, int samples,
                            int substeps, double relative) {
  const Plant plant(robot);
  const double T0 = 0.1, h = T0 / substeps;
  const test::DisturbanceAt disturbance = [](double t) {
    return std::array<double, 2>{0.002 * std::sin(2.0 * t), -0.001 * std::cos(3.0 * t)};
  };
  std::vector<double> table(2 * (2 * substeps + 1));
  RobotState fast = start, plain = start;
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i <= 2 * substeps; ++i) {
      const auto d = disturbance(k * T0 + i * 0.5 * h);
      table[2 * i] = d[0];
      table[2 * i + 1] = d[1];
    }
    plant.advance(fast, torques, table.data(), h, substeps);
    plain = test::classic_rk4(robot, plain, torques, disturbance, k * T0, h, substeps);
    expect_state_near(fast, plain, relative, "sample " + std::to_string(k));
  }
}

TEST(Plant, EqualsAPlainClassicRk4WithStdSinAndCos) {
  // Ordinary motion: 60 s of turning under constant torques and a disturbance.
  compare_with_plain_rk4(Robot{}, {0.3, -0.2, 0.4, 0.05, 0.2}, {0.004, -0.002}, 600, 10, 1e-12);
}

TEST(Plant, EqualsAPlainClassicRk4AtYawRatesWhereCosAndSinAsStatesFail) {
  // |ω| h = 3 > 2√2: RK4 on (cos θ, sin θ) as states multiplies their length by |R(3i)| = 1.5
  // per step, so positions jump; classic RK4 evaluates cos and sin of each stage's heading.
  // d = 0 keeps v' and ω' bounded at this spin; the torque difference keeps ω changing.
  Robot robot;
  robot.cg_offset_m = 0.0;
  compare_with_plain_rk4(robot, {0.0, 0.0, 0.0, 0.2, 300.0}, {0.01, -0.01}, 20, 10, 1e-12);
  // From 5 to 100 rad/s: the rotations (|δ| <= 1/8) and the fallback to sin_cos (|δ| > 1/8).
  compare_with_plain_rk4(robot, {0.0, 0.0, 1.0, 0.2, 5.0}, {0.05, -0.05}, 50, 10, 1e-12);
}

TEST(Plant, LanesEqualSingleRobotsBitForBit) {
  // Ordinary and very fast spins side by side, so that some lanes rotate and some take the
  // fallback in the same step, and one heading beyond sin_cos's reduction range (d = 0 keeps the
  // fast spins finite).
  Robot robot;
  robot.cg_offset_m = 0.0;
  const Plant plant(robot);
  const double omegas[8] = {0.1, -2.0, 30.0, -300.0, 0.0, 12.5, 26.0, 1e4};
  StateLanes<8> lanes{};
  double right[8], left[8];
  std::vector<RobotState> single(8);
  for (std::size_t l = 0; l < 8; ++l) {
    const double i = static_cast<double>(l);
    single[l] = {0.1 * i, -0.2, l == 5 ? 2e8 : 0.3 * i - 1.0, 0.05 + 0.01 * i, omegas[l]};
    lanes.x[l] = single[l].x;
    lanes.y[l] = single[l].y;
    lanes.theta[l] = single[l].theta;
    lanes.v[l] = single[l].v;
    lanes.omega[l] = single[l].omega;
    right[l] = 0.001 * i;
    left[l] = -0.002 * i;
  }
  std::vector<double> disturbance(2 * 21, 0.003);
  for (int k = 0; k < 5; ++k) {
    plant.advance_lanes<8>(lanes, right, left, disturbance.data(), 0.01, 10);
    for (std::size_t l = 0; l < 8; ++l) {
      plant.advance(single[l], {right[l], left[l]}, disturbance.data(), 0.01, 10);
    }
  }
  for (std::size_t l = 0; l < 8; ++l) {
    EXPECT_EQ(lanes.x[l], single[l].x) << l;
    EXPECT_EQ(lanes.y[l], single[l].y) << l;
    EXPECT_EQ(lanes.theta[l], single[l].theta) << l;
    EXPECT_EQ(lanes.v[l], single[l].v) << l;
    EXPECT_EQ(lanes.omega[l], single[l].omega) << l;
  }
}

}  // namespace
}  // namespace fopid
