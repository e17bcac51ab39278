// Closed-loop simulation: exact tracking, cost identities, divergence, convergence in h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "fopid/control/controller.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/trajectory.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/support/sincos.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/classic_rk4.hpp"

namespace fopid {
namespace {

SimResult run(const std::string& id, const Gains& g, SimOptions options = {}) {
  return simulate(CompiledScenario(builtin_scenario(id)), g, options);
}

TEST(Simulate, RobotStartingOnTheCircleStaysOnItForAnyGains) {
  // On the circle the computed torque is exact, so in exact arithmetic e = 0 for all time and any
  // gains; numerically only RK4's and rounding errors (~1e-16) are fed back. Unstable gains
  // amplify them exponentially, stable ones do not: both bounds are checked.
  Scenario on_circle = builtin_scenario("circle");
  on_circle.start = {2.0, 0.0, std::numbers::pi / 2};  // q_d(0)
  on_circle.start_speed_m_s = 0.1;                      // the reference speeds
  on_circle.start_yaw_rate_rad_s = 0.1;
  Scenario first_10_s = on_circle;
  first_10_s.horizon_s = 10;
  const CompiledScenario full(on_circle), short_run(first_10_s), offset(builtin_scenario("circle"));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> kp(0, 20), ki(0, 5), kd(0, 10), order(0, 1);
  int stable = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Gains g{kp(rng), ki(rng), kd(rng), order(rng), order(rng)};
    const SimResult early = simulate(short_run, g, {});
    for (int c = 0; c < 3; ++c) EXPECT_LT(early.metrics.max_abs_error[c], 1e-9) << to_string(g);
    const SimResult from_offset = simulate(offset, g, {});
    const bool stabilises = !from_offset.metrics.diverged && from_offset.metrics.final_error[0] < 1e-2 &&
                            from_offset.metrics.final_error[1] < 1e-2;
    if (!stabilises) continue;
    ++stable;
    const SimResult r = simulate(full, g, {});
    for (int c = 0; c < 3; ++c) EXPECT_LT(r.metrics.max_abs_error[c], 1e-9) << to_string(g);
  }
  EXPECT_GE(stable, 20);  // the second bound was checked on enough gains
  // Zero feedback (pure feed-forward) drifts only by integration error.
  const SimResult open = simulate(full, Gains{0, 0, 0, 1, 1}, {});
  for (int c = 0; c < 3; ++c) EXPECT_LT(open.metrics.max_abs_error[c], 1e-9);
}

TEST(Simulate, CostsFollowTheirDefinitions) {
  SimOptions options;
  options.record_trace = true;
  const SimResult r = run("lemniscate", paper_optimal_gains(), options);
  ChannelValues iae{}, ise{}, itae{}, itse{}, max{};
  for (const TraceRow& row : r.trace) {
    const double e[3] = {row.e_x, row.e_y, row.e_theta};
    for (int c = 0; c < 3; ++c) {
      iae[c] += 0.1 * std::abs(e[c]);
      ise[c] += 0.1 * e[c] * e[c];
      itae[c] += 0.1 * row.t * std::abs(e[c]);
      itse[c] += 0.1 * row.t * e[c] * e[c];
      max[c] = std::max(max[c], std::abs(e[c]));
    }
  }
  ASSERT_EQ(r.trace.size(), 500u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(r.metrics.iae[c], iae[c], 1e-12 * iae[c]);
    EXPECT_NEAR(r.metrics.ise[c], ise[c], 1e-12 * ise[c]);
    EXPECT_NEAR(r.metrics.itae[c], itae[c], 1e-12 * itae[c]);
    EXPECT_NEAR(r.metrics.itse[c], itse[c], 1e-12 * itse[c]);
    EXPECT_EQ(r.metrics.max_abs_error[c], max[c]);
  }
  EXPECT_EQ(r.metrics.final_error[0], std::abs(r.trace.back().e_x));
  EXPECT_DOUBLE_EQ(r.cost, iae[0] + iae[1] + iae[2]);
  options.criterion = Criterion::itse;
  EXPECT_DOUBLE_EQ(run("lemniscate", paper_optimal_gains(), options).cost, itse[0] + itse[1] + itse[2]);
}

TEST(Simulate, DivergedRunsAreChargedTheCapAndLaterDivergenceCostsLess) {
  // The paper's initial gains (1, 1, 1, 0.7, 0.1) are unstable in this closed loop.
  SimOptions options;
  const SimResult r = run("circle", paper_initial_gains(), options);
  ASSERT_TRUE(r.metrics.diverged);
  const auto k0 = static_cast<std::size_t>(r.metrics.diverged_at_sample);
  ASSERT_GT(k0, 0u);
  // Samples k0 … N−1 charged e_cap = 10 on each channel: IAE ≥ 3 · T0 · 10 · (N − k0).
  EXPECT_GE(r.cost, 3 * 0.1 * 10 * static_cast<double>(630 - k0));
  EXPECT_TRUE(std::isfinite(r.cost));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(r.metrics.final_error[c], 10.0);
  // A larger cap lets the same run go on longer before it is stopped.
  options.error_cap = 20.0;
  const SimResult later = run("circle", paper_initial_gains(), options);
  ASSERT_TRUE(later.metrics.diverged);
  EXPECT_GT(later.metrics.diverged_at_sample, r.metrics.diverged_at_sample);
  EXPECT_LT(r.cost, 3 * 0.1 * 10 * 630.0);
}

TEST(CostAccumulator, DivergingLaterCostsLessForEveryCriterion) {
  const auto diverge_at = [](std::size_t k) {
    CostAccumulator acc(0.1, 100, 10.0);
    for (std::size_t j = 0; j < k; ++j) acc.add(j, {0.5, -0.2, 0.1});
    acc.charge_divergence(k);
    return acc.metrics();
  };
  const ScenarioMetrics early = diverge_at(20);
  const ScenarioMetrics late = diverge_at(21);
  for (Criterion c : {Criterion::iae, Criterion::ise, Criterion::itae, Criterion::itse}) {
    EXPECT_LT(late.cost(c), early.cost(c)) << to_string(c);
  }
  // The closed-form charge equals summing e_cap sample by sample.
  CostAccumulator by_hand(0.1, 100, 10.0);
  for (std::size_t j = 0; j < 20; ++j) by_hand.add(j, {0.5, -0.2, 0.1});
  for (std::size_t j = 20; j < 100; ++j) by_hand.add(j, {1e9, -1e9, 1e9});  // capped at 10
  for (Criterion c : {Criterion::iae, Criterion::ise, Criterion::itae, Criterion::itse}) {
    EXPECT_NEAR(by_hand.metrics().cost(c), early.cost(c), 1e-9 * early.cost(c)) << to_string(c);
  }
  EXPECT_TRUE(early.diverged);
  EXPECT_EQ(early.diverged_at_sample, 20);
}

TEST(Simulate, HalvingTheStepChangesCostsByATinyShrinkingAmount) {
  for (const std::string& id : paper_scenario_ids()) {
    std::vector<double> costs;
    for (int substeps : {5, 10, 20, 40}) {
      Scenario s = builtin_scenario(id);
      s.substeps = substeps;
      costs.push_back(simulate(CompiledScenario(s), paper_optimal_gains(), {}).cost);
    }
    const double d1 = std::abs(costs[1] - costs[0]);
    const double d2 = std::abs(costs[2] - costs[1]);
    const double d3 = std::abs(costs[3] - costs[2]);
    EXPECT_LT(d2, 1e-6 * costs[2]) << id;  // tiny
    EXPECT_LT(d3, d2) << id;               // shrinking
    EXPECT_LT(d2, d1) << id;
  }
}

// The simulator against test::plain_closed_loop (std::sin and std::cos at every RK4 stage, the
// scalar FopidController): costs to 1e-12 relative, and every traced state of the first
// `compared_samples` samples to `state_tolerance` relative.
void expect_matches_plain_closed_loop(const Scenario& scenario, const Gains& gains, double state_tolerance) {
  SimOptions options;
  options.record_trace = true;
  const SimResult fast = simulate(CompiledScenario(scenario), gains, options);
  const SimResult plain = test::plain_closed_loop(scenario, gains, options);
  const std::string what = scenario.id + " " + to_string(gains);
  EXPECT_NEAR(fast.cost, plain.cost, 1e-12 * plain.cost) << what;
  EXPECT_EQ(fast.metrics.diverged_at_sample, plain.metrics.diverged_at_sample) << what;
  ASSERT_EQ(fast.trace.size(), plain.trace.size()) << what;
  for (std::size_t k = 0; k < fast.trace.size(); ++k) {
    const TraceRow& a = fast.trace[k];
    const TraceRow& b = plain.trace[k];
    const std::pair<double, double> values[] = {{a.x, b.x}, {a.y, b.y}, {a.theta, b.theta}, {a.v, b.v},
                                                {a.omega, b.omega}, {a.tau_R, b.tau_R}, {a.tau_L, b.tau_L}};
    for (const auto& [x, y] : values) {
      ASSERT_NEAR(x, y, state_tolerance * (1.0 + std::abs(y))) << what << " sample " << k;
    }
  }
}

// The pose (x, y, θ) of the first `samples` samples against test::plain_closed_loop.
void expect_pose_matches_plain_closed_loop(const std::string& id, const Gains& gains, std::size_t samples,
                                           double tolerance) {
  SimOptions options;
  options.record_trace = true;
  const Scenario scenario = builtin_scenario(id);
  const SimResult fast = simulate(CompiledScenario(scenario), gains, options);
  const SimResult plain = test::plain_closed_loop(scenario, gains, options);
  ASSERT_GE(fast.trace.size(), samples);
  ASSERT_GE(plain.trace.size(), samples);
  for (std::size_t k = 0; k < samples; ++k) {
    const TraceRow& a = fast.trace[k];
    const TraceRow& b = plain.trace[k];
    ASSERT_NEAR(a.x, b.x, tolerance * (1.0 + std::abs(b.x))) << id << " sample " << k;
    ASSERT_NEAR(a.y, b.y, tolerance * (1.0 + std::abs(b.y))) << id << " sample " << k;
    ASSERT_NEAR(a.theta, b.theta, tolerance * (1.0 + std::abs(b.theta))) << id << " sample " << k;
  }
}

TEST(Simulate, EqualsAPlainClassicRk4ClosedLoop) {
  Scenario limited = builtin_scenario("s_shape");
  limited.robot.tau_max_N_m = 0.5;
  expect_matches_plain_closed_loop(limited, {2.60527, 0.631303, 9.99973, 0.329046, 0.296425}, 1e-12);
  for (const std::string& id : paper_scenario_ids()) {
    const Scenario scenario = builtin_scenario(id);
    // Stable loops: every state to 1e-12.
    expect_matches_plain_closed_loop(scenario, paper_optimal_gains(), 1e-12);
    expect_matches_plain_closed_loop(scenario, {20, 5, 9.50682, 4.8e-16, 0.67235}, 1e-12);
    // Unstable loops amplify rounding differences on their way to e_cap (by up to ~1e3 here):
    // the costs still to 1e-12, the states to 1e-9.
    expect_matches_plain_closed_loop(scenario, paper_initial_gains(), 1e-9);
    expect_matches_plain_closed_loop(scenario, {3, 2, 1, 1, 1}, 1e-9);
  }
}

TEST(Simulate, HighYawRatesIntegrateAsClassicRk4) {
  // Issue 9, item 11: with cos θ and sin θ carried as RK4 states these two runs went wrong once
  // |ω| h passed 2√2, where that scheme multiplies the length of (cos θ, sin θ) at every step:
  // the circle cost 1551.7 and the disturbed line was flagged diverged (cost 1125.8).
  //
  // Both runs spin the robot at 300–490 rad/s (|ω| h up to 4.9) and are chaotic there: under
  // the plain classic RK4 itself, moving the start by 1 to 29 ulps spreads the circle's cost
  // over 365–1190 and the line's over 189.7–190.5 (never diverged), and the speeds (where
  // d ω² reaches 2000 m/s²) and torques lose digits first. So the pose is compared while the
  // run is still well-conditioned (20 s of the circle, through |ω| h = 3.5; 40 s of the line,
  // through |ω| h = 4.8; the largest differences there are 1e-9 and 2e-11 relative), and the
  // costs against that spread.
  const Gains spinning{0, 5, 0, 1.5, 0.5};
  const Gains order_two{3, 1, 2, 2, 0};
  expect_pose_matches_plain_closed_loop("circle", spinning, 200, 1e-8);
  expect_pose_matches_plain_closed_loop("line_disturbed", order_two, 400, 1e-9);
  const auto plain_spread = [](const std::string& id, const Gains& g) {
    std::pair<double, double> range{std::numeric_limits<double>::max(), 0.0};
    Scenario s = builtin_scenario(id);
    for (int ulp = 0; ulp < 30; ++ulp, s.start.x = std::nextafter(s.start.x, 10.0)) {
      const SimResult r = test::plain_closed_loop(s, g, {});
      EXPECT_EQ(r.metrics.diverged, id == "circle") << ulp;
      range = {std::min(range.first, r.cost), std::max(range.second, r.cost)};
    }
    return range;
  };
  const auto [circle_low, circle_high] = plain_spread("circle", spinning);
  const SimResult circle = run("circle", spinning);
  EXPECT_TRUE(circle.metrics.diverged);
  EXPECT_GE(circle.cost, circle_low);
  EXPECT_LE(circle.cost, circle_high);
  const auto [line_low, line_high] = plain_spread("line_disturbed", order_two);
  const SimResult line = run("line_disturbed", order_two);
  EXPECT_FALSE(line.metrics.diverged);
  EXPECT_GE(line.cost, line_low);
  EXPECT_LE(line.cost, line_high);
}

TEST(Simulate, TheStandaloneControllerGivesTheSimulatorsTorquesBitForBit) {
  // FopidController sums in the simulator's order: fed the errors and headings of a simulated
  // run (cos and sin by fopid::sin_cos, as the simulator computes them), it returns the torques
  // of the trace exactly, for every fractional operator.
  for (const FractionalMethod method : {FractionalMethod::gl, FractionalMethod::gl_short,
                                        FractionalMethod::gl_blocked, FractionalMethod::oustaloup}) {
    SimOptions options;
    options.fractional.method = method;
    options.fractional.memory_length = 100;
    options.record_trace = true;
    const Scenario scenario = builtin_scenario("s_shape");
    const SimResult r = simulate(CompiledScenario(scenario), paper_optimal_gains(), options);
    const std::vector<ReferencePoint> reference =
        sample_reference(scenario.reference, scenario.sample_time_s, scenario.sample_count());
    FopidController controller(scenario.robot, paper_optimal_gains(), scenario.sample_time_s,
                               options.fractional, scenario.sample_count());
    ASSERT_EQ(r.trace.size(), scenario.sample_count());
    for (std::size_t k = 0; k < r.trace.size(); ++k) {
      const TraceRow& row = r.trace[k];
      const SinCos heading = sin_cos(row.theta);
      const WheelTorques tau = controller.step({row.e_x, row.e_y, row.e_theta}, {row.x, row.y, row.theta, row.v, row.omega},
                                               heading.cos, heading.sin, reference[k].ddq);
      ASSERT_EQ(tau.right, row.tau_R) << to_string(method) << " sample " << k;
      ASSERT_EQ(tau.left, row.tau_L) << to_string(method) << " sample " << k;
    }
  }
}

TEST(Simulate, RerunsAreBitIdentical) {
  for (const std::string& id : paper_scenario_ids()) {
    const SimResult a = run(id, paper_optimal_gains());
    const SimResult b = run(id, paper_optimal_gains());
    EXPECT_EQ(a.cost, b.cost) << id;
    EXPECT_EQ(a.metrics.max_abs_error, b.metrics.max_abs_error) << id;
  }
}

TEST(Simulate, PaperGainsTrackEveryScenario) {
  for (const std::string& id : paper_scenario_ids()) {
    SimOptions options;
    options.record_trace = true;
    const SimResult r = run(id, paper_optimal_gains(), options);
    EXPECT_FALSE(r.metrics.diverged) << id;
    // After the start-up transient the position error is below 5 cm everywhere (the disturbed
    // line below 20 cm: its disturbance is large for a 0.65 kg robot).
    double worst = 0.0;
    for (const TraceRow& row : r.trace) {
      if (row.t > 20) worst = std::max(worst, std::hypot(row.e_x, row.e_y));
    }
    EXPECT_LT(worst, id == "line_disturbed" ? 0.2 : 0.05) << id;
  }
}

TEST(Simulate, TorqueLimitIsRespectedAndChangesTheRun) {
  SimOptions options;
  options.record_trace = true;
  Scenario s = builtin_scenario("circle");
  s.robot.tau_max_N_m = 0.05;
  const SimResult limited = simulate(CompiledScenario(s), paper_optimal_gains(), options);
  const SimResult free = run("circle", paper_optimal_gains(), options);
  double free_peak = 0.0;
  for (const TraceRow& row : limited.trace) {
    EXPECT_LE(std::abs(row.tau_R), 0.05);
    EXPECT_LE(std::abs(row.tau_L), 0.05);
  }
  for (const TraceRow& row : free.trace) free_peak = std::max(free_peak, std::abs(row.tau_R));
  EXPECT_GT(free_peak, 0.05);
  EXPECT_NE(limited.cost, free.cost);
}

TEST(Simulate, DisturbanceChangesTheLineOnly) {
  const SimResult line = run("line", paper_optimal_gains());
  const SimResult disturbed = run("line_disturbed", paper_optimal_gains());
  EXPECT_GT(disturbed.cost, line.cost);
  Scenario quiet = builtin_scenario("line_disturbed");
  quiet.disturbance = {};
  EXPECT_EQ(simulate(CompiledScenario(quiet), paper_optimal_gains(), {}).cost, line.cost);
}

}  // namespace
}  // namespace fopid

