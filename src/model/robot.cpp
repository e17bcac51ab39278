#include "fopid/model/robot.hpp"

namespace fopid {

SpeedRates speed_rates(const Robot& robot, double v, double omega, WheelTorques torques) {
  const double m = robot.mass_kg;
  const double d = robot.cg_offset_m;
  const double r = robot.wheel_radius_m;
  return {(torques.right + torques.left) / (m * r) - d * omega * omega,
          (robot.half_axle_m * (torques.right - torques.left) / r + m * d * v * omega) /
              robot.inertia_kg_m2};
}

PlantRobot PlantRobot::from(const Robot& robot) {
  return {robot.mass_kg,        robot.inertia_kg_m2,  robot.half_axle_m, robot.wheel_radius_m,
          robot.wheel_radius_m, robot.cg_offset_m,    robot.tau_max_N_m};
}

double PlantRobot::common_radius_m() const {
  // The branch keeps r_c = r exactly for equal radii: 2 r r / (r + r) can round differently.
  if (wheel_radius_right_m == wheel_radius_left_m) return wheel_radius_right_m;
  return 2.0 * wheel_radius_right_m * wheel_radius_left_m /
         (wheel_radius_right_m + wheel_radius_left_m);
}

double PlantRobot::differential_inverse_radius_per_m() const {
  return 0.5 * (1.0 / wheel_radius_right_m - 1.0 / wheel_radius_left_m);
}

SpeedRates speed_rates(const PlantRobot& robot, double v, double omega, WheelTorques torques) {
  const double m = robot.mass_kg;
  const double d = robot.cg_offset_m;
  const double L = robot.half_axle_m;
  const double r = robot.common_radius_m();
  const double g = robot.differential_inverse_radius_per_m();
  const double sum = torques.right + torques.left;
  const double difference = torques.right - torques.left;
  // The same operations in the same order as speed_rates(Robot), plus the terms in g, which
  // are +-0 for equal radii and then change nothing.
  return {sum / (m * r) + difference * g / m - d * omega * omega,
          (L * difference / r + L * sum * g + m * d * v * omega) / robot.inertia_kg_m2};
}

double kinetic_energy(const Robot& robot, double v, double omega) {
  return 0.5 * robot.mass_kg * v * v + 0.5 * robot.inertia_kg_m2 * omega * omega;
}

}  // namespace fopid
