#include "fopid/tuning/optimizers/nlopt.hpp"

#include <algorithm>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_problems.hpp"

namespace fopid {
namespace {

using testing_support::options_with;
using testing_support::RecordingProblem;
using testing_support::shifted_sphere;
using testing_support::StoppingObserver;

NloptAlgorithm algorithm_named(const std::string& name) {
  if (name == "crs2") return NloptAlgorithm::crs2;
  if (name == "isres") return NloptAlgorithm::isres;
  return NloptAlgorithm::esch;
}

class NloptEach : public testing::TestWithParam<std::string> {
 protected:
  RunResult run(RecordingProblem& problem, const RunOptions& options,
                RunObserver* observer = nullptr) const {
    return NloptOptimizer(algorithm_named(GetParam())).run(problem, options, observer);
  }
};

INSTANTIATE_TEST_SUITE_P(Algorithms, NloptEach, testing::Values("crs2", "isres", "esch"));

TEST_P(NloptEach, IsNamedAfterItsAlgorithm) {
  EXPECT_EQ(NloptOptimizer(algorithm_named(GetParam())).name(), GetParam());
}

TEST_P(NloptEach, SpendsExactlyTheBudget) {
  for (const std::int64_t budget : {1, 7, 4001}) {
    RecordingProblem problem(paper_bounds(), budget, shifted_sphere);
    const RunResult result = run(problem, options_with(budget, 1));
    EXPECT_EQ(problem.evaluations(), budget);
    EXPECT_EQ(result.evaluations, budget);
    EXPECT_EQ(result.stop_reason, StopReason::budget_spent);
    EXPECT_EQ(NloptDetails::of(result).result_code, 5) << "NLOPT_MAXEVAL_REACHED";
    EXPECT_EQ(result.details, nlohmann::json::parse(
                                  R"({"nlopt_result": "maxeval_reached", "nlopt_result_code": 5})"));
    ASSERT_FALSE(result.history.empty());
    EXPECT_EQ(result.history.back().evaluation, budget);
  }
}

// The sphere's minimum 0 from an initial point at 0.79, where N points drawn at random reach
// about (1/(5.26 N))^(2/5) (the 5-ball around the minimum that one of them falls in: 0.02 for
// 4000, 0.01 for 20000): the bars take a search that converges. CRS2 reaches 1e-16 in 4000
// evaluations, ISRES 1e-8 in 20000; ESCH, an evolutionary strategy without a local step, 2e-6 in
// 20000 (measured, seeds 1-3: up to 1.4e-5), and needs 100 000 for about 1e-6.
TEST_P(NloptEach, ReachesTheMinimumOfASphere) {
  const std::int64_t budget = GetParam() == "crs2" ? 4000 : 20000;
  const double bar = GetParam() == "esch" ? 1e-4 : 1e-6;
  RecordingProblem problem(paper_bounds(), budget, shifted_sphere);
  const RunResult result = run(problem, options_with(budget, 1));
  EXPECT_LT(result.best_cost, bar);
  EXPECT_EQ(result.best_cost, problem.best_cost());
  EXPECT_EQ(result.best_point, problem.best_point());
}

TEST_P(NloptEach, EvaluatesOnlyPointsInsideTheBounds) {
  Bounds narrow = paper_bounds();
  narrow.lower = {2, 0.5, 1, 0.2, 0.3};
  narrow.upper = {6, 1.5, 4, 0.6, 0.35};
  RecordingProblem problem(narrow, 1000, shifted_sphere);
  run(problem, options_with(1000, 3));
  ASSERT_EQ(problem.points.size(), 1000u);
  for (const ParameterVector& p : problem.points) EXPECT_TRUE(narrow.contains(p));
}

TEST_P(NloptEach, GroupsEvaluationsInBlocksOfFifty) {
  RecordingProblem problem(paper_bounds(), 120, shifted_sphere);
  const RunResult result = run(problem, options_with(120, 1));
  ASSERT_EQ(result.generations.size(), 3u);
  EXPECT_EQ(result.generations[0].evaluations, 50);
  EXPECT_EQ(result.generations[1].evaluations, 100);
  EXPECT_EQ(result.generations[2].evaluations, 120);
  std::vector<double> first_block(problem.costs.begin(), problem.costs.begin() + 50);
  std::sort(first_block.begin(), first_block.end());
  EXPECT_EQ(result.generations[0].worst, first_block.back());
  EXPECT_EQ(result.generations[0].median, 0.5 * (first_block[24] + first_block[25]));
  EXPECT_EQ(result.generations[2].best, result.best_cost);
}

TEST_P(NloptEach, TellsTheObserverOfEveryPointAndEveryBlock) {
  RecordingProblem problem(paper_bounds(), 120, shifted_sphere);
  StoppingObserver observer;
  const RunResult result = run(problem, options_with(120, 1), &observer);
  EXPECT_EQ(observer.starts, std::vector<std::string>{GetParam()});
  EXPECT_EQ(observer.finished, std::vector<std::string>{GetParam()});
  ASSERT_EQ(observer.batches.size(), 120u);  // one point per batch
  for (std::size_t i = 0; i < observer.batches.size(); ++i) {
    EXPECT_EQ(observer.batches[i].evaluations, static_cast<std::int64_t>(i) + 1);
    EXPECT_EQ(observer.batches[i].budget, 120);
  }
  ASSERT_EQ(observer.generations.size(), result.generations.size());
  for (std::size_t g = 0; g < result.generations.size(); ++g) {
    EXPECT_EQ(observer.generations[g].evaluations, result.generations[g].evaluations);
    EXPECT_FALSE(observer.with_state[g]) << "NLopt's state cannot be saved";
  }
}

TEST_P(NloptEach, RecordsThePopulationItUses) {
  RunOptions options = options_with(50, 1);
  RecordingProblem problem(paper_bounds(), 50, shifted_sphere);
  const NloptOptimizer optimizer(algorithm_named(GetParam()));
  // NLopt's own defaults for five free parameters: 10 (n + 1), 20 (n + 1), 40 parents.
  const std::int64_t expected = GetParam() == "crs2" ? 60 : GetParam() == "isres" ? 120 : 40;
  EXPECT_EQ(run(problem, options).population, expected);
  options.population = 9;
  EXPECT_EQ(optimizer.population(options, paper_bounds()), 9);
  EXPECT_FALSE(optimizer.can_resume());
}

TEST(Nlopt, DefaultPopulationCountsOnlyTheFreeParameters) {
  Bounds partly = paper_bounds();
  partly.lower[1] = partly.upper[1] = 0.25;  // NLopt drops a fixed parameter
  const RunOptions options = options_with(50, 1);
  EXPECT_EQ(NloptOptimizer(NloptAlgorithm::crs2).population(options, partly), 50);
  EXPECT_EQ(NloptOptimizer(NloptAlgorithm::isres).population(options, partly), 100);
  EXPECT_EQ(NloptOptimizer(NloptAlgorithm::esch).population(options, partly), 40);
}

TEST(Nlopt, EndingsOfItsOwnAreClosedStopReasons) {
  EXPECT_EQ(nlopt_search_end(4, "").reason, StopReason::converged);  // NLOPT_XTOL_REACHED
  EXPECT_EQ(nlopt_search_end(4, "").message, "NLopt returned xtol_reached without a new evaluation");
  EXPECT_EQ(nlopt_search_end(-4, "").reason, StopReason::roundoff_limited);
  EXPECT_EQ(nlopt_search_end(-3, "").reason, StopReason::out_of_memory);
  EXPECT_EQ(nlopt_search_end(-1, "bad luck").reason, StopReason::failed);
  EXPECT_EQ(nlopt_search_end(-1, "bad luck").message, "NLopt: bad luck");
  EXPECT_EQ(nlopt_search_end(-5, "").message, "NLopt: forced_stop");
  EXPECT_EQ(nlopt_result_code_of("maxeval_reached"), 5);
  EXPECT_EQ(nlopt_result_code_of("budget"), std::nullopt);
  EXPECT_EQ(NloptDetails{1000}.result_name(), "unknown");
}

TEST(Nlopt, DetailsOfARunWithoutThemAreALogicError) {
  RunResult ea_run;
  ea_run.optimizer = "ea";
  EXPECT_THROW(NloptDetails::of(ea_run), std::logic_error);
}

TEST_P(NloptEach, SpendsTheBudgetWhenEveryBoundIsFixed) {
  Bounds fixed;
  fixed.lower = fixed.upper = {5, 0.1, 3, 0.9, 0.4};
  RecordingProblem problem(fixed, 30, shifted_sphere);
  const RunResult result = run(problem, options_with(30, 1));
  EXPECT_EQ(result.evaluations, 30);
  EXPECT_EQ(result.stop_reason, StopReason::budget_spent);
  for (const ParameterVector& p : problem.points) EXPECT_EQ(p, fixed.lower);
}

TEST_P(NloptEach, SpendsTheBudgetWhenSomeBoundsAreFixed) {
  Bounds partly = paper_bounds();
  partly.lower[1] = partly.upper[1] = 0.25;
  RecordingProblem problem(partly, 333, shifted_sphere);
  const RunResult result = run(problem, options_with(333, 1));
  EXPECT_EQ(result.evaluations, 333);
  for (const ParameterVector& p : problem.points) EXPECT_EQ(p[1], 0.25);
}

TEST_P(NloptEach, StopRequestInterruptsTheRun) {
  RecordingProblem problem(paper_bounds(), 4000, shifted_sphere);
  StoppingObserver observer([](const Progress& progress) { return progress.evaluations == 100; });
  const RunResult result = run(problem, options_with(4000, 1), &observer);
  EXPECT_EQ(result.stop_reason, StopReason::interrupted);
  EXPECT_EQ(result.evaluations, 100);
  EXPECT_EQ(NloptDetails::of(result).result_code, -5) << "NLOPT_FORCED_STOP";
  EXPECT_EQ(NloptDetails::of(result).result_name(), "forced_stop");
  EXPECT_EQ(result.history.back().evaluation, 100);
}

TEST_P(NloptEach, ErrorsOfTheProblemPassThroughUnchanged) {
  RecordingProblem problem(paper_bounds(), 100, [](const ParameterVector& x) -> double {
    if (x[0] > 10) throw InputError("scenario.json: simulated failure");
    return x[0];
  });
  RunOptions options = options_with(100, 1);
  options.initial = {15, 1, 1, 0.7, 0.1};
  EXPECT_THAT([&] { run(problem, options); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("simulated failure")));
}

TEST_P(NloptEach, AcceptsAPopulationOfTheDimensionPlusOne) {
  RecordingProblem problem(paper_bounds(), 200, shifted_sphere);
  RunOptions options = options_with(200, 1);
  options.population = 6;
  const RunResult result = run(problem, options);
  EXPECT_EQ(result.evaluations, 200);
}

TEST(Nlopt, Crs2RejectsAPopulationSmallerThanASimplex) {
  RecordingProblem problem(paper_bounds(), 100, shifted_sphere);
  RunOptions options = options_with(100, 1);
  options.population = 4;
  EXPECT_THAT([&] { NloptOptimizer(NloptAlgorithm::crs2).run(problem, options); },
              testing::ThrowsMessage<InputError>(
                  testing::AllOf(testing::HasSubstr("crs2"),
                                 testing::HasSubstr("RunOptions::population = 4"),
                                 testing::HasSubstr("population 4 should be >= dimension + 1"))));
}

}  // namespace
}  // namespace fopid
