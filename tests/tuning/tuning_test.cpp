// The tuning problem and job: batch evaluation, exact budgets, thread-count independence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "fopid/outputs/results.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::vector<Scenario> paper_scenarios() { return resolve_scenarios("all"); }

TEST(TuningProblem, BatchCostIsTheSumOfTheScenarioCostsInOrder) {
  TuningProblem problem(paper_scenarios(), {}, paper_bounds(), 10, 2);
  const std::vector<ParameterVector> points = {paper_optimal_gains().to_vector(),
                                               {10, 0.5, 5, 0.5, 0.5},
                                               paper_initial_gains().to_vector()};
  std::vector<double> costs(points.size());
  problem.evaluate(points, costs);
  for (std::size_t i = 0; i < points.size(); ++i) {
    double expected = 0.0;
    for (const Scenario& s : paper_scenarios()) {
      expected += simulate(CompiledScenario(s), Gains::from_vector(points[i]), {}).cost;
    }
    EXPECT_EQ(costs[i], expected) << i;
  }
  EXPECT_EQ(problem.evaluations(), 3);
  const auto best = std::min_element(costs.begin(), costs.end()) - costs.begin();
  EXPECT_EQ(problem.best_point(), points[static_cast<std::size_t>(best)]);
  EXPECT_EQ(problem.best_cost(), costs[static_cast<std::size_t>(best)]);
  const std::vector<ParameterVector> too_many(8, points[0]);
  std::vector<double> too_many_costs(8);
  EXPECT_THROW(problem.evaluate(too_many, too_many_costs), std::logic_error);  // 3 + 8 > budget 10
  EXPECT_THROW(problem.evaluate(ParameterVector{21, 0, 0, 0, 0}), std::logic_error);  // outside
}

TEST(TuningProblem, ThreadCountDoesNotChangeAnyCost) {
  std::vector<ParameterVector> points;
  for (int i = 0; i < 13; ++i) points.push_back({1.5 * i, 0.3 * i, 0.7 * i, 0.07 * i, 0.9 - 0.05 * i});
  std::vector<double> one(points.size()), two(points.size());
  TuningProblem p1(paper_scenarios(), {}, paper_bounds(), 100, 1);
  TuningProblem p2(paper_scenarios(), {}, paper_bounds(), 100, 2);
  p1.evaluate(points, one);
  p2.evaluate(points, two);
  EXPECT_EQ(one, two);
}

TuneJob small_job(int threads, std::vector<std::string> optimizers, std::int64_t budget) {
  TuneJob job;
  job.scenarios = paper_scenarios();
  job.run.budget = budget;
  job.run.seed = 5;
  job.optimizers = std::move(optimizers);
  job.threads = threads;
  return job;
}

using testing_support::repeatable_part;  // the result without what depends on how the run was executed

// The five scenarios, cut short: a lone candidate's scenarios still spread over the threads.
TuneJob short_job(int threads, std::vector<std::string> optimizers, std::int64_t budget) {
  TuneJob job = small_job(threads, std::move(optimizers), budget);
  job.scenarios = testing_support::shortened_scenarios("all");
  return job;
}

TEST(TuneJob, SameSeedGivesTheSameResultWithOneAndTwoThreads) {
  const TuneJob job1 = short_job(1, {"ea", "crs2", "isres"}, 240);
  const TuneJob job2 = short_job(2, {"ea", "crs2", "isres"}, 240);
  const nlohmann::json a = tune_result_json(job1, run_tune_job(job1), "a");
  const nlohmann::json b = tune_result_json(job2, run_tune_job(job2), "b");
  EXPECT_EQ(repeatable_part(a).dump(), repeatable_part(b).dump());
  EXPECT_NE(a["threads"], b["threads"]);
}

TEST(TuneJob, EveryOptimiserSpendsExactlyTheBudget) {
  for (std::int64_t budget : {1, 57, 301}) {
    const TuneJob job = short_job(2, {"ea", "crs2", "isres", "esch"}, budget);
    const TuneOutcome outcome = run_tune_job(job);
    ASSERT_EQ(outcome.runs.size(), 4u);
    for (const OptimizerRun& run : outcome.runs) {
      EXPECT_EQ(run.result.evaluations, budget) << run.result.optimizer;
      EXPECT_EQ(run.result.history.back().evaluation, budget) << run.result.optimizer;
      EXPECT_TRUE(job.bounds.contains(run.result.best_point));
    }
  }
}

TEST(TuneJob, TheEaImprovesOnTheInitialValuesAndReportsThePaperRow) {
  const TuneJob job = small_job(2, {"ea"}, 400);
  const TuneOutcome outcome = run_tune_job(job);
  ASSERT_EQ(outcome.runs.size(), 1u);
  // The paper's initial values diverge (cost ~6771); the EA gets below the paper's optimum.
  EXPECT_GT(outcome.initial_cost, 1000);
  EXPECT_LT(outcome.runs[0].result.best_cost, outcome.paper_cost);
  double total = 0;
  for (const SimResult& r : outcome.runs[0].scenarios) total += r.cost;
  EXPECT_EQ(total, outcome.runs[0].result.best_cost);  // re-simulated optimum = search's value
  const std::string table = tune_markdown(job, outcome);
  EXPECT_THAT(table, HasSubstr("| Initial value | 1 | 1 | 1 | 0.7 | 0.1 |"));
  EXPECT_THAT(table, HasSubstr("| Optimal value (ea) |"));
  EXPECT_THAT(table, HasSubstr("| Paper's optimum | 5.7632 | 0.005596 | 3.296 | 0.893 | 0.394 |"));
}

