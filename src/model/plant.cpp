#include "fopid/model/plant.hpp"

#include <type_traits>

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

// A coefficient of lane l: the one value of a shared plant, or lane l's own.
inline double lane_value(double shared, std::size_t /*lane*/) { return shared; }
template <std::size_t W>
double lane_value(const double (&per_lane)[W], std::size_t lane) {
  return per_lane[lane];
}

// One RK4 step in three passes, each a vector loop over lanes (and stages): the speeds at the four
// stages, which do not depend on the heading; the sin and cos of the stages' headings and of the
// next step's start, all rotated from this step's start (one loop over stages × lanes, so that a
// lone robot vectorises too); the positions and the step's combination.
//
// `Plants` is PlantCoefficients (one plant for every lane, `disturbance` null or one pointer to the
// table of all lanes) or PlantLanes<W> (lane l's coefficients at [l], `disturbance` null or W
// pointers): lane_value() reads either, so the shared plant's coefficients are loop constants.
// Without kCrossTerms the rates leave out D·difference_per_mass and S·sum_axle_inertia, which are
// ±0 for equal wheel radii: adding ±0 to a rate changes at most the sign of a rate that is 0.
template <std::size_t W, bool kCrossTerms, class Plants>
void advance_lanes_of(const Plants& plants, StateLanes<W>& state, const double* torque_right,
                      const double* torque_left, const double* const* disturbance, double h, int n_substeps) {
  // One disturbance column for every lane, or one per lane.
  constexpr std::size_t kDisturbanceColumns = std::is_same_v<Plants, PlantCoefficients> ? 1 : W;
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
  // Disturbance sums and differences at the stages' times t_j, t_j + h/2, t_j + h/2, t_j + h of
  // the current step; 0 in a column without disturbance (adding 0.0 leaves every torque bit for
  // bit as it is), which stays 0 for the whole run.
  double dS[kStages][kDisturbanceColumns] = {}, dD[kStages][kDisturbanceColumns] = {};
  for (int j = 0; j < n_substeps; ++j) {
    if (disturbance != nullptr) {
      for (std::size_t c = 0; c < kDisturbanceColumns; ++c) {
        if (disturbance[c] == nullptr) continue;
        const double* at = disturbance[c] + 4 * j;  // [R, L] at t_j, t_j + h/2, t_j + h
        dS[0][c] = at[0] + at[1];
        dD[0][c] = at[0] - at[1];
        dS[1][c] = dS[2][c] = at[2] + at[3];
        dD[1][c] = dD[2][c] = at[2] - at[3];
        dS[3][c] = at[4] + at[5];
        dD[3][c] = at[4] - at[5];
      }
    }
#pragma GCC unroll 4
    for (std::size_t s = 0; s < kStages; ++s) {
#pragma omp simd
      for (std::size_t l = 0; l < W; ++l) {
        v[s][l] = s == 0 ? state.v[l] : state.v[l] + fraction[s] * v_dot[s - 1][l];
        omega[s][l] = s == 0 ? state.omega[l] : state.omega[l] + fraction[s] * omega_dot[s - 1][l];
        const std::size_t c = kDisturbanceColumns == 1 ? 0 : l;
        const double S = sum[l] + dS[s][c];
        const double D = difference[l] + dD[s][c];
        double force = S * lane_value(plants.sum_per_mass_radius, l);
        double moment = D * lane_value(plants.difference_axle_inertia, l);
        if constexpr (kCrossTerms) {
          force = force + D * lane_value(plants.difference_per_mass, l);
          moment = moment + S * lane_value(plants.sum_axle_inertia, l);
        }
        v_dot[s][l] = force - lane_value(plants.cg_offset, l) * omega[s][l] * omega[s][l];
        omega_dot[s][l] = moment + lane_value(plants.coupling, l) * v[s][l] * omega[s][l];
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

}  // namespace

template <std::size_t W>
void advance_plant_lanes(const PlantCoefficients& plant, StateLanes<W>& state, const double* torque_right,
                         const double* torque_left, const double* disturbance, double h, int n_substeps) {
  const double* const* tables = disturbance != nullptr ? &disturbance : nullptr;
  // Every plant of the model's robot (equal radii) has no cross terms.
  if (plant.difference_per_mass == 0.0 && plant.sum_axle_inertia == 0.0) {
    advance_lanes_of<W, false>(plant, state, torque_right, torque_left, tables, h, n_substeps);
  } else {
    advance_lanes_of<W, true>(plant, state, torque_right, torque_left, tables, h, n_substeps);
  }
}

template <std::size_t W>
void advance_plant_lanes(const PlantLanes<W>& plants, StateLanes<W>& state, const double* torque_right,
                         const double* torque_left, const double* const* disturbance, double h,
                         int n_substeps) {
  advance_lanes_of<W, true>(plants, state, torque_right, torque_left, disturbance, h, n_substeps);
}

template void advance_plant_lanes<1>(const PlantCoefficients&, StateLanes<1>&, const double*, const double*,
                                     const double*, double, int);
template void advance_plant_lanes<1>(const PlantLanes<1>&, StateLanes<1>&, const double*, const double*,
                                     const double* const*, double, int);
template void advance_plant_lanes<4>(const PlantCoefficients&, StateLanes<4>&, const double*, const double*,
                                     const double*, double, int);
template void advance_plant_lanes<4>(const PlantLanes<4>&, StateLanes<4>&, const double*, const double*,
                                     const double* const*, double, int);
template void advance_plant_lanes<8>(const PlantCoefficients&, StateLanes<8>&, const double*, const double*,
                                     const double*, double, int);
template void advance_plant_lanes<8>(const PlantLanes<8>&, StateLanes<8>&, const double*, const double*,
                                     const double* const*, double, int);

}  // namespace fopid
