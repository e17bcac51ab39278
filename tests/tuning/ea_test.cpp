#include "fopid/tuning/optimizers/ea.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_problems.hpp"

#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid {
namespace {

using testing_support::edge_optimum;
using testing_support::options_with;
using testing_support::RecordingProblem;
using testing_support::rosenbrock;
using testing_support::shifted_sphere;
using testing_support::StoppingObserver;

RunResult run_ea(RecordingProblem& problem, const RunOptions& options,
                 RunObserver* observer = nullptr) {
  return EvolutionaryOptimizer().run(problem, options, observer);
}

TEST(Ea, ReachesTheMinimumOfAShiftedSphereWithin4000Evaluations) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RecordingProblem problem(paper_bounds(), 4000, shifted_sphere);
    const RunResult result = run_ea(problem, options_with(4000, seed));
    EXPECT_LT(result.best_cost, 1e-12) << "seed " << seed;
  }
}

// Seed 2's population of 15 first converges in the 5-D Rosenbrock function's local minimum
// (cost 3.93): without restarts it stays there; a restart takes it out, though not all the way
// down within the budget.
TEST(Ea, ReachesTheRosenbrockMinimumWithin4000Evaluations) {
  for (const std::uint64_t seed : {1, 3, 4, 5, 6}) {
    RecordingProblem problem(paper_bounds(), 4000, rosenbrock);
    const RunResult result = run_ea(problem, options_with(4000, seed));
    EXPECT_LT(result.best_cost, 1e-3) << "seed " << seed;
  }
  RecordingProblem restarted(paper_bounds(), 4000, rosenbrock);
  EXPECT_LT(run_ea(restarted, options_with(4000, 2)).best_cost, 1.0);
  EaSettings never;
  never.restart_tolerance = 0.0;
  RecordingProblem trapped(paper_bounds(), 4000, rosenbrock);
  EXPECT_GT(EvolutionaryOptimizer(never).run(trapped, options_with(4000, 2)).best_cost, 3.9);
}

// Near a bound of 0 the doubles are so dense that Kd = 1e-30 and Kd = 0 cost the same here, so
// that edge is checked to 1e-12; the repair must still have put points exactly on it.
TEST(Ea, FindsAMinimumOnTheBoxEdges) {
  const Bounds box = paper_bounds();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RecordingProblem problem(box, 4000, edge_optimum);
    const RunResult result = run_ea(problem, options_with(4000, seed));
    EXPECT_LT(result.best_cost, 1e-12) << "seed " << seed;
    EXPECT_EQ(result.best_point[0], box.upper[0]) << "seed " << seed;
    EXPECT_EQ(result.best_point[4], box.upper[4]) << "seed " << seed;
    EXPECT_LT(result.best_point[2], 1e-12) << "seed " << seed;
    const auto on_lower_edge = std::count_if(problem.points.begin(), problem.points.end(),
                                             [&](const ParameterVector& p) { return p[2] == 0.0; });
    EXPECT_GT(on_lower_edge, 0) << "seed " << seed;
  }
}

TEST(Ea, SpendsExactlyTheBudgetAlsoWhenItIsNoMultipleOfThePopulation) {
  for (const std::int64_t budget : {1, 7, 14, 15, 16, 19, 20, 21, 39, 40, 41, 4001}) {
    RecordingProblem problem(paper_bounds(), budget, shifted_sphere);
    const RunResult result = run_ea(problem, options_with(budget, 3));
    EXPECT_EQ(problem.evaluations(), budget);
    EXPECT_EQ(static_cast<std::int64_t>(problem.points.size()), budget);
    EXPECT_EQ(result.evaluations, budget);
    EXPECT_EQ(result.stop_reason, StopReason::budget_spent);
    EXPECT_EQ(result.stop_message, "spent the budget of " + std::to_string(budget) + " evaluations");
    EXPECT_TRUE(result.details.empty()) << "the EA has no optimiser-specific details";
    ASSERT_FALSE(result.generations.empty());
    EXPECT_EQ(result.generations.back().evaluations, budget);
    ASSERT_FALSE(result.history.empty());
    EXPECT_EQ(result.history.back().evaluation, budget);
    EXPECT_EQ(result.history.back().best_cost, result.best_cost);
  }
}

TEST(Ea, EvaluatesOnlyPointsInsideTheBounds) {
  Bounds narrow = paper_bounds();
  narrow.lower = {2, 0.5, 1, 0.2, 0.3};
  narrow.upper = {6, 0.5, 4, 0.6, 0.35};  // Ki fixed; the minimum lies on the upper edges
  RecordingProblem problem(narrow, 2000, edge_optimum);
  run_ea(problem, options_with(2000, 5));
  ASSERT_EQ(problem.points.size(), 2000u);
  for (const ParameterVector& p : problem.points) EXPECT_TRUE(narrow.contains(p));
}

