#pragma once
// The drive's torque split, shared by every control law (docs/model.md §2 step 4 and §9 step 4):
// a forward force F and a yaw moment N about the axle become the wheel torques
//   τR = (r/2)(F + N/L),   τL = (r/2)(F − N/L),
// the inverse of the plant's inputs (τR + τL)/r and L (τR − τL)/r (docs/model.md §1), then each is
// clipped to ±tau_max if the robot has one. Inline so that the lock-step simulator vectorises the
// laws that call it across candidates.
#include <algorithm>

#include "fopid/model/robot.hpp"

namespace fopid {

// F in N, N in N·m → torques in N·m.
inline WheelTorques wheel_torques(const Robot& robot, double force_N, double moment_N_m) {
  const double half_radius = 0.5 * robot.wheel_radius_m;
  WheelTorques tau{half_radius * (force_N + moment_N_m / robot.half_axle_m),
                   half_radius * (force_N - moment_N_m / robot.half_axle_m)};
  if (robot.tau_max_N_m) {
    const double limit = *robot.tau_max_N_m;
    tau.right = std::clamp(tau.right, -limit, limit);
    tau.left = std::clamp(tau.left, -limit, limit);
  }
  return tau;
}

}  // namespace fopid
