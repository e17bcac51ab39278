// The CT-FOPID controller against a hand-written discrete PID computed-torque law (docs/model.md §2).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "fopid/control/controller.hpp"

namespace fopid {
namespace {

// τ = (SᵀB)⁻¹ (Sᵀ M(q) acc + Sᵀ Vm(q, q') q'), from the paper's matrices.
Eigen::Vector2d computed_torque(const Robot& rb, const RobotState& s, const Eigen::Vector3d& acc) {
  const double m = rb.mass_kg, d = rb.cg_offset_m, I = rb.inertia_kg_m2, L = rb.half_axle_m,
               r = rb.wheel_radius_m;
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  Eigen::Matrix3d M;
  M << m, 0, m * d * sn, 0, m, -m * d * c, m * d * sn, -m * d * c, I;
  Eigen::Matrix3d Vm;
  Vm << 0, 0, m * d * s.omega * c, 0, 0, m * d * s.omega * sn, 0, 0, 0;
  Eigen::Matrix<double, 3, 2> B;
  B << c, c, sn, sn, L, -L;
  B /= r;
  Eigen::Matrix<double, 3, 2> S;
  S << c, 0, sn, 0, 0, 1;
  const Eigen::Vector3d qdot(s.v * c, s.v * sn, s.omega);
  const Eigen::Matrix2d StB = S.transpose() * B;
  return StB.inverse() * (S.transpose() * M * acc + S.transpose() * Vm * qdot);
}

TEST(Controller, IntegerOrdersEqualTheDiscretePid) {
  const Robot robot;
  const double T0 = 0.1;
  const Gains gains{5.0, 0.7, 2.5, 1.0, 1.0};
  const std::size_t n = 300;
  FopidController controller(robot, gains, T0, FractionalSettings{}, n);
  Eigen::Vector3d integral = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T0;
    const Eigen::Vector3d e(0.1 * std::cos(0.7 * t), -0.05 * std::sin(0.3 * t) + 0.02, 0.3 * std::exp(-0.1 * t));
    const RobotState state{1.0 + 0.1 * t, 0.5, 0.2 + 0.05 * t, 0.1 + 0.01 * std::sin(t), 0.05 * std::cos(t)};
    const Eigen::Vector3d ddq(-0.01 * std::sin(t), 0.02 * std::cos(t), 0.001);
    integral += T0 * e;
    const Eigen::Vector3d u = gains.Kp * e + gains.Ki * integral + gains.Kd * (e - previous) / T0;
    previous = e;
    const Eigen::Vector2d expected = computed_torque(robot, state, ddq + u);
    const WheelTorques tau = controller.step({e[0], e[1], e[2]}, state, std::cos(state.theta),
                                             std::sin(state.theta), {ddq[0], ddq[1], ddq[2]});
    EXPECT_NEAR(tau.right, expected[0], 1e-12 * (1.0 + std::abs(expected[0]))) << k;
    EXPECT_NEAR(tau.left, expected[1], 1e-12 * (1.0 + std::abs(expected[1]))) << k;
    EXPECT_NEAR(controller.last_control()[0], u[0], 1e-12 * (1.0 + std::abs(u[0])));
  }
}

TEST(Controller, FractionalOrdersUseTheGrunwaldLetnikovSums) {
  // The fused kernel equals Kp e + Ki I^a e + Kd D^b e computed with separate operators.
  const Robot robot;
  const double T0 = 0.1;
  const Gains gains{5.7632, 0.005596, 3.296, 0.893, 0.394};
  const std::size_t n = 400;
  FopidController controller(robot, gains, T0, FractionalSettings{}, n);
  FractionalOperator integral(-gains.a, T0, FractionalSettings{}, n);
  FractionalOperator derivative(gains.b, T0, FractionalSettings{}, n);
  for (std::size_t k = 0; k < n; ++k) {
    const double e = std::sin(0.05 * static_cast<double>(k)) + 0.1;
    const double expected = gains.Kp * e + gains.Ki * integral.step(e) + gains.Kd * derivative.step(e);
    controller.step({e, 0.0, 0.0}, RobotState{}, 1.0, 0.0, {0.0, 0.0, 0.0});
    EXPECT_NEAR(controller.last_control()[0], expected, 1e-12 * (1.0 + std::abs(expected))) << k;
  }
}

TEST(Controller, TorqueLimitClipsEachWheel) {
  Robot robot;
  robot.tau_max_N_m = 0.05;
  FopidController controller(robot, Gains{20, 0, 0, 1, 1}, 0.1, FractionalSettings{}, 2);
  const WheelTorques tau = controller.step({1.0, 0.0, 2.0}, RobotState{}, 1.0, 0.0, {0, 0, 0});
  EXPECT_EQ(tau.right, 0.05);
  EXPECT_EQ(tau.left, -0.05);
}

TEST(Controller, ZeroErrorOnAStraightLineGivesZeroTorqueWithoutOffset) {
  Robot robot;
  robot.cg_offset_m = 0.0;
  FopidController controller(robot, Gains{5, 1, 2, 0.5, 0.5}, 0.1, FractionalSettings{}, 3);
  for (int k = 0; k < 3; ++k) {
    const WheelTorques tau = controller.step({0, 0, 0}, RobotState{0, 0, 0, 0.1, 0}, 1.0, 0.0, {0, 0, 0});
    EXPECT_EQ(tau.right, 0.0);
    EXPECT_EQ(tau.left, 0.0);
  }
}

TEST(Controller, ResetForgetsTheHistory) {
  const Robot robot;
  FopidController controller(robot, Gains{1, 1, 1, 0.7, 0.1}, 0.1, FractionalSettings{}, 5);
  const auto first = controller.step({0.1, 0.2, 0.3}, RobotState{}, 1.0, 0.0, {0, 0, 0});
  controller.step({0.4, 0.5, 0.6}, RobotState{}, 1.0, 0.0, {0, 0, 0});
  controller.reset();
  const auto again = controller.step({0.1, 0.2, 0.3}, RobotState{}, 1.0, 0.0, {0, 0, 0});
  EXPECT_EQ(first.right, again.right);
  EXPECT_EQ(first.left, again.left);
}

}  // namespace
}  // namespace fopid
