// Robust evaluation: thousands of random gain vectors inside the paper's box, on every scenario.
//
// What is asserted, for every (gains, scenario) run:
//   * simulate() returns (nothing throws, nothing hangs: each run has a fixed number of samples);
//   * the cost and every metric are finite and >= 0;
//   * the divergence flag is consistent: diverged <=> diverged_at_sample in [0, N); a diverged run
//     has max and final |e| = e_cap on every channel and costs at least its charge,
//     3 e_cap T0 (N - k) for IAE; a converged run has |e_x|, |e_y| <= e_cap and |e_theta| <= pi,
//     hence costs at most T0 N (2 e_cap + pi);
//   * with the trace recorded (a subset), the flag marks exactly the first sample whose position
//     error exceeds e_cap: every earlier sample is within it, and a converged run has all N;
// and, for diverged runs against the converged ones around them: on each scenario, pairs of
// gains at most one rounding step apart (found by bisection on the segment from a converged to a
// diverged random vector) where one diverges and the other does not, the diverged one costs more.
// (Over the whole box, a run that diverges late can cost less than a converged run that tracks
// badly, so "more than every converged run" is not a property of this cost, and is not asserted.)
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/problem.hpp"

#include "support/test_support.hpp"

namespace fopid {
namespace {

ParameterVector random_point(std::mt19937_64& engine, const Bounds& box) {
  ParameterVector p{};
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;
    p[j] = box.lower[j] + u * (box.upper[j] - box.lower[j]);
  }
  return p;
}

// Every point of a batch on one scenario, in parallel, each result written by index.
std::vector<SimResult> simulate_batch(const CompiledScenario& scenario,
                                      const std::vector<ParameterVector>& points,
                                      const SimOptions& options) {
  std::vector<SimResult> results(points.size());
  std::vector<int> threw(points.size(), 0);
  const auto count = static_cast<long>(points.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (long i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    try {
      results[k] = simulate(scenario, Gains::from_vector(points[k]), options);
    } catch (...) {
      threw[k] = 1;
    }
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(threw[k], 0) << "simulate threw for " << to_string(Gains::from_vector(points[k]));
  }
  return results;
}

void expect_sound(const SimResult& r, const CompiledScenario& scenario, const SimOptions& options,
                  const ParameterVector& point) {
  const auto n = static_cast<std::int64_t>(scenario.sample_count());
  const double cap = options.error_cap;
  const double T0 = scenario.scenario().sample_time_s;
  const ScenarioMetrics& m = r.metrics;
  const std::string where = scenario.scenario().id + " " + to_string(Gains::from_vector(point));
  ASSERT_TRUE(std::isfinite(r.cost) && r.cost >= 0) << where << " cost " << r.cost;
  for (const ChannelValues* values : {&m.iae, &m.ise, &m.itae, &m.itse, &m.max_abs_error, &m.final_error}) {
    for (const double v : *values) ASSERT_TRUE(std::isfinite(v) && v >= 0) << where;
  }
  ASSERT_EQ(m.diverged, m.diverged_at_sample >= 0) << where;
  if (m.diverged) {
    ASSERT_LT(m.diverged_at_sample, n) << where;
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_EQ(m.max_abs_error[c], cap) << where;
      EXPECT_EQ(m.final_error[c], cap) << where;
    }
    if (options.criterion == Criterion::iae) {
      const double charge = 3 * cap * T0 * static_cast<double>(n - m.diverged_at_sample);
      EXPECT_GE(r.cost, charge * (1 - 1e-12)) << where;
    }
  } else {
    EXPECT_LE(m.max_abs_error[0], cap) << where;
    EXPECT_LE(m.max_abs_error[1], cap) << where;
    EXPECT_LE(m.max_abs_error[2], std::numbers::pi) << where;
    if (options.criterion == Criterion::iae) {
      EXPECT_LE(r.cost, T0 * static_cast<double>(n) * (2 * cap + std::numbers::pi) * (1 + 1e-12)) << where;
    }
  }
}

std::vector<CompiledScenario> paper_scenarios() {
  std::vector<CompiledScenario> out;
  for (const std::string& id : paper_scenario_ids()) out.emplace_back(builtin_scenario(id));
  return out;
}

TEST(RobustEvaluation, ThousandsOfRandomGainsOnEveryScenarioGiveSoundCosts) {
  const Bounds box = paper_bounds();
  std::mt19937_64 engine(2024);
  std::vector<ParameterVector> points;
  for (int i = 0; i < testing_support::sized_for_build(2000, 300); ++i) points.push_back(random_point(engine, box));
  // The box's corners too: all gains 0, all at their upper bounds, orders 0 and 1.
  for (unsigned corner = 0; corner < 32; ++corner) {
    ParameterVector p{};
    for (std::size_t j = 0; j < kParameterCount; ++j) p[j] = (corner >> j & 1u) ? box.upper[j] : box.lower[j];
    points.push_back(p);
  }
  const SimOptions options;
  for (const CompiledScenario& scenario : paper_scenarios()) {
    const std::vector<SimResult> results = simulate_batch(scenario, points, options);
    std::size_t diverged = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      expect_sound(results[i], scenario, options, points[i]);
      diverged += results[i].metrics.diverged ? 1 : 0;
      if (HasFatalFailure()) return;
    }
    // Both kinds are there, or the checks above would be vacuous.
    EXPECT_GT(diverged, points.size() / 10) << scenario.scenario().id;
    EXPECT_LT(diverged, points.size() - points.size() / 10) << scenario.scenario().id;
  }
}