TEST(Ea, KeepsEveryPointOnBoundsThatFixEveryParameter) {
  Bounds fixed;
  fixed.lower = fixed.upper = {5, 0.1, 3, 0.9, 0.4};
  RecordingProblem problem(fixed, 100, shifted_sphere);
  const RunResult result = run_ea(problem, options_with(100, 1));
  EXPECT_EQ(result.evaluations, 100);
  for (const ParameterVector& p : problem.points) EXPECT_EQ(p, fixed.lower);
}

TEST(Ea, EvaluatesEachGenerationAsOneBatch) {
  RecordingProblem problem(paper_bounds(), 1000, rosenbrock);
  const RunResult result = run_ea(problem, options_with(1000, 2));
  ASSERT_EQ(problem.batch_sizes.size(), result.generations.size());
  EXPECT_EQ(problem.batch_sizes.front(), 3 * kParameterCount);
  std::int64_t evaluations = 0;
  for (std::size_t g = 0; g < result.generations.size(); ++g) {
    const GenerationStats& stats = result.generations[g];
    evaluations += static_cast<std::int64_t>(problem.batch_sizes[g]);
    EXPECT_EQ(stats.generation, static_cast<std::int64_t>(g));
    EXPECT_EQ(stats.evaluations, evaluations);
    EXPECT_LE(stats.best, stats.median);
    EXPECT_LE(stats.median, stats.worst);
    if (g > 0) {
      EXPECT_LE(stats.best, result.generations[g - 1].best);
      // The population shrinks (this run never converges so far that it restarts).
      EXPECT_LE(problem.batch_sizes[g], problem.batch_sizes[g - 1]);
    }
  }
  EXPECT_LE(problem.batch_sizes.back(), 5u) << "the population ends near its final size, 4";
}

TEST(Ea, GenerationStatsDescribeTheBatch) {
  RecordingProblem problem(paper_bounds(), 14, shifted_sphere);
  const RunResult result = run_ea(problem, options_with(14, 4));
  ASSERT_EQ(result.generations.size(), 1u);
  std::vector<double> costs = problem.costs;
  ASSERT_EQ(costs.size(), 14u);
  std::sort(costs.begin(), costs.end());
  EXPECT_EQ(result.generations[0].best, costs.front());
  EXPECT_EQ(result.generations[0].worst, costs.back());
  EXPECT_EQ(result.generations[0].median, 0.5 * (costs[6] + costs[7]));
}

// Costs that cannot tell the members apart: every generation after the first finds the
// population converged and restarts: the best member (the first of equal costs, here the
// initial point) and 14 points never seen before.
TEST(Ea, RestartsWhenThePopulationsCostsNoLongerDiffer) {
  RecordingProblem problem(paper_bounds(), 15 * 6, [](const ParameterVector&) { return 2.0; });
  run_ea(problem, options_with(15 * 6, 3));
  EXPECT_EQ(problem.batch_sizes, std::vector<std::size_t>(6, 15));
  for (std::size_t i = 15; i < problem.points.size(); ++i) {
    if (i % 15 == 0) {
      EXPECT_EQ(problem.points[i], problem.points[0]) << i;
      continue;
    }
    for (std::size_t k = 0; k < i; ++k) ASSERT_NE(problem.points[i], problem.points[k]) << i;
  }
  // Without restarts the same run evolves its one population, which shrinks.
  RecordingProblem evolving(paper_bounds(), 15 * 6, [](const ParameterVector&) { return 2.0; });
  EaSettings never;
  never.restart_tolerance = 0.0;
  EvolutionaryOptimizer(never).run(evolving, options_with(15 * 6, 3));
  EXPECT_EQ(evolving.batch_sizes.front(), 15u);
  EXPECT_LT(evolving.batch_sizes.back(), 15u);
}

