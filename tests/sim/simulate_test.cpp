// Closed-loop simulation: exact tracking, cost identities, divergence, convergence in h.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/paper_problem.hpp"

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

TEST(SimulateBatch, EqualsSingleRunsBitForBit) {
  std::vector<Gains> gains;
  for (int i = 0; i < 13; ++i) {
    gains.push_back({1.5 * i, 0.37 * i, 0.8 * i, 0.07 * i, 0.95 - 0.07 * i});  // some diverge
  }
  gains.push_back(paper_optimal_gains());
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
