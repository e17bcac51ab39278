// The loop elements of docs/model.md §11 and the channel weights of §5 in the simulator: every
// lane of a lock-step group, the standalone controller in closed loop and the draws of a set that
// fixes them give the same bits; the weights weigh the channels' criteria.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "fopid/control/controller.hpp"
#include "fopid/model/draw.hpp"
#include "fopid/sim/drawn_scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/sincos.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/sim_checks.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {
namespace {

std::vector<Gains> candidates(ControlStructure law) {
  if (law == ControlStructure::offset_point) {
    return {{4, 0.5, 4, 0.9, 0.8}, {6, 0.3, 5, 0.7, 0.9}, {3, 0.1, 3, 0.5, 0.95}, {8, 1, 6, 0.9, 0.8},
            {5, 0.2, 4.5, 0.8, 0.85}, {2, 0.1, 2, 0.9, 0.8}, {11.08, 0.55, 6.1, 0.02, 0.97}};
  }
  return {paper_optimal_gains(), {7, 0.3, 4, 0.8, 0.5}, {3, 0.1, 2, 0.6, 0.3}, {12, 1, 6, 0.5, 0.6},
          {5, 0.5, 3, 0.9, 0.4}, {20, 5, 9.51, 0, 0.672}, {1, 1, 1, 0.7, 0.1}};
}

SimOptions with_every_element(FractionalMethod method, ControlStructure law) {
  SimOptions options;
  options.fractional.method = method;
  options.fractional.memory_length = 60;
  options.fractional.block_length = 9;
  options.fractional.oustaloup_order = 8;
  options.fractional.band_high_rad_s = 20;
  options.controller.structure = law;
  options.loop.derivative_filter_s = 0.15;
  options.loop.latency_samples = 2;
  options.loop.torque_rate_limit_N_m_s = 1.5;
  options.record_trace = true;
  return options;
}

using testing_support::expect_same_runs;

class EveryOperatorAndLaw : public ::testing::TestWithParam<std::tuple<FractionalMethod, ControlStructure>> {};

TEST_P(EveryOperatorAndLaw, EveryLaneOfAGroupIsItsOwnRunBitForBit) {
  const auto [method, law] = GetParam();
  const SimOptions options = with_every_element(method, law);
  const std::vector<Gains> gains = candidates(law);
  for (const std::string id : {"s_shape", "line_disturbed"}) {
    const CompiledScenario compiled(builtin_scenario(id));
    std::vector<SimResult> together(gains.size());
    simulate_batch(compiled, gains, options, together);
    for (std::size_t i = 0; i < gains.size(); ++i) {
      SCOPED_TRACE(id + " lane " + std::to_string(i));
      expect_same_runs(together[i], simulate(compiled, gains[i], options));
    }
  }
}

TEST_P(EveryOperatorAndLaw, TheStandaloneControllerInClosedLoopGivesTheSimulatorsTorquesBitForBit) {
  const auto [method, law] = GetParam();
  // Elements and gains under which the whole run converges, so that every sample is compared.
  SimOptions options = with_every_element(method, law);
  options.loop = {0.05, 1, 5.0};
  if (law == ControlStructure::offset_point) options.controller.lookahead_m = 0.3;
  const Gains gains = law == ControlStructure::offset_point ? Gains{3, 0.3, 3, 0.9, 0.8} : Gains{4, 0.5, 4, 0.9, 0.8};
  const Scenario scenario = builtin_scenario("lemniscate");
  const SimResult r = simulate(CompiledScenario(scenario), gains, options);
  ASSERT_FALSE(r.metrics.diverged);
  const std::vector<ReferencePoint> reference =
      sample_reference(scenario.reference, scenario.sample_time_s, scenario.sample_count());
  FopidController controller(scenario.robot, gains, scenario.sample_time_s, options.fractional,
                             scenario.sample_count(), options.loop, options.controller);
  for (std::size_t k = 0; k < r.trace.size(); ++k) {
    const TraceRow& row = r.trace[k];
    const WheelTorques tau = controller.control(reference[k], {row.x, row.y, row.theta, row.v, row.omega});
    ASSERT_EQ(tau.right, row.tau_R) << to_string(method) << " sample " << k;
    ASSERT_EQ(tau.left, row.tau_L) << to_string(method) << " sample " << k;
  }
}

TEST_P(EveryOperatorAndLaw, ASetThatFixesTheElementsGivesTheRunsWithThemBitForBit) {
  // A draw of the elements alone, at fixed values, is the nominal run with those values.
  const auto [method, law] = GetParam();
  SimOptions options = with_every_element(method, law);
  const UncertaintySet set = uncertainty_from_json(nlohmann::json::parse(R"({"schema": "fopid-tune/uncertainty/1",
      "default": {"derivative_filter_s": {"type": "fixed", "value": 0.15},
                  "latency_samples": {"type": "uniform", "low": 2, "high": 2.999},
                  "torque_rate_limit_N_m_s": {"type": "fixed", "value": 1.5}}})"),
                                                   "fixed set");
  const Scenario scenario = builtin_scenario("circle");
  const CompiledScenario compiled(scenario);
  const std::vector<Gains> gains = candidates(law);
  std::vector<SimResult> nominal(gains.size()), drawn(gains.size());
  simulate_batch(compiled, gains, options, nominal);
  SimOptions none = options;
  none.loop = {};  // the set's draws bring the elements
  std::vector<DrawnScenario> draws;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    draws.emplace_back(compiled, draw_scenario(set, scenario, {1, DrawStream::training, i}));
    EXPECT_EQ(draws.back().loop_elements(none.loop), options.loop);
  }
  std::vector<const DrawnScenario*> lanes;
  for (const DrawnScenario& d : draws) lanes.push_back(&d);
  simulate_drawn_batch(compiled, gains, lanes, none, drawn);
  for (std::size_t i = 0; i < gains.size(); ++i) {
    SCOPED_TRACE("candidate " + std::to_string(i));
    expect_same_runs(drawn[i], nominal[i]);
  }
}