namespace fopid {
namespace {

// docs/model.md §8: E = T0 Σ (τR² + τL²) of the applied torques, summed over the scenarios; the
// page's values come from an independent implementation (4.19 and 57.4).
TEST(Simulate, EffortIsTheSumOfTheSquaredAppliedTorques) {
  const Gains optimum{20, 5, 9.50682, 0, 0.67235};
  double paper_effort = 0.0;
  double optimum_effort = 0.0;
  SimOptions options;
  options.record_trace = true;
  for (const Scenario& scenario : resolve_scenarios("all")) {
    const std::string& id = scenario.id;
    const SimResult paper = run(id, paper_optimal_gains(), options);
    double from_trace = 0.0;
    const double t0 = scenario.sample_time_s;
    for (const TraceRow& row : paper.trace) from_trace += t0 * (row.tau_R * row.tau_R + row.tau_L * row.tau_L);
    EXPECT_DOUBLE_EQ(paper.metrics.effort, from_trace) << id;
    paper_effort += paper.metrics.effort;
    optimum_effort += run(id, optimum).metrics.effort;
  }
  EXPECT_NEAR(paper_effort, 4.19, 0.01);
  EXPECT_NEAR(optimum_effort, 57.4, 0.1);
  // A torque limit clips what is applied: less effort than the unlimited optimum's.
  Scenario limited = builtin_scenario("circle");
  limited.robot.tau_max_N_m = 0.05;
  const SimResult clipped = simulate(CompiledScenario(limited), optimum, options);
  double bound = 0.0;
  for (std::size_t k = 0; k < clipped.trace.size(); ++k) bound += limited.sample_time_s * 2 * 0.05 * 0.05;
  EXPECT_LE(clipped.metrics.effort, bound * (1 + 1e-12));
  EXPECT_LT(clipped.metrics.effort, run("circle", optimum).metrics.effort);
  EXPECT_GT(clipped.metrics.effort, 0.0);
}

TEST(SimulateBatch, EqualsSingleRunsBitForBit) {
  std::vector<Gains> gains;
  for (int i = 0; i < 13; ++i) {
    gains.push_back({1.5 * i, 0.37 * i, 0.8 * i, 0.07 * i, 0.95 - 0.07 * i});  // some diverge
  }
  gains.push_back(paper_optimal_gains());
  // Yaw rates far above 12.5 rad/s: the plant's fallback from rotations to sin_cos in some lanes.
  gains.push_back({0, 5, 0, 1.5, 0.5});
  gains.push_back({3, 1, 2, 2, 0});
  for (const FractionalMethod method : {FractionalMethod::gl, FractionalMethod::gl_short,
                                        FractionalMethod::gl_blocked, FractionalMethod::oustaloup}) {
    SimOptions options;
    options.fractional.method = method;
    options.fractional.memory_length = 100;  // so that gl_blocked's blocks are in play
    options.record_trace = true;
    for (const std::string& id : {std::string("s_shape"), std::string("line_disturbed")}) {
      const CompiledScenario compiled(builtin_scenario(id));
      for (std::size_t count : {std::size_t{1}, std::size_t{3}, std::size_t{4}, std::size_t{7}, std::size_t{8}, gains.size()}) {
        std::vector<SimResult> batch(count);
        simulate_batch(compiled, std::span<const Gains>(gains).first(count), options, batch);
        for (std::size_t i = 0; i < count; ++i) {
          const SimResult single = simulate(compiled, gains[i], options);
          EXPECT_EQ(batch[i].cost, single.cost) << id << " " << i;
          EXPECT_EQ(batch[i].metrics.itse, single.metrics.itse) << id << " " << i;
          EXPECT_EQ(batch[i].metrics.effort, single.metrics.effort) << id << " " << i;
          EXPECT_EQ(batch[i].metrics.diverged_at_sample, single.metrics.diverged_at_sample) << id << " " << i;
          ASSERT_EQ(batch[i].trace.size(), single.trace.size());
          if (!single.trace.empty()) {
            EXPECT_EQ(batch[i].trace.back().tau_L, single.trace.back().tau_L);
          }
        }
      }
    }
  }
}

TEST(SimulateBatch, MixesDivergedAndConvergedLanes) {
  // Lanes that stop early must not disturb the others.
  const CompiledScenario compiled(builtin_scenario("circle"));
  const std::vector<Gains> gains = {paper_initial_gains(), paper_optimal_gains(), paper_initial_gains()};
  std::vector<SimResult> batch(3);
  simulate_batch(compiled, gains, {}, batch);
  EXPECT_TRUE(batch[0].metrics.diverged);
  EXPECT_FALSE(batch[1].metrics.diverged);
  EXPECT_EQ(batch[1].cost, simulate(compiled, paper_optimal_gains(), {}).cost);
  EXPECT_EQ(batch[0].cost, batch[2].cost);
}

}  // namespace
}  // namespace fopid
