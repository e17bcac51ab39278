#include "fopid/plant.hpp"

namespace fopid {

Plant::Plant(const Robot& robot)
    : inverse_mass_radius_(1.0 / (robot.mass_kg * robot.wheel_radius_m)),
      cg_offset_(robot.cg_offset_m),
      axle_over_radius_inertia_(robot.half_axle_m / (robot.wheel_radius_m * robot.inertia_kg_m2)),
      coupling_(robot.mass_kg * robot.cg_offset_m / robot.inertia_kg_m2) {}

namespace {

// The augmented state and its derivative; x and y never feed back, so they are only integrated.
struct Augmented {
  double x, y, c, s, theta, v, omega;
};

}  // namespace

void Plant::advance(RobotState& state, double cos_theta, double sin_theta, WheelTorques torques,
                    const double* disturbance, double h, int n_substeps) const {
  Augmented z{state.x, state.y, cos_theta, sin_theta, state.theta, state.v, state.omega};
  const double sum = torques.right + torques.left;
  const double difference = torques.right - torques.left;

  // Derivative at the augmented state with wheel-torque sum and difference (S, D).
  const auto rate = [this](const Augmented& a, double S, double D) {
    return Augmented{a.v * a.c,
                     a.v * a.s,
                     -a.omega * a.s,
                     a.omega * a.c,
                     a.omega,
                     S * inverse_mass_radius_ - cg_offset_ * a.omega * a.omega,
                     D * axle_over_radius_inertia_ + coupling_ * a.v * a.omega};
  };
  const auto plus = [](const Augmented& a, double f, const Augmented& k) {
    return Augmented{a.x + f * k.x, a.y + f * k.y, a.c + f * k.c, a.s + f * k.s,
                     a.theta + f * k.theta, a.v + f * k.v, a.omega + f * k.omega};
  };

  const double half = 0.5 * h;
  const double sixth = h / 6.0;
  for (int j = 0; j < n_substeps; ++j) {
    double S0 = sum, D0 = difference, Sm = sum, Dm = difference, S1 = sum, D1 = difference;
    if (disturbance != nullptr) {
      const double* at = disturbance + 4 * j;  // [R, L] at t_j, t_j + h/2, t_j + h
      S0 += at[0] + at[1];
      D0 += at[0] - at[1];
      Sm += at[2] + at[3];
      Dm += at[2] - at[3];
      S1 += at[4] + at[5];
      D1 += at[4] - at[5];
    }
    const Augmented k1 = rate(z, S0, D0);
    const Augmented k2 = rate(plus(z, half, k1), Sm, Dm);
    const Augmented k3 = rate(plus(z, half, k2), Sm, Dm);
    const Augmented k4 = rate(plus(z, h, k3), S1, D1);
    z.x += sixth * (k1.x + 2.0 * (k2.x + k3.x) + k4.x);
    z.y += sixth * (k1.y + 2.0 * (k2.y + k3.y) + k4.y);
    z.c += sixth * (k1.c + 2.0 * (k2.c + k3.c) + k4.c);
    z.s += sixth * (k1.s + 2.0 * (k2.s + k3.s) + k4.s);
    z.theta += sixth * (k1.theta + 2.0 * (k2.theta + k3.theta) + k4.theta);
    z.v += sixth * (k1.v + 2.0 * (k2.v + k3.v) + k4.v);
    z.omega += sixth * (k1.omega + 2.0 * (k2.omega + k3.omega) + k4.omega);
  }
  state = {z.x, z.y, z.theta, z.v, z.omega};
}

}  // namespace fopid