TEST(TuneJob, RejectsAnInitialPointOutsideTheBounds) {
  TuneJob job = small_job(1, {"ea"}, 10);
  job.run.initial = {25, 1, 1, 0.7, 0.1};
  EXPECT_THAT([&] { job.validate(); }, ThrowsMessage<InputError>(HasSubstr(
                                           "RunOptions::initial Kp = 25: must lie inside the bounds [0, 20]")));
}

TEST(TuneJob, StartsFromThePapersProblemAndNamesItsFieldsInMessages) {
  const TuneJob job;
  EXPECT_EQ(job.bounds.lower, paper_bounds().lower);
  EXPECT_EQ(job.bounds.upper, paper_bounds().upper);
  EXPECT_EQ(job.run.initial, paper_initial_gains().to_vector());
  TuneJob bad = small_job(1, {"ea"}, 10);
  bad.optimizers = {"ea", "PSO"};
  EXPECT_THAT([&] { bad.validate(); },
              ThrowsMessage<InputError>(HasSubstr("TuneJob::optimizers = \"PSO\": unknown optimiser")));
  bad.optimizers = {"ea"};
  bad.bounds.lower[0] = 30;
  EXPECT_THAT([&] { bad.validate(); }, ThrowsMessage<InputError>(HasSubstr(
                                           "TuneJob::bounds Kp=30:20: lower bound 30 > upper bound 20")));
}

// One rule for every thread count: [0, 1024], 0 meaning one thread per core.
TEST(ThreadCount, OneRuleForTheJobTheProblemAndTheEvalSession) {
  EXPECT_EQ(resolve_thread_count(3, "x"), 3);
  EXPECT_EQ(resolve_thread_count(kMaxThreads, "x"), kMaxThreads);
  EXPECT_GE(resolve_thread_count(0, "x"), 1);
  EXPECT_LE(resolve_thread_count(0, "x"), kMaxThreads);
  EXPECT_THAT([] { resolve_thread_count(-1, "X::threads"); },
              ThrowsMessage<InputError>(HasSubstr("X::threads = -1: must be in [0, 1024] (0: all cores)")));
  EXPECT_THROW(resolve_thread_count(kMaxThreads + 1, "x"), InputError);
  TuneJob job = small_job(-1, {"ea"}, 10);
  EXPECT_THAT([&] { job.validate(); }, ThrowsMessage<InputError>(HasSubstr("TuneJob::threads = -1")));
  EXPECT_THAT([] { TuningProblem(paper_scenarios(), {}, paper_bounds(), 10, 2000); },
              ThrowsMessage<InputError>(HasSubstr("TuningProblem::threads = 2000")));
  const TuningProblem all_cores(paper_scenarios(), {}, paper_bounds(), 10, 0);
  EXPECT_EQ(all_cores.threads(), resolve_thread_count(0, "x"));
  // The job records the threads it ran on, not the 0 it was given.
  job.threads = 0;
  job.run.budget = 1;
  EXPECT_EQ(run_tune_job(job).threads, resolve_thread_count(0, "x"));
}

TEST(Bounds, OverridesAndTheirErrors) {
  Bounds b = paper_bounds();
  b.apply_overrides("Kp=0:30, a=0.5:1", "--bounds");
  EXPECT_EQ(b.upper[0], 30);
  EXPECT_EQ(b.lower[3], 0.5);
  EXPECT_EQ(b.upper[2], 10);  // unchanged
  EXPECT_THAT([&] { b.apply_overrides("Kp=5:1", "--bounds"); },
              ThrowsMessage<InputError>(HasSubstr("--bounds Kp=5:1: lower bound 5 > upper bound 1")));
  EXPECT_EQ(b.lower[0], 0);  // a bad override changes nothing
  EXPECT_THAT([&] { b.apply_overrides("Kx=0:1", "B"); },
              ThrowsMessage<InputError>(HasSubstr("B: unknown parameter \"Kx\"")));
  EXPECT_THAT([&] { b.apply_overrides("Kp=0", "B"); }, ThrowsMessage<InputError>(HasSubstr("expected LOW:HIGH")));
  EXPECT_THAT([&] { b.apply_overrides("b=0:3", "B"); },
              ThrowsMessage<InputError>(HasSubstr("B b=0:3: orders must lie in [0, 2]")));
  EXPECT_THAT([&] { b.apply_overrides("Kd=-1:3", "B"); },
              ThrowsMessage<InputError>(HasSubstr("B Kd=-1:3: gains must be >= 0")));
}

// Bounds and gains to simulate follow one parameter rule.
TEST(ParameterRule, BoundsAndSimulationGainsShareIt) {
  EXPECT_EQ(parameter_rule_error(0, 0.0), "");
  EXPECT_EQ(parameter_rule_error(0, -0.5), "gains must be >= 0");
  EXPECT_EQ(parameter_rule_error(2, 1e300), "");
  EXPECT_EQ(parameter_rule_error(3, 2.0), "");
  EXPECT_EQ(parameter_rule_error(4, 2.5), "orders must lie in [0, 2]");
  EXPECT_EQ(parameter_rule_error(3, -0.1), "orders must lie in [0, 2]");
  EXPECT_EQ(parameter_rule_error(1, std::nan("")), "must be a finite number");
  Gains g{1, 1, 1, 1, 2.5};
  EXPECT_THAT([&] { check_simulation_gains(g, "G"); },
              ThrowsMessage<InputError>(HasSubstr("G b = 2.5: orders must lie in [0, 2]")));
  Bounds b = paper_bounds();
  b.upper[4] = 2.5;
  EXPECT_THAT([&] { b.validate("B"); },
              ThrowsMessage<InputError>(HasSubstr("B b=0:2.5: orders must lie in [0, 2]")));
}

}  // namespace
}  // namespace fopid
