#pragma once
// The references the fast simulator is checked against, written as plainly as docs/model.md states
// them and sharing none of its speed-ups: classic RK4 on (x, y, θ, v, ω) with std::sin and
// std::cos of every stage's own heading (§3), and one scalar closed loop (§2, §5) around it.
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "fopid/control/controller.hpp"
#include "fopid/model/robot.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/trajectory.hpp"
#include "fopid/sim/cost.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/support/angles.hpp"

namespace fopid::test {

using DisturbanceAt = std::function<std::array<double, 2>(double t)>;  // [right, left] N·m

// s' = f(t, s) of docs/model.md §1 under the held torques plus the disturbance at t.
inline std::array<double, 5> robot_rates(const Robot& robot, const std::array<double, 5>& s,
                                         WheelTorques torques, std::array<double, 2> disturbance) {
  const double m = robot.mass_kg, I = robot.inertia_kg_m2, d = robot.cg_offset_m, L = robot.half_axle_m,
               r = robot.wheel_radius_m;
  const double right = torques.right + disturbance[0], left = torques.left + disturbance[1];
  const double v = s[3], omega = s[4];
  return {v * std::cos(s[2]), v * std::sin(s[2]), omega, (right + left) / r / m - d * omega * omega,
          (L * (right - left) / r + m * d * v * omega) / I};
}

// n classic RK4 steps of size h from time t.
inline RobotState classic_rk4(const Robot& robot, const RobotState& start, WheelTorques torques,
                              const DisturbanceAt& disturbance, double t, double h, int n) {
  std::array<double, 5> s{start.x, start.y, start.theta, start.v, start.omega};
  const auto plus = [](const std::array<double, 5>& a, double f, const std::array<double, 5>& k) {
    std::array<double, 5> out{};
    for (std::size_t i = 0; i < 5; ++i) out[i] = a[i] + f * k[i];
    return out;
  };
  const auto at = [&](double time) { return disturbance ? disturbance(time) : std::array<double, 2>{}; };
  for (int j = 0; j < n; ++j) {
    const double tj = t + j * h;
    const auto k1 = robot_rates(robot, s, torques, at(tj));
    const auto k2 = robot_rates(robot, plus(s, h / 2, k1), torques, at(tj + h / 2));
    const auto k3 = robot_rates(robot, plus(s, h / 2, k2), torques, at(tj + h / 2));
    const auto k4 = robot_rates(robot, plus(s, h, k3), torques, at(tj + h));
    for (std::size_t i = 0; i < 5; ++i) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return {s[0], s[1], s[2], s[3], s[4]};
}

// One closed-loop run of docs/model.md §2–§5 with the plain RK4 above and the library's scalar
// FopidController: the error, the divergence rule, the controller, the torques, the plant.
inline SimResult plain_closed_loop(const Scenario& scenario, const Gains& gains, const SimOptions& options) {
  const double T0 = scenario.sample_time_s;
  const std::size_t n = scenario.sample_count();
  const double h = T0 / scenario.substeps;
  const std::vector<ReferencePoint> reference = sample_reference(scenario.reference, T0, n);
  FopidController controller(scenario.robot, gains, T0, options.fractional, n);
  CostAccumulator costs(T0, n, options.error_cap);
  SimResult result;
  RobotState state{scenario.start.x, scenario.start.y, scenario.start.theta, scenario.start_speed_m_s,
                   scenario.start_yaw_rate_rad_s};
  DisturbanceAt disturbance;
  if (scenario.disturbance.active) {
    disturbance = [&](double t) { return scenario.disturbance.at(t); };
  }
  for (std::size_t k = 0; k < n; ++k) {
    const ReferencePoint& ref = reference[k];
    const std::array<double, 3> e = {ref.q[0] - state.x, ref.q[1] - state.y,
                                     wrap_angle(ref.q[2] - state.theta)};
    const bool finite = std::isfinite(state.x) && std::isfinite(state.y) && std::isfinite(state.theta) &&
                        std::isfinite(state.v) && std::isfinite(state.omega);
    if (!finite || std::hypot(e[0], e[1]) > options.error_cap) {
      costs.charge_divergence(k);
      break;
    }
    costs.add(k, e);
    const WheelTorques tau =
        controller.step(e, state, std::cos(state.theta), std::sin(state.theta), ref.ddq);
    if (options.record_trace) {
      // The controller clips inside: its demand is not seen here, so the applied torques stand for it.
      result.trace.push_back({static_cast<double>(k) * T0, ref.q[0], ref.q[1], ref.q[2], state.x, state.y,
                              state.theta, e[0], e[1], e[2], state.v, state.omega, tau.right, tau.left,
                              tau.right, tau.left});
    }
    state = classic_rk4(scenario.robot, state, tau, disturbance, static_cast<double>(k) * T0, h,
                        scenario.substeps);
  }
  result.metrics = costs.metrics();
  result.cost = result.metrics.cost(options.criterion);
  return result;
}

}  // namespace fopid::test
