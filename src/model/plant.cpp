#include "fopid/model/plant.hpp"

#include "fopid/support/sincos.hpp"

namespace fopid {

Plant::Plant(const Robot& robot)
    : inverse_mass_radius_(1.0 / (robot.mass_kg * robot.wheel_radius_m)),
      cg_offset_(robot.cg_offset_m),
      axle_over_radius_inertia_(robot.half_axle_m / (robot.wheel_radius_m * robot.inertia_kg_m2)),
      coupling_(robot.mass_kg * robot.cg_offset_m / robot.inertia_kg_m2) {}

void Plant::advance(RobotState& state, WheelTorques torques, const double* disturbance, double h,
                    int n_substeps) const {
  StateLanes<1> lane{{state.x}, {state.y}, {state.theta}, {state.v}, {state.omega}};
  advance_lanes<1>(lane, &torques.right, &torques.left, disturbance, h, n_substeps);
  state = {lane.x[0], lane.y[0], lane.theta[0], lane.v[0], lane.omega[0]};
}

namespace {

// One RK4 stage of W robots: where it is evaluated and its rates. x, y and θ never feed back
// into the rates, so only their rates are kept; the stage's heading enters through cos and sin.
template <std::size_t W>
struct Stage {
  double v[W], omega[W], cos[W], sin[W];             // the stage's state
  double x_dot[W], y_dot[W], v_dot[W], omega_dot[W];  // its rates (θ' is omega)
};

}  // namespace

template <std::size_t W>
void Plant::advance_lanes(StateLanes<W>& state, const double* torque_right, const double* torque_left,
                          const double* disturbance, double h, int n_substeps) const {
  Stage<W> k1, k2, k3, k4;
  double sum[W], difference[W], delta[W];
  for (std::size_t l = 0; l < W; ++l) {
    sum[l] = torque_right[l] + torque_left[l];
    difference[l] = torque_right[l] - torque_left[l];
  }
  // The rates at stage k with wheel-torque sum and difference (S + dS, D + dD) for every lane.
  const auto rates = [this, &sum, &difference](Stage<W>& k, double dS, double dD) {
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      k.x_dot[l] = k.v[l] * k.cos[l];
      k.y_dot[l] = k.v[l] * k.sin[l];
      k.v_dot[l] = (sum[l] + dS) * inverse_mass_radius_ - cg_offset_ * k.omega[l] * k.omega[l];
      k.omega_dot[l] = (difference[l] + dD) * axle_over_radius_inertia_ + coupling_ * k.v[l] * k.omega[l];
    }
  };
  // Stage `next` at z + f·k (speeds), its heading θ + f·ω_k rotated from stage 1's.
  const auto advance_stage = [&state, &k1, &delta](const Stage<W>& k, double f, Stage<W>& next) {
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      next.v[l] = state.v[l] + f * k.v_dot[l];
      next.omega[l] = state.omega[l] + f * k.omega_dot[l];
      delta[l] = f * k.omega[l];
    }
    sin_cos_shifted_lanes<W>(k1.sin, k1.cos, state.theta, delta, next.sin, next.cos);
  };

  const double half = 0.5 * h;
  const double sixth = h / 6.0;
  for (int j = 0; j < n_substeps; ++j) {
    // Disturbance sums and differences at t_j, t_j + h/2 and t_j + h (0 without disturbance:
    // adding 0.0 leaves every torque bit for bit as it is).
    double S0 = 0.0, D0 = 0.0, Sm = 0.0, Dm = 0.0, S1 = 0.0, D1 = 0.0;
    if (disturbance != nullptr) {
      const double* at = disturbance + 4 * j;  // [R, L] at t_j, t_j + h/2, t_j + h
      S0 = at[0] + at[1];
      D0 = at[0] - at[1];
      Sm = at[2] + at[3];
      Dm = at[2] - at[3];
      S1 = at[4] + at[5];
      D1 = at[4] - at[5];
    }
    for (std::size_t l = 0; l < W; ++l) {
      k1.v[l] = state.v[l];
      k1.omega[l] = state.omega[l];
    }
    if (j == 0) sin_cos_lanes<W>(state.theta, k1.sin, k1.cos);
    rates(k1, S0, D0);
    advance_stage(k1, half, k2);
    rates(k2, Sm, Dm);
    advance_stage(k2, half, k3);
    rates(k3, Sm, Dm);
    advance_stage(k3, h, k4);
    rates(k4, S1, D1);
    double theta_start[W];
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      state.x[l] += sixth * (k1.x_dot[l] + 2.0 * (k2.x_dot[l] + k3.x_dot[l]) + k4.x_dot[l]);
      state.y[l] += sixth * (k1.y_dot[l] + 2.0 * (k2.y_dot[l] + k3.y_dot[l]) + k4.y_dot[l]);
      theta_start[l] = state.theta[l];
      delta[l] = sixth * (k1.omega[l] + 2.0 * (k2.omega[l] + k3.omega[l]) + k4.omega[l]);
      state.theta[l] += delta[l];
      state.v[l] += sixth * (k1.v_dot[l] + 2.0 * (k2.v_dot[l] + k3.v_dot[l]) + k4.v_dot[l]);
      state.omega[l] +=
          sixth * (k1.omega_dot[l] + 2.0 * (k2.omega_dot[l] + k3.omega_dot[l]) + k4.omega_dot[l]);
    }
    // The next step starts at θ + Δ: its sin and cos rotated from this step's.
    if (j + 1 < n_substeps) {
      double next_sin[W], next_cos[W];
      sin_cos_shifted_lanes<W>(k1.sin, k1.cos, theta_start, delta, next_sin, next_cos);
      for (std::size_t l = 0; l < W; ++l) {
        k1.sin[l] = next_sin[l];
        k1.cos[l] = next_cos[l];
      }
    }
  }
}

template void Plant::advance_lanes<1>(StateLanes<1>&, const double*, const double*, const double*, double,
                                      int) const;
template void Plant::advance_lanes<4>(StateLanes<4>&, const double*, const double*, const double*, double,
                                      int) const;
template void Plant::advance_lanes<8>(StateLanes<8>&, const double*, const double*, const double*, double,
                                      int) const;

}  // namespace fopid
