// The simulator on draws of an uncertainty set (docs/model.md §7): per-lane plants, torque limits,
// extra disturbances and pose noise; nominal numbers bit for bit when nothing is spread.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "fopid/control/control_structure.hpp"
#include "fopid/model/draw.hpp"
#include "fopid/model/plant.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/drawn_scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/sim_checks.hpp"

namespace fopid {
namespace {

UncertaintySet set_of(const std::string& block) {
  return uncertainty_from_json(
      nlohmann::json::parse(R"({"schema": "fopid-tune/uncertainty/1", "default": )" + block + "}"), "test set");
}

// Every parameter given, none spread, no noise, no limit: the nominal robot as a draw.
const char* const kNoSpread = R"({
  "mass_scale": {"type": "fixed", "value": 1}, "inertia_scale": {"type": "fixed", "value": 1},
  "cg_offset_scale": {"type": "fixed", "value": 1},
  "wheel_radius_right_scale": {"type": "normal", "mean": 1, "sd": 0, "low": 0.9, "high": 1.1},
  "wheel_radius_left_scale": {"type": "fixed", "value": 1},
  "pose_noise": {"x_m": 0, "y_m": 0, "theta_rad": 0}, "extra_disturbance": {"type": "none"}})";

std::vector<Gains> eight_gains() {
  std::vector<Gains> gains = {paper_optimal_gains(), paper_initial_gains()};
  for (int i = 0; i < 6; ++i) gains.push_back({2.0 + i, 0.1 * i, 1.0 + 0.5 * i, 0.3 + 0.1 * i, 0.2 + 0.05 * i});
  gains.push_back({20, 5, 9.51, 0, 0.672});  // the box's corner, nearly unstable
  return gains;
}

using testing_support::expect_same_runs;

class NoSpread : public ::testing::TestWithParam<std::tuple<FractionalMethod, ControlStructure>> {};

