#include "fopid/tuning/optimizer_registry.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_problems.hpp"

namespace fopid {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

// Cost = distance of Kp from 3 over the paper's box; records every point.
testing_support::RecordingProblem kp_problem(std::int64_t budget) {
  return testing_support::RecordingProblem(
      paper_bounds(), budget, [](const ParameterVector& x) { return std::abs(x[0] - 3); });
}

TEST(OptimizerRegistry, ListsEveryOptimiserAndTheClassicFour) {
  EXPECT_THAT(optimizer_names(),
              testing::ElementsAre("ea", "crs2", "isres", "esch", "neldermead", "sbplx", "cmaes",
                                   "xnes", "pso", "sade", "de1220", "gaco", "nsga2", "random"));
  EXPECT_THAT(classic_optimizer_names(), testing::ElementsAre("ea", "crs2", "isres", "esch"));
}

TEST(OptimizerRegistry, EveryNameMakesAnOptimiserOfThatName) {
  for (const std::string& name : optimizer_names()) {
    const std::unique_ptr<Optimizer> optimizer = make_optimizer(name);
    ASSERT_NE(optimizer, nullptr);
    EXPECT_EQ(optimizer->name(), name);
  }
}

TEST(OptimizerRegistry, UnknownNameThrowsWithTheValidNames) {
  EXPECT_THAT([] { make_optimizer("foo"); },
              ThrowsMessage<InputError>(HasSubstr("optimizer = \"foo\": unknown optimiser "
                                                  "(expected one of: ea, crs2, isres, esch, neldermead, "
                                                  "sbplx, cmaes, xnes, pso, sade, de1220, gaco, "
                                                  "nsga2, random)")));
  EXPECT_THAT([] { make_optimizer("foo", "TuneJob::optimizers"); },
              ThrowsMessage<InputError>(HasSubstr("TuneJob::optimizers = \"foo\": unknown")));
  EXPECT_THROW(make_optimizer(""), InputError);
  EXPECT_THROW(make_optimizer("EA"), InputError);
}

TEST(OptimizerRegistry, EveryOptimiserSpendsExactlyTheBudgetInsideTheBounds) {
  for (const std::string& name : optimizer_names()) {
    for (const std::int64_t budget : {1, 7, 4001}) {
      auto problem = kp_problem(budget);
      RunOptions options;
      options.budget = budget;
      const RunResult result = make_optimizer(name)->run(problem, options);
      EXPECT_EQ(result.optimizer, name);
      EXPECT_EQ(result.evaluations, budget) << name;
      EXPECT_EQ(static_cast<std::int64_t>(problem.points.size()), budget) << name;
      EXPECT_EQ(result.stop_reason, StopReason::budget_spent) << name;
      for (const ParameterVector& p : problem.points) EXPECT_TRUE(problem.bounds().contains(p));
      EXPECT_GE(result.wall_seconds, 0.0);
    }
  }
}

TEST(OptimizerRegistry, EveryOptimiserRejectsAProblemThatIsNotFresh) {
  for (const std::string& name : optimizer_names()) {
    auto problem = kp_problem(10);
    problem.evaluate(ParameterVector{1, 1, 1, 0.5, 0.5});
    RunOptions options;
    options.budget = 10;
    EXPECT_THROW(make_optimizer(name)->run(problem, options), std::logic_error) << name;
  }
}

TEST(OptimizerRegistry, EveryOptimiserEvaluatesTheClampedInitialPointFirst) {
  for (const std::string& name : optimizer_names()) {
    testing_support::RecordingProblem problem(paper_bounds(), 60, testing_support::shifted_sphere);
    RunOptions options = testing_support::options_with(60, 1);
    options.initial = {25, 1, -1, 0.7, 0.1};
    make_optimizer(name)->run(problem, options);
    ASSERT_FALSE(problem.points.empty()) << name;
    EXPECT_EQ(problem.points.front(), (ParameterVector{20, 1, 0, 0.7, 0.1})) << name;
  }
}

// The local methods' first start is the seed's only from their first restart on (from the
// initial point they are deterministic): they run long enough on a sphere to restart.
TEST(OptimizerRegistry, EveryOptimiserGivesTheSameRunBitForBitForASeedAndAnotherForAnother) {
  for (const std::string& name : optimizer_names()) {
    const bool local = name == "neldermead" || name == "sbplx";
    const std::int64_t budget = local ? 3000 : 700;
    const testing_support::Function function = local ? testing_support::shifted_sphere : testing_support::rosenbrock;
    testing_support::RecordingProblem first(paper_bounds(), budget, function);
    testing_support::RecordingProblem second(paper_bounds(), budget, function);
    testing_support::RecordingProblem other(paper_bounds(), budget, function);
    const RunResult a = make_optimizer(name)->run(first, testing_support::options_with(budget, 17));
    const RunResult b = make_optimizer(name)->run(second, testing_support::options_with(budget, 17));
    make_optimizer(name)->run(other, testing_support::options_with(budget, 18));
    SCOPED_TRACE(name);
    testing_support::expect_same_run(a, b);
    EXPECT_EQ(a.details, b.details);
    EXPECT_EQ(first.points, second.points);
    EXPECT_EQ(first.costs, second.costs);
    EXPECT_EQ(first.batch_sizes, second.batch_sizes);
    EXPECT_EQ(first.points.front(), other.points.front());  // both start at the initial point
    EXPECT_NE(first.points, other.points);
  }
}

TEST(RunOptions, DefaultsAreValidAndKnowNothingOfThePaper) {
  const RunOptions options;
  EXPECT_NO_THROW(options.validate());
  EXPECT_EQ(options.budget, 4000);
  EXPECT_EQ(options.population, 0);
  EXPECT_FALSE(options.initial.has_value());
  // Without an initial point the search starts at the centre of the box.
  Bounds box;
  box.lower = {0, 1, 2, 0, 0.5};
  box.upper = {2, 1, 4, 1, 0.5};
  EXPECT_EQ(options.start_point(box), (ParameterVector{1, 1, 3, 0.5, 0.5}));
  const RunOptions paper = paper_run_options();
  EXPECT_EQ(paper.initial, paper_initial_gains().to_vector());
  EXPECT_EQ(paper.start_point(box), (ParameterVector{1, 1, 2, 0.7, 0.5}));  // clamped
}

TEST(RunOptions, BudgetMustLieBetweenOneAndTenMillion) {
  RunOptions options;
  options.budget = 0;
  EXPECT_THAT([&] { options.validate(); },
              ThrowsMessage<InputError>(HasSubstr("RunOptions::budget = 0: must be >= 1")));
  options.budget = -5;
  EXPECT_THAT([&] { options.validate(); },
              ThrowsMessage<InputError>(HasSubstr("RunOptions::budget = -5: must be >= 1")));
  options.budget = 10'000'001;
  EXPECT_THAT([&] { options.validate(); }, ThrowsMessage<InputError>(HasSubstr(
                                               "RunOptions::budget = 10000001: must be <= 10000000")));
  options.budget = 1;
  EXPECT_NO_THROW(options.validate());
  options.budget = 10'000'000;
  EXPECT_NO_THROW(options.validate());
}

TEST(RunOptions, PopulationIsZeroOrAtLeastFour) {
  RunOptions options;
  for (const int population : {-1, 1, 3}) {
    options.population = population;
    const std::string expected = "RunOptions::population = " + std::to_string(population) +
                                 ": must be 0 (the optimiser's default) or >= 4";
    EXPECT_THAT([&] { options.validate(); }, ThrowsMessage<InputError>(HasSubstr(expected)));
  }
  for (const int population : {0, 4, 500}) {
    options.population = population;
    EXPECT_NO_THROW(options.validate());
  }
}

TEST(RunOptions, InitialPointMustBeFinite) {
  RunOptions options = paper_run_options();
  (*options.initial)[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { options.validate(); }, ThrowsMessage<InputError>(HasSubstr(
                                               "RunOptions::initial Kd = nan: must be a finite number")));
}

TEST(RunResult, BriefReportIsOneLineWithTheEssentials) {
  RunResult result;
  result.optimizer = "isres";
  result.best_cost = 0.0123456789;
  result.evaluations = 4000;
  result.wall_seconds = 12.5;
  result.stop_reason = StopReason::budget_spent;
  const std::string report = result.brief_report();
  EXPECT_EQ(report, "isres: best cost 0.0123457 after 4000 evaluations in 12.5 s (budget)");
}

}  // namespace
}  // namespace fopid