TEST(RobustEvaluation, EveryCriterionAndOperatorGivesSoundCosts) {
  const Bounds box = paper_bounds();
  std::mt19937_64 engine(77);
  std::vector<ParameterVector> points;
  for (int i = 0; i < 150; ++i) points.push_back(random_point(engine, box));
  for (const Criterion criterion : {Criterion::ise, Criterion::itae, Criterion::itse}) {
    for (const FractionalMethod method : {FractionalMethod::gl_short, FractionalMethod::oustaloup}) {
      SimOptions options;
      options.criterion = criterion;
      options.fractional.method = method;
      options.fractional.memory_length = 50;
      for (const CompiledScenario& scenario : paper_scenarios()) {
        const std::vector<SimResult> results = simulate_batch(scenario, points, options);
        for (std::size_t i = 0; i < points.size(); ++i) {
          expect_sound(results[i], scenario, options, points[i]);
          if (HasFatalFailure()) return;
        }
      }
    }
  }
}

TEST(RobustEvaluation, TheDivergenceFlagMarksTheFirstSampleBeyondTheCap) {
  const Bounds box = paper_bounds();
  std::mt19937_64 engine(5);
  std::vector<ParameterVector> points;
  for (int i = 0; i < 100; ++i) points.push_back(random_point(engine, box));
  SimOptions options;
  options.record_trace = true;
  for (const CompiledScenario& scenario : paper_scenarios()) {
    const std::vector<SimResult> results = simulate_batch(scenario, points, options);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const SimResult& r = results[i];
      const auto expected_rows = r.metrics.diverged ? static_cast<std::size_t>(r.metrics.diverged_at_sample)
                                                    : scenario.sample_count();
      ASSERT_EQ(r.trace.size(), expected_rows) << scenario.scenario().id << " " << i;
      for (const TraceRow& row : r.trace) {
        ASSERT_LE(std::hypot(row.e_x, row.e_y), options.error_cap) << scenario.scenario().id << " t " << row.t;
        ASSERT_TRUE(std::isfinite(row.x) && std::isfinite(row.y) && std::isfinite(row.theta) &&
                    std::isfinite(row.tau_R) && std::isfinite(row.tau_L));
      }
    }
  }
}

TEST(RobustEvaluation, ADivergedRunCostsMoreThanTheConvergedRunBesideIt) {
  const Bounds box = paper_bounds();
  const SimOptions options;
  std::mt19937_64 engine(31);
  for (const CompiledScenario& scenario : paper_scenarios()) {
    int pairs = 0;
    while (pairs < testing_support::sized_for_build(12, 3)) {
      ParameterVector a = random_point(engine, box), b = random_point(engine, box);
      SimResult ra = simulate(scenario, Gains::from_vector(a), options);
      SimResult rb = simulate(scenario, Gains::from_vector(b), options);
      if (ra.metrics.diverged == rb.metrics.diverged) continue;
      if (ra.metrics.diverged) {
        std::swap(a, b);
        std::swap(ra, rb);
      }
      // a converges, b diverges: halve the segment until its ends are neighbouring doubles.
      for (int step = 0; step < 80; ++step) {
        ParameterVector middle{};
        for (std::size_t j = 0; j < kParameterCount; ++j) middle[j] = 0.5 * (a[j] + b[j]);
        if (middle == a || middle == b) break;
        SimResult rm = simulate(scenario, Gains::from_vector(middle), options);
        if (rm.metrics.diverged) {
          b = middle;
          rb = std::move(rm);
        } else {
          a = middle;
          ra = std::move(rm);
        }
      }
      double distance = 0.0;
      for (std::size_t j = 0; j < kParameterCount; ++j) distance = std::max(distance, std::abs(a[j] - b[j]));
      EXPECT_LT(distance, 1e-9) << scenario.scenario().id;
      EXPECT_GT(rb.cost, ra.cost) << scenario.scenario().id << ": diverged " << to_string(Gains::from_vector(b))
                                  << " beside converged " << to_string(Gains::from_vector(a));
      ++pairs;
    }
  }
}

}  // namespace
}  // namespace fopid