TEST_P(NoSpread, DrawsGiveTheNominalRunsBitForBit) {
  const UncertaintySet set = set_of(kNoSpread);
  SimOptions options;
  options.fractional.method = std::get<0>(GetParam());
  options.controller.structure = std::get<1>(GetParam());
  options.record_trace = true;
  const std::vector<Gains> gains = eight_gains();
  for (const std::string& id : paper_scenario_ids()) {
    for (const bool limited : {false, true}) {
      Scenario scenario = builtin_scenario(id);
      if (limited) scenario.robot.tau_max_N_m = 0.5;  // the set keeps the scenario's own limit
      const CompiledScenario compiled(scenario);
      std::vector<SimResult> nominal(gains.size()), drawn(gains.size());
      simulate_batch(compiled, gains, options, nominal);
      std::vector<DrawnScenario> draws;
      for (std::size_t i = 0; i < gains.size(); ++i) {
        draws.emplace_back(compiled, draw_scenario(set, scenario, {3, DrawStream::training, i}));
      }
      std::vector<const DrawnScenario*> lanes;
      for (const DrawnScenario& d : draws) lanes.push_back(&d);
      simulate_drawn_batch(compiled, gains, lanes, options, drawn);
      for (std::size_t i = 0; i < gains.size(); ++i) {
        SCOPED_TRACE(id + (limited ? " limited" : "") + " candidate " + std::to_string(i));
        expect_same_runs(drawn[i], nominal[i]);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryOperatorAndLaw, NoSpread,
                         ::testing::Combine(::testing::Values(FractionalMethod::gl, FractionalMethod::gl_short,
                                                              FractionalMethod::gl_blocked, FractionalMethod::gl_fft,
                                                              FractionalMethod::oustaloup),
                                            ::testing::Values(ControlStructure::paper, ControlStructure::offset_point)));

TEST(DrawnSimulate, EveryLaneIsItsOwnRunBitForBit) {
  // Eight lanes holding different candidates on different draws of the default set (plant,
  // noise, limit) give the numbers each run gives alone: lanes share nothing.
  const UncertaintySet set = resolve_uncertainty("default");
  SimOptions options;
  options.record_trace = true;
  const std::vector<Gains> gains = eight_gains();
  for (const std::string id : {"line_disturbed", "lemniscate"}) {
    const Scenario scenario = builtin_scenario(id);
    const CompiledScenario compiled(scenario);
    std::vector<DrawnScenario> draws;
    for (std::size_t i = 0; i < gains.size(); ++i) {
      draws.emplace_back(compiled, draw_scenario(set, scenario, {5, DrawStream::validation, 7 * i}));
    }
    std::vector<const DrawnScenario*> lanes;
    for (const DrawnScenario& d : draws) lanes.push_back(&d);
    std::vector<SimResult> together(gains.size());
    simulate_drawn_batch(compiled, gains, lanes, options, together);
    for (std::size_t i = 0; i < gains.size(); ++i) {
      SCOPED_TRACE(id + " lane " + std::to_string(i));
      expect_same_runs(together[i], simulate(compiled, gains[i], draws[i], options));
    }
    // And the draws matter: the same candidate on two draws costs differently.
    EXPECT_NE(simulate(compiled, gains[0], draws[0], options).cost,
              simulate(compiled, gains[0], draws[1], options).cost);
  }
}

TEST(DrawnSimulate, TheCostCountsTheTrueErrorNotTheMeasuredOne) {
  // On the circle, started on the reference, the computed torque tracks exactly. With pose noise
  // in x and y only and a feeble controller, the robot drifts only a little off the path, so the
  // true IAE stays far below that of the noise the controller sees (σ √(2/π) per sample and channel).
  Scenario scenario = builtin_scenario("circle");
  scenario.start = {2.0, 0.0, std::numbers::pi / 2};
  scenario.start_speed_m_s = 0.1;
  scenario.start_yaw_rate_rad_s = 0.1;
  const CompiledScenario compiled(scenario);
  const double sigma = 0.01;
  const UncertaintySet set = set_of(R"({"pose_noise": {"x_m": 0.01, "y_m": 0.01, "theta_rad": 0}})");
  const DrawnScenario draw(compiled, draw_scenario(set, scenario, {1, DrawStream::training, 0}));
  SimOptions options;
  options.record_trace = true;
  const Gains feeble{0.01, 0.0, 0.0, 0.5, 0.5};
  const SimResult r = simulate(compiled, feeble, draw, options);
  const double noise_iae = 2.0 * sigma * std::sqrt(2.0 / std::numbers::pi) * scenario.horizon_s;
  EXPECT_LT(r.cost, 0.2 * noise_iae);  // 0.087 against 1.0: the feeble feedback drifts a little
  EXPECT_GT(r.cost, 0.0);
  // The trace's errors are the true ones: q_d − q.
  for (const TraceRow& row : r.trace) {
    ASSERT_EQ(row.e_x, row.x_d - row.x);
    ASSERT_EQ(row.e_y, row.y_d - row.y);
  }
  // Without noise the same run tracks to rounding.
  EXPECT_LT(simulate(compiled, feeble, options).cost, 1e-9);
}

TEST(DrawnSimulate, HeadingNoiseEntersTheComputedTorqueLaw) {
  // θ̂ is the heading of the law: with heading noise alone and no feedback at all (Kp = Ki = Kd
  // = 0), the torques differ from the nominal ones at the first sample already.
  Scenario scenario = builtin_scenario("circle");
  const CompiledScenario compiled(scenario);
  const UncertaintySet set = set_of(R"({"pose_noise": {"x_m": 0, "y_m": 0, "theta_rad": 0.05}})");
  const DrawnScenario draw(compiled, draw_scenario(set, scenario, {1, DrawStream::training, 0}));
  SimOptions options;
  options.record_trace = true;
  const Gains none{0, 0, 0, 0.5, 0.5};
  const SimResult noisy = simulate(compiled, none, draw, options);
  const SimResult nominal = simulate(compiled, none, options);
  EXPECT_NE(noisy.trace[0].tau_R, nominal.trace[0].tau_R);
  EXPECT_EQ(noisy.trace[0].e_theta, nominal.trace[0].e_theta);  // the true error: same start
}

TEST(DrawnSimulate, TheOffsetPointLawReadsTheMeasuredPose) {
  // docs/model.md §9 on q̂ = q + n: with u = Kp e_P (Ki = Kd = 0, so the fused kernel is Kp
  // alone), the first torques are offset_point_torque of e_P at the measured x̂, ŷ, θ̂ and the
  // true v, ω, computed here by hand from the draw's noise n_0.
  const Scenario scenario = builtin_scenario("s_shape");
  const CompiledScenario compiled(scenario);
  const UncertaintySet set = set_of(R"({"pose_noise": {"x_m": 0.02, "y_m": 0.03, "theta_rad": 0.05}})");
  const DrawnScenario draw(compiled, draw_scenario(set, scenario, {4, DrawStream::training, 2}));
  SimOptions options;
  options.controller = {ControlStructure::offset_point, 0.3};
  options.record_trace = true;
  const double kp = 1.5;
  const SimResult noisy = simulate(compiled, Gains{kp, 0, 0, 0.5, 0.5}, draw, options);
  const SimResult nominal = simulate(compiled, Gains{kp, 0, 0, 0.5, 0.5}, options);

  const double* n = draw.pose_noise_at_sample(0);
  ASSERT_NE(n, nullptr);
  const ReferencePoint ref = evaluate_reference(scenario.reference, 0.0);
  const double l = 0.3;
  const double x = scenario.start.x + n[0], y = scenario.start.y + n[1], theta = scenario.start.theta + n[2];
  const OffsetPointReference p = offset_point_reference(ref.q, ref.dq, ref.ddq, l);
  const double ex = p.x - (x + l * std::cos(theta)), ey = p.y - (y + l * std::sin(theta));
  const WheelTorques tau = offset_point_torque(scenario.robot, l, p.ddx + kp * ex, p.ddy + kp * ey, std::cos(theta),
                                               std::sin(theta), scenario.start_speed_m_s,
                                               scenario.start_yaw_rate_rad_s);
  EXPECT_NEAR(noisy.trace[0].tau_R, tau.right, 1e-14);
  EXPECT_NEAR(noisy.trace[0].tau_L, tau.left, 1e-14);
  // The noise is large enough to matter, and the cost counts the true error of c.
  EXPECT_GT(std::abs(noisy.trace[0].tau_R - nominal.trace[0].tau_R), 1e-4);
  EXPECT_EQ(noisy.trace[0].e_x, nominal.trace[0].e_x);
}

TEST(DrawnSimulate, EachLaneIsClippedToItsDrawsLimit) {
  const Scenario scenario = builtin_scenario("s_shape");
  const CompiledScenario compiled(scenario);
  const UncertaintySet set = set_of(R"({"tau_max_N_m": {"type": "uniform", "low": 0.01, "high": 0.05}})");
  SimOptions options;
  options.record_trace = true;
  const Gains strong{20, 5, 9.51, 0, 0.672};
  double unlimited_peak = 0.0;
  for (const TraceRow& row : simulate(compiled, strong, options).trace) {
    unlimited_peak = std::max(unlimited_peak, std::abs(row.tau_R));
  }
  for (std::uint64_t i = 0; i < 3; ++i) {
    const ScenarioDraw d = draw_scenario(set, scenario, {2, DrawStream::training, i});
    ASSERT_TRUE(d.plant.tau_max_N_m.has_value());
    const double limit = *d.plant.tau_max_N_m;
    ASSERT_LT(limit, unlimited_peak);
    double peak = 0.0;
    for (const TraceRow& row : simulate(compiled, strong, DrawnScenario(compiled, d), options).trace) {
      peak = std::max({peak, std::abs(row.tau_R), std::abs(row.tau_L)});
    }
    EXPECT_EQ(peak, limit) << "the clip is reached and never passed";
  }
}

TEST(DrawnSimulate, AnExtraDisturbanceIsTheScenariosOwnOfTheSameShapeBitForBit) {
  // A draw's extra sinusoid on a scenario without disturbance acts as that scenario with the
  // sinusoid as its own: the same torques added after the clip at the same stage times.
  Scenario plain = builtin_scenario("line");
  const UncertaintySet set = set_of(R"({"extra_disturbance": {"type": "sinusoid",
      "amplitude_right_N_m": {"type": "fixed", "value": 0.02},
      "amplitude_left_N_m": {"type": "fixed", "value": -0.01},
      "frequency_rad_s": {"type": "fixed", "value": 0.7}, "phase_rad": {"type": "fixed", "value": 0.3}}})");
  Scenario disturbed = plain;
  disturbed.disturbance = {true, 0.02, -0.01, 0.7, 0.3};
  const CompiledScenario compiled_plain(plain), compiled_disturbed(disturbed);
  const DrawnScenario draw(compiled_plain, draw_scenario(set, plain, {1, DrawStream::training, 0}));
  SimOptions options;
  options.record_trace = true;
  const Gains g = paper_optimal_gains();
  const SimResult with_draw = simulate(compiled_plain, g, draw, options);
  expect_same_runs(with_draw, simulate(compiled_disturbed, g, options));
  EXPECT_NE(with_draw.cost, simulate(compiled_plain, g, options).cost);
}

TEST(DrawnSimulate, MismatchedWheelsGiveTheHandComputedRatesInTheRk4Step) {
  // r̃R = 0.0336, r̃L = 0.0324, m̃ = 0.7, Ĩ = 0.4, d̃ = 0.015, L = 0.105, τ = (0.02, 0.01) N·m,
  // v = 0.1, ω = 0.2: by hand, force τR/r̃R + τL/r̃L = 0.90388007054674 N and moment
  // L (τR/r̃R − τL/r̃L) = 0.030092592592593 N·m, so v' = F/m̃ − d̃ ω² = 1.2906572436382 and
  // ω' = (M + m̃ d̃ v ω)/Ĩ = 0.075756481481481. One tiny RK4 step moves v and ω by h times these.
  PlantRobot robot;
  robot.mass_kg = 0.7;
  robot.inertia_kg_m2 = 0.4;
  robot.cg_offset_m = 0.015;
  robot.half_axle_m = 0.105;
  robot.wheel_radius_right_m = 0.0336;
  robot.wheel_radius_left_m = 0.0324;
  PlantLanes<1> plants;
  plants.set(0, PlantCoefficients::of(robot));
  const double h = 1e-6;
  StateLanes<1> state{{0.0}, {0.0}, {0.0}, {0.1}, {0.2}};
  const double right = 0.02, left = 0.01;
  advance_plant_lanes<1>(plants, state, &right, &left, nullptr, h, 1);
  EXPECT_NEAR((state.v[0] - 0.1) / h, 1.2906572436382, 1e-5);
  EXPECT_NEAR((state.omega[0] - 0.2) / h, 0.075756481481481, 1e-5);
  // The same through the lane of a DrawnScenario's coefficients is Plant(robot)'s step.
  const Plant plant(robot);
  RobotState lone{0.0, 0.0, 0.0, 0.1, 0.2};
  plant.advance(lone, {right, left}, nullptr, h, 1);
  EXPECT_EQ(lone.v, state.v[0]);
  EXPECT_EQ(lone.omega, state.omega[0]);
}

}  // namespace
}  // namespace fopid
