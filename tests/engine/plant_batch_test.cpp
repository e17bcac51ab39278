// The plant problem on the engine: PlantTuningProblem's batches (nominal, training draws,
// held-out draws, constraints) as WorkBatch items run by a BatchEvaluator. The costs through
// threads (1 or 3), through items rebuilt on another problem from their description (what an
// MPI worker does: LoopbackEvaluator), and those of the runs one at a time (simulate_siso summed
// in task order, the loop analysis of each candidate) are the same bits; a plant's results travel
// as numbers without rounding.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "engine/batch_kind.hpp"
#include "engine/lane_batch.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/sim/lane_loop.hpp"
#include "fopid/tuning/eval_protocol.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "support/loopback_evaluator.hpp"

namespace fopid {
namespace {

using testing_support::LoopbackEvaluator;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// The lag with dead time on both tasks, on a short horizon (the mechanism does not depend on it).
std::vector<SisoScenario> tasks() {
  const SisoPlant plant = parse_siso_plant("exp(-0.5*s)/(s+1)^2", "test");
  return {make_siso_scenario(plant, SisoTask::setpoint, 8.0, 0.05), make_siso_scenario(plant, SisoTask::load, 8.0, 0.05)};
}

SisoOptions pi_options() {
  SisoOptions options;
  options.controller.form = SisoControllerForm::fopid;
  return options;
}

// Stable, oscillating and diverging candidates mixed, so that some lanes stop early.
std::vector<ParameterVector> candidates(std::size_t count) {
  std::vector<ParameterVector> out;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = static_cast<double>(i);
    out.push_back(i % 5 == 4 ? ParameterVector{9.0 + x, 8.0, 0.0, 1.0, 1.0}
                             : ParameterVector{0.3 + 0.1 * x, 0.2 + 0.05 * x, 0.1 * x, 0.8 + 0.02 * x, 1.0 + 0.01 * x});
  }
  return out;
}

Bounds box() { return {{0, 0, 0, 0.5, 0.5}, {40, 10, 5, 1.5, 1.5}}; }

PlantRobustSettings robust_settings() {
  PlantRobustSettings r;
  r.uncertainty = parse_plant_uncertainty("K=0.3,L=0.4", tasks().front().plant.transfer, "test");
  r.grid.horizon_s = 8.0;
  r.samples = 5;
  r.risk = parse_risk("cvar:0.8", "test");
  r.validation_draws = 11;
  r.draw_seed = 7;
  return r;
}

std::vector<double> costs_of(PlantTuningProblem& problem, const std::vector<ParameterVector>& points) {
  std::vector<double> costs(points.size());
  problem.evaluate(points, costs);
  return costs;
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(bits(a[i]), bits(b[i])) << what << ", candidate " << i;
}

TEST(PlantBatch, SisoResultsTravelAsNumbersBitForBit) {
  const CompiledSisoScenario setpoint(tasks()[0]), load(tasks()[1]);
  int diverged = 0, settled = 0, overshoot = 0;
  for (const CompiledSisoScenario* s : {&setpoint, &load}) {
    for (const ParameterVector& g : candidates(10)) {
      const SisoResult r = simulate_siso(*s, g, pi_options());
      std::vector<double> numbers(kSisoMetricNumbers, -1.0);
      write_siso_metrics(r, numbers);
      const SisoResult back = read_siso_metrics(numbers);
      EXPECT_EQ(siso_metrics_to_json(back.metrics, back.cost).dump(), siso_metrics_to_json(r.metrics, r.cost).dump());
      EXPECT_EQ(bits(back.cost), bits(r.cost));
      EXPECT_EQ(bits(back.metrics.effort), bits(r.metrics.effort));
      EXPECT_EQ(back.metrics.overshoot_percent.has_value(), r.metrics.overshoot_percent.has_value());
      diverged += r.metrics.diverged ? 1 : 0;
      settled += r.metrics.settling_time_s ? 1 : 0;
      overshoot += r.metrics.overshoot_percent ? 1 : 0;
    }
  }
  EXPECT_GT(diverged, 0) << "a diverging run is covered";
  EXPECT_GT(settled, 0) << "a settling time is covered";
  EXPECT_GT(overshoot, 0) << "an overshoot is covered";
}

TEST(PlantBatch, NominalCostsAreTheSingleRunsSummedForAnyEvaluator) {
  const std::vector<ParameterVector> points = candidates(19);
  const PlantTuningProblem worker(tasks(), pi_options(), Bounds{}, 0, 1, PlantConstraints{});
  LoopbackEvaluator loopback(worker);
  PlantTuningProblem via_loopback(tasks(), pi_options(), box(), 100, 1, PlantConstraints{}, std::nullopt, &loopback);
  PlantTuningProblem one(tasks(), pi_options(), box(), 100, 1, PlantConstraints{});
  PlantTuningProblem three(tasks(), pi_options(), box(), 100, 3, PlantConstraints{});
  EXPECT_EQ(via_loopback.ranks(), 2);
  EXPECT_EQ(three.ranks(), 1);
  const std::vector<double> a = costs_of(one, points);
  expect_same_bits(costs_of(three, points), a, "3 threads");
  expect_same_bits(costs_of(via_loopback, points), a, "rebuilt elsewhere");
  // 19 candidates: groups of 8, 8 and 3, on each of the 2 tasks.
  EXPECT_EQ(loopback.items(), 6u);
  std::vector<double> single;
  for (const ParameterVector& p : points) {
    double cost = 0.0;
    for (const SisoResult& r : one.simulate(p)) cost += r.cost;  // one run at a time, in task order
    single.push_back(cost);
  }
  expect_same_bits(a, single, "the single runs");
}

TEST(PlantBatch, EvalAnswersThroughTheProblemsBatchAsOnAnotherRank) {
  const std::vector<ParameterVector> points = candidates(11);
  const PlantTuningProblem worker(tasks(), pi_options(), Bounds{}, 0, 1, PlantConstraints{});
  LoopbackEvaluator loopback(worker);
  const PlantEvalSession here(tasks(), pi_options(), 2);
  const PlantEvalSession elsewhere(tasks(), pi_options(), 1, &loopback);
  PlantTuningProblem problem(tasks(), pi_options(), box(), 100, 1, PlantConstraints{});
  const std::vector<double> tuned = costs_of(problem, points);
  const std::vector<CandidateCost> a = here.evaluate(points), b = elsewhere.evaluate(points);
  ASSERT_EQ(a.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(bits(a[i].cost), bits(tuned[i])) << i;
    EXPECT_EQ(bits(b[i].cost), bits(tuned[i])) << i;
    EXPECT_EQ(a[i].diverged, b[i].diverged) << i;
    const std::vector<SisoResult> runs = problem.simulate(points[i]);
    ASSERT_EQ(a[i].scenario_costs.size(), 2u);
    for (std::size_t t = 0; t < 2; ++t) {
      EXPECT_EQ(bits(a[i].scenario_costs[t]), bits(runs[t].cost)) << i;
      EXPECT_EQ(bits(b[i].scenario_costs[t]), bits(runs[t].cost)) << i;
    }
    EXPECT_EQ(a[i].diverged, runs[0].metrics.diverged || runs[1].metrics.diverged) << i;
  }
  EXPECT_GT(loopback.items(), 0u);
}

TEST(PlantBatch, RobustCostsAreTheRiskOfTheDrawCostsForAnyEvaluator) {
  const std::vector<ParameterVector> points = candidates(10);
  const PlantTuningProblem worker(tasks(), pi_options(), Bounds{}, 0, 1, PlantConstraints{}, robust_settings());
  LoopbackEvaluator loopback(worker);
  PlantTuningProblem via_loopback(tasks(), pi_options(), box(), 100, 1, PlantConstraints{}, robust_settings(),
                                  &loopback);
  PlantTuningProblem one(tasks(), pi_options(), box(), 100, 1, PlantConstraints{}, robust_settings());
  PlantTuningProblem three(tasks(), pi_options(), box(), 100, 3, PlantConstraints{}, robust_settings());
  const std::vector<double> a = costs_of(one, points);
  expect_same_bits(costs_of(three, points), a, "3 threads");
  expect_same_bits(costs_of(via_loopback, points), a, "rebuilt elsewhere");
  EXPECT_EQ(loopback.items(), 2u * 5u * 2u) << "2 groups × 5 draws × 2 tasks";
  for (std::size_t p = 0; p < points.size(); ++p) {
    // training_costs runs each draw's tasks one at a time: the risk of those is the cost.
    const std::vector<double> draws = one.training_costs(points[p]);
    ASSERT_EQ(draws.size(), 5u);
    EXPECT_EQ(bits(a[p]), bits(robust_settings().risk.of(draws))) << p;
  }
}

TEST(PlantBatch, HeldOutDrawsAreTheSameOnAnyEvaluator) {
  const PlantTuningProblem worker(tasks(), pi_options(), Bounds{}, 0, 1, PlantConstraints{}, robust_settings());
  LoopbackEvaluator loopback(worker);
  const PlantTuningProblem via_loopback(tasks(), pi_options(), box(), 100, 1, PlantConstraints{}, robust_settings(),
                                        &loopback);
  const PlantTuningProblem three(tasks(), pi_options(), box(), 100, 3, PlantConstraints{}, robust_settings());
  const ParameterVector gains = candidates(3)[2];
  const PlantValidation a = three.validate(gains), b = via_loopback.validate(gains);
  ASSERT_EQ(a.costs.size(), 11u);
  expect_same_bits(b.costs, a.costs, "held-out draws");
  EXPECT_EQ(b.diverged, a.diverged);
  EXPECT_EQ(loopback.items(), 11u * 2u) << "one candidate: one item a (draw, task)";
  // Held-out draws are not training draws: the stream differs.
  const std::vector<double> training = three.training_costs(gains);
  EXPECT_NE(bits(training[0]), bits(a.costs[0]));
}

TEST(PlantBatch, ConstraintViolationsAreTheLoopAnalysesForAnyEvaluator) {
  PlantConstraints constraints;
  constraints.max_sensitivity = 1.5;
  constraints.min_phase_margin_deg = 45.0;
  const std::vector<ParameterVector> points = candidates(7);
  const PlantTuningProblem worker(tasks(), pi_options(), Bounds{}, 0, 1, constraints);
  LoopbackEvaluator loopback(worker);
  PlantTuningProblem via_loopback(tasks(), pi_options(), box(), 100, 1, constraints, std::nullopt, &loopback);
  PlantTuningProblem two(tasks(), pi_options(), box(), 100, 2, constraints);
  PlantTuningProblem free(tasks(), pi_options(), box(), 100, 1, PlantConstraints{});
  const std::vector<double> a = costs_of(two, points);
  expect_same_bits(costs_of(via_loopback, points), a, "rebuilt elsewhere");
  const std::vector<double> unconstrained = costs_of(free, points);
  int infeasible = 0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const PlantLoopAnalysis loop = analyze_plant_loop(SisoController{pi_options().controller, points[p]},
                                                      tasks()[0].plant.transfer, 0.05, false, 25, false);
    const double violation = plant_constraint_violation(constraints, loop.continuous);
    if (violation > 0.0) {
      ++infeasible;
      EXPECT_EQ(bits(a[p]), bits(two.ceiling() + 1.0 + violation)) << p;
    } else {
      EXPECT_EQ(bits(a[p]), bits(unconstrained[p])) << p;
    }
  }
  EXPECT_GT(infeasible, 0);
  EXPECT_LT(infeasible, 7) << "a feasible candidate is covered";
}