// A restart's population is drawn afresh (the archive emptied, the memory as at the start) and
// the linear reduction then runs from the initial size at the restart to 4 at the budget: a
// reduction from the run's start would already be one member smaller in the next generation.
TEST(Ea, ARestartRunsThePopulationReductionFromItself) {
  int calls = 0;
  RecordingProblem problem(paper_bounds(), 400, [&](const ParameterVector& x) {
    return calls++ < 15 ? 2.0 : shifted_sphere(x);
  });
  const EaSettings settings;
  EaState state = ea_initial_state(problem.bounds(), options_with(400, 7), settings);
  ea_step(state, problem, settings);  // generation 0: all members cost 2
  EXPECT_EQ(state.restart_evaluation, 0);
  ea_step(state, problem, settings);  // generation 1: the restart
  EXPECT_EQ(state.restart_evaluation, 15);
  EXPECT_EQ(state.population.size(), 15u);
  EXPECT_EQ(state.population[0], problem.points[0]) << "the best of equal costs: the first";
  EXPECT_TRUE(state.archive.empty());
  EXPECT_EQ(state.memory_F, std::vector<double>(settings.memory_size, 0.5));
  EXPECT_EQ(state.memory_CR, std::vector<double>(settings.memory_size, 0.5));
  EXPECT_EQ(state.memory_position, 0u);
  // After every later generation the population has the size of the reduction from the
  // restart; the test can tell: a reduction from evaluation 0 differs in some generation.
  const auto reduced = [](std::int64_t evaluations, std::int64_t from) {
    const double spent = static_cast<double>(evaluations - from) / static_cast<double>(400 - from);
    return std::max<std::size_t>(4, static_cast<std::size_t>(std::lround(15.0 - 11.0 * spent)));
  };
  bool differs_from_a_reduction_from_0 = false;
  while (problem.remaining() > 0) {
    ea_step(state, problem, settings);
    ASSERT_EQ(state.restart_evaluation, 15) << "no second restart on the sphere";
    EXPECT_EQ(state.population.size(), reduced(problem.evaluations(), 15)) << problem.evaluations();
    if (reduced(problem.evaluations(), 0) != reduced(problem.evaluations(), 15)) {
      differs_from_a_reduction_from_0 = true;
    }
  }
  EXPECT_TRUE(differs_from_a_reduction_from_0);
}

// The best point found before a restart stays the run's answer when the restart finds worse.
TEST(Ea, ARestartKeepsTheBestPointSoFar) {
  int calls = 0;
  RecordingProblem problem(paper_bounds(), 60, [&](const ParameterVector&) {
    return calls++ < 15 ? 1.0 : 5.0;  // generation 0 best, everything later worse
  });
  const RunResult result = run_ea(problem, options_with(60, 2));
  EXPECT_EQ(result.best_cost, 1.0);
  EXPECT_EQ(result.best_point, problem.points[0]);
  EXPECT_EQ(problem.batch_sizes, std::vector<std::size_t>(4, 15)) << "restarted each time";
}

TEST(Ea, PopulationOptionSetsTheFirstBatchSize) {
  RecordingProblem problem(paper_bounds(), 100, shifted_sphere);
  RunOptions options = options_with(100, 1);
  options.population = 12;
  run_ea(problem, options);
  EXPECT_EQ(problem.batch_sizes.front(), 12u);
}

TEST(Ea, SteppingTheStateByHandReproducesTheRun) {
  RecordingProblem whole(paper_bounds(), 700, rosenbrock);
  run_ea(whole, options_with(700, 9));

  RecordingProblem stepped(paper_bounds(), 700, rosenbrock);
  const EaSettings settings;
  EaState state = ea_initial_state(stepped.bounds(), options_with(700, 9), settings);
  while (stepped.remaining() > 0) ea_step(state, stepped, settings);
  EXPECT_EQ(whole.points, stepped.points);
  EXPECT_THROW(ea_step(state, stepped, settings), std::logic_error);
}

TEST(Ea, StopRequestEndsTheRunAfterTheCurrentGeneration) {
  RecordingProblem problem(paper_bounds(), 4000, shifted_sphere);
  StoppingObserver observer([](const Progress& progress) { return progress.evaluations >= 200; });
  const RunResult result = run_ea(problem, options_with(4000, 1), &observer);
  EXPECT_EQ(result.stop_reason, StopReason::interrupted);
  EXPECT_EQ(result.stop_message, "stopped on request after " + std::to_string(result.evaluations) +
                                     " of 4000 evaluations");
  EXPECT_GE(result.evaluations, 200);
  EXPECT_LT(result.evaluations, 300);
  // The stop came after the batch that crossed 200, before the next one.
  EXPECT_EQ(observer.batches.back().evaluations, result.evaluations);
  EXPECT_LT(observer.batches[observer.batches.size() - 2].evaluations, 200);
  EXPECT_EQ(result.generations.back().evaluations, result.evaluations);
  EXPECT_EQ(result.history.back().evaluation, result.evaluations);
}

TEST(Ea, RejectsBadOptionsAndAUsedProblem) {
  RecordingProblem problem(paper_bounds(), 10, shifted_sphere);
  RunOptions options = options_with(10, 1);
  options.population = 3;
  EXPECT_THAT([&] { run_ea(problem, options); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("RunOptions::population = 3")));
  run_ea(problem, options_with(10, 1));
  EXPECT_THROW(run_ea(problem, options_with(10, 1)), std::logic_error);
}

}  // namespace
}  // namespace fopid