INSTANTIATE_TEST_SUITE_P(Lanes, EveryOperatorAndLaw,
                         ::testing::Combine(::testing::Values(FractionalMethod::gl, FractionalMethod::gl_short,
                                                              FractionalMethod::gl_blocked, FractionalMethod::gl_fft,
                                                              FractionalMethod::oustaloup),
                                            ::testing::Values(ControlStructure::paper, ControlStructure::offset_point)));

TEST(LoopElementsInTheSimulator, DrawnElementsDifferPerLaneAndEachLaneIsItsOwnRun) {
  const UncertaintySet set = uncertainty_from_json(nlohmann::json::parse(R"({"schema": "fopid-tune/uncertainty/1",
      "default": {"derivative_filter_s": {"type": "uniform", "low": 0, "high": 0.3},
                  "latency_samples": {"type": "uniform", "low": 0, "high": 4},
                  "torque_rate_limit_N_m_s": {"type": "log_uniform", "low": 0.5, "high": 5},
                  "mass_scale": {"type": "uniform", "low": 0.9, "high": 1.1},
                  "pose_noise": {"x_m": 0.001, "y_m": 0.001, "theta_rad": 0.002}}})"),
                                                   "spread set");
  SimOptions options;
  options.record_trace = true;
  const Scenario scenario = builtin_scenario("line");
  const CompiledScenario compiled(scenario);
  const std::vector<Gains> gains = candidates(ControlStructure::paper);
  std::vector<DrawnScenario> draws;
  std::vector<int> latencies;
  for (std::size_t i = 0; i < gains.size(); ++i) {
    draws.emplace_back(compiled, draw_scenario(set, scenario, {9, DrawStream::validation, i}));
    latencies.push_back(draws.back().loop_elements({}).latency_samples);
    EXPECT_GE(latencies.back(), 0);
    EXPECT_LE(latencies.back(), 3);  // uniform [0, 4) rounded down
  }
  EXPECT_NE(*std::min_element(latencies.begin(), latencies.end()), *std::max_element(latencies.begin(), latencies.end()));
  std::vector<const DrawnScenario*> lanes;
  for (const DrawnScenario& d : draws) lanes.push_back(&d);
  std::vector<SimResult> together(gains.size());
  simulate_drawn_batch(compiled, gains, lanes, options, together);
  for (std::size_t i = 0; i < gains.size(); ++i) {
    SCOPED_TRACE("lane " + std::to_string(i));
    expect_same_runs(together[i], simulate(compiled, gains[i], draws[i], options));
  }
}