TEST(PlantBatch, RebuildRefusesWhatIsNoBatchOfTheProblem) {
  const PlantTuningProblem nominal(tasks(), pi_options(), Bounds{}, 0, 1, PlantConstraints{});
  const std::vector<double> gains = {1, 0.5, 0, 1, 1};
  const auto with_kind = [&](BatchKind kind, std::vector<double> header = {}) {
    std::vector<double> d = {static_cast<double>(kind)};
    d.insert(d.end(), header.begin(), header.end());
    d.insert(d.end(), gains.begin(), gains.end());
    return d;
  };
  EXPECT_THROW(nominal.rebuild(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(nominal.rebuild(with_kind(BatchKind::nominal)), std::invalid_argument) << "the robot's kind";
  EXPECT_THROW(nominal.rebuild(with_kind(BatchKind::plant_training)), std::invalid_argument) << "no draws";
  EXPECT_THROW(nominal.rebuild(std::vector<double>{static_cast<double>(BatchKind::plant_nominal), 1, 2}), std::invalid_argument);
  EXPECT_EQ(nominal.rebuild(with_kind(BatchKind::plant_nominal))->item_count(), 2u);
  const PlantTuningProblem robust(tasks(), pi_options(), Bounds{}, 0, 1, PlantConstraints{}, robust_settings());
  EXPECT_EQ(robust.rebuild(with_kind(BatchKind::plant_training))->item_count(), 10u);
  EXPECT_EQ(robust.rebuild(with_kind(BatchKind::plant_validation, {3, 4}))->item_count(), 8u);
  EXPECT_THROW(robust.rebuild(with_kind(BatchKind::plant_validation, {0.5, 4})), std::invalid_argument);
  EXPECT_THROW(robust.rebuild(with_kind(BatchKind::plant_validation, {0, 0})), std::invalid_argument);
}

}  // namespace
}  // namespace fopid
