#include "fopid/model/plant.hpp"

#include "fopid/support/sincos.hpp"

namespace fopid {

PlantCoefficients PlantCoefficients::of(const PlantRobot& robot) {
  const double r = robot.common_radius_m();  // exactly r̃R for equal radii
  const double g = robot.differential_inverse_radius_per_m();  // exactly 0 then
  return {1.0 / (robot.mass_kg * r),
          g / robot.mass_kg,
          robot.cg_offset_m,
          robot.half_axle_m / (r * robot.inertia_kg_m2),
          robot.half_axle_m * g / robot.inertia_kg_m2,
          robot.mass_kg * robot.cg_offset_m / robot.inertia_kg_m2};
}

Plant::Plant(const Robot& robot) : Plant(PlantRobot::from(robot)) {}

Plant::Plant(const PlantRobot& robot) : coefficients_(PlantCoefficients::of(robot)) {}

void Plant::advance(RobotState& state, WheelTorques torques, const double* disturbance, double h,
                    int n_substeps) const {
  StateLanes<1> lane{{state.x}, {state.y}, {state.theta}, {state.v}, {state.omega}};
  advance_lanes<1>(lane, &torques.right, &torques.left, disturbance, h, n_substeps);
  state = {lane.x[0], lane.y[0], lane.theta[0], lane.v[0], lane.omega[0]};
}

namespace {

constexpr std::size_t kStages = 4;

}  // namespace

template <std::size_t W>
void Plant::advance_lanes(StateLanes<W>& state, const double* torque_right, const double* torque_left,
                          const double* disturbance, double h, int n_substeps) const {
  PlantLanes<W> plants;
  const double* disturbances[W];
  for (std::size_t l = 0; l < W; ++l) {
    plants.set(l, coefficients_);
    disturbances[l] = disturbance;
  }
  advance_plant_lanes<W>(plants, state, torque_right, torque_left,
                         disturbance != nullptr ? disturbances : nullptr, h, n_substeps);
}

// One RK4 step in three passes, each a vector loop over lanes (and stages): the speeds at the four
// stages, which do not depend on the heading; the sin and cos of the stages' headings and of the
// next step's start, all rotated from this step's start (one loop over stages × lanes, so that a
// lone robot vectorises too); the positions and the step's combination.
template <std::size_t W>
void advance_plant_lanes(const PlantLanes<W>& plants, StateLanes<W>& state, const double* torque_right,
                         const double* torque_left, const double* const* disturbance, double h,
                         int n_substeps) {
  double sum[W], difference[W];
  for (std::size_t l = 0; l < W; ++l) {
    sum[l] = torque_right[l] + torque_left[l];
    difference[l] = torque_right[l] - torque_left[l];
  }
  const double half = 0.5 * h;
  const double sixth = h / 6.0;
  const double fraction[kStages] = {0.0, half, half, h};  // stage s is at t_j + fraction[s]
  // Stage s of lane l: speeds and their rates.
  double v[kStages][W], omega[kStages][W], v_dot[kStages][W], omega_dot[kStages][W];
  // Rotation r of lane l, from the step's start: r = 0, 1, 2 to stages 2, 3, 4, r = 3 to the
  // next step's start.
  double from_sin[kStages][W], from_cos[kStages][W], from_theta[kStages][W], delta[kStages][W];
  double to_sin[kStages][W], to_cos[kStages][W];
  double start_sin[W], start_cos[W];
  sin_cos_lanes<W>(state.theta, start_sin, start_cos);
  for (int j = 0; j < n_substeps; ++j) {
    // Disturbance sums and differences at the stages' times t_j, t_j + h/2, t_j + h/2, t_j + h
    // (0 without disturbance: adding 0.0 leaves every torque bit for bit as it is).
    double dS[kStages][W] = {}, dD[kStages][W] = {};
    if (disturbance != nullptr) {
      for (std::size_t l = 0; l < W; ++l) {
        if (disturbance[l] == nullptr) continue;
        const double* at = disturbance[l] + 4 * j;  // [R, L] at t_j, t_j + h/2, t_j + h
        dS[0][l] = at[0] + at[1];
        dD[0][l] = at[0] - at[1];
        dS[1][l] = dS[2][l] = at[2] + at[3];
        dD[1][l] = dD[2][l] = at[2] - at[3];
        dS[3][l] = at[4] + at[5];
        dD[3][l] = at[4] - at[5];
      }
    }
#pragma GCC unroll 4
    for (std::size_t s = 0; s < kStages; ++s) {
#pragma omp simd
      for (std::size_t l = 0; l < W; ++l) {
        v[s][l] = s == 0 ? state.v[l] : state.v[l] + fraction[s] * v_dot[s - 1][l];
        omega[s][l] = s == 0 ? state.omega[l] : state.omega[l] + fraction[s] * omega_dot[s - 1][l];
        const double S = sum[l] + dS[s][l];
        const double D = difference[l] + dD[s][l];
        v_dot[s][l] = S * plants.sum_per_mass_radius[l] + D * plants.difference_per_mass[l] -
                      plants.cg_offset[l] * omega[s][l] * omega[s][l];
        omega_dot[s][l] = D * plants.difference_axle_inertia[l] + S * plants.sum_axle_inertia[l] +
                          plants.coupling[l] * v[s][l] * omega[s][l];
      }
    }
#pragma GCC unroll 4
    for (std::size_t r = 0; r < kStages; ++r) {
#pragma omp simd
      for (std::size_t l = 0; l < W; ++l) {
        from_sin[r][l] = start_sin[l];
        from_cos[r][l] = start_cos[l];
        from_theta[r][l] = state.theta[l];
        // Stage r + 1 is at θ + f ω of stage r; the next step at θ + Δ, Δ = h/6 (ω1 + 2ω2 + 2ω3 + ω4).
        delta[r][l] = r + 1 < kStages
                          ? fraction[r + 1] * omega[r][l]
                          : sixth * (omega[0][l] + 2.0 * (omega[1][l] + omega[2][l]) + omega[3][l]);
      }
    }
    sin_cos_shifted_lanes<kStages * W>(&from_sin[0][0], &from_cos[0][0], &from_theta[0][0],
                                       &delta[0][0], &to_sin[0][0], &to_cos[0][0]);
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      state.x[l] += sixth * (v[0][l] * start_cos[l] +
                             2.0 * (v[1][l] * to_cos[0][l] + v[2][l] * to_cos[1][l]) + v[3][l] * to_cos[2][l]);
      state.y[l] += sixth * (v[0][l] * start_sin[l] +
                             2.0 * (v[1][l] * to_sin[0][l] + v[2][l] * to_sin[1][l]) + v[3][l] * to_sin[2][l]);
      state.theta[l] += delta[3][l];
      state.v[l] += sixth * (v_dot[0][l] + 2.0 * (v_dot[1][l] + v_dot[2][l]) + v_dot[3][l]);
      state.omega[l] +=
          sixth * (omega_dot[0][l] + 2.0 * (omega_dot[1][l] + omega_dot[2][l]) + omega_dot[3][l]);
      start_sin[l] = to_sin[3][l];
      start_cos[l] = to_cos[3][l];
    }
  }
}

template void advance_plant_lanes<1>(const PlantLanes<1>&, StateLanes<1>&, const double*, const double*,
                                     const double* const*, double, int);
template void advance_plant_lanes<4>(const PlantLanes<4>&, StateLanes<4>&, const double*, const double*,
                                     const double* const*, double, int);
template void advance_plant_lanes<8>(const PlantLanes<8>&, StateLanes<8>&, const double*, const double*,
                                     const double* const*, double, int);
template void Plant::advance_lanes<1>(StateLanes<1>&, const double*, const double*, const double*, double,
                                      int) const;
template void Plant::advance_lanes<4>(StateLanes<4>&, const double*, const double*, const double*, double,
                                      int) const;
template void Plant::advance_lanes<8>(StateLanes<8>&, const double*, const double*, const double*, double,
                                      int) const;

}  // namespace fopid