TEST(LoopElementsInTheSimulator, TheAppliedTorquesAreTheDelayedAndRateLimitedOnes) {
  // The trace's torques (the applied ones) move by at most R T0 a sample, and the effort is
  // theirs.
  SimOptions options;
  options.record_trace = true;
  options.loop.torque_rate_limit_N_m_s = 0.2;
  options.loop.latency_samples = 3;
  const Scenario scenario = builtin_scenario("circle");
  const SimResult r = simulate(CompiledScenario(scenario), paper_optimal_gains(), options);
  double previous_right = 0, previous_left = 0, effort = 0;
  bool bound = false;
  for (std::size_t k = 0; k < r.trace.size(); ++k) {
    const TraceRow& row = r.trace[k];
    if (k < 3) {
      EXPECT_EQ(row.tau_R, 0.0) << k;  // nothing computed has arrived yet
      EXPECT_EQ(row.tau_L, 0.0) << k;
    }
    ASSERT_LE(std::abs(row.tau_R - previous_right), 0.02 * (1 + 1e-12)) << k;
    ASSERT_LE(std::abs(row.tau_L - previous_left), 0.02 * (1 + 1e-12)) << k;
    bound = bound || std::abs(std::abs(row.tau_R - previous_right) - 0.02) < 1e-15;
    effort += scenario.sample_time_s * (row.tau_R * row.tau_R + row.tau_L * row.tau_L);
    previous_right = row.tau_R;
    previous_left = row.tau_L;
  }
  EXPECT_TRUE(bound) << "the limit never acted";
  EXPECT_NEAR(r.metrics.effort, effort, 1e-12 * effort);
}

TEST(ChannelWeights, TheCostWeighsEachChannelsCriterionAndOnesAreThePlainSum) {
  const Scenario scenario = builtin_scenario("lemniscate");
  const CompiledScenario compiled(scenario);
  for (const Criterion criterion : {Criterion::iae, Criterion::ise, Criterion::itae, Criterion::itse}) {
    SimOptions plain;
    plain.criterion = criterion;
    const SimResult base = simulate(compiled, paper_optimal_gains(), plain);
    const ChannelValues& c = base.metrics.values(criterion);
    EXPECT_EQ(base.cost, c[0] + c[1] + c[2]);  // weights 1, 1, 1: the sum, bit for bit
    SimOptions weighted = plain;
    weighted.channel_weights = {2.0, 0.5, 0.0};
    const SimResult w = simulate(compiled, paper_optimal_gains(), weighted);
    EXPECT_EQ(w.metrics.values(criterion), c);  // the run is the same; only its cost is weighed
    EXPECT_EQ(w.cost, 2.0 * c[0] + 0.5 * c[1] + 0.0 * c[2]);
  }
  // A diverged run's charge is weighed too: every channel charged e_cap from the divergence on.
  SimOptions weighted;
  weighted.channel_weights = {1.0, 0.0, 3.0};
  const SimResult diverged = simulate(compiled, paper_initial_gains(), weighted);
  ASSERT_TRUE(diverged.metrics.diverged);
  EXPECT_EQ(diverged.cost, diverged.metrics.iae[0] + 3.0 * diverged.metrics.iae[2]);
}

TEST(ChannelWeights, BadWeightsAreRefused) {
  SimOptions options;
  options.channel_weights = {1, -1, 1};
  EXPECT_THROW(options.validate(0.1), InputError);
  options.channel_weights = {0, 0, 0};
  EXPECT_THROW(options.validate(0.1), InputError);
  options.channel_weights = {1, std::nan(""), 1};
  EXPECT_THROW(options.validate(0.1), InputError);
}

TEST(LoopElementsInTheSimulator, ThreadCountsGiveTheSameCosts) {
  SimOptions options = with_every_element(FractionalMethod::gl, ControlStructure::paper);
  options.record_trace = false;
  std::vector<Scenario> scenarios;
  for (const std::string& id : paper_scenario_ids()) scenarios.push_back(builtin_scenario(id));
  const std::vector<Gains> gains = candidates(ControlStructure::paper);
  const TuningProblem one(scenarios, options, paper_bounds(), 100, 1);
  const TuningProblem two(scenarios, options, paper_bounds(), 100, 2);
  const std::vector<SimResult> a = one.simulate_batch_all(gains), b = two.simulate_batch_all(gains);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].cost, b[i].cost) << i;
}

}  // namespace
}  // namespace fopid
