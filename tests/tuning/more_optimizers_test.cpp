// The optimisers of issue 13 behind the Optimizer contract: NLopt's local neldermead and sbplx,
// pagmo's cmaes, xnes, pso, sade, de1220, gaco and nsga2, and the random baseline.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/multi_objective_problem.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/optimizers/random_search.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_problems.hpp"

namespace fopid {
namespace {

using testing_support::edge_optimum;
using testing_support::options_with;
using testing_support::RecordingProblem;
using testing_support::rosenbrock;
using testing_support::shifted_sphere;
using testing_support::StoppingObserver;

const std::vector<std::string> kNewOptimizers = {"neldermead", "sbplx", "cmaes", "xnes", "pso",
                                                 "sade",       "de1220", "gaco", "nsga2", "random"};

bool is_pagmo(const std::string& name) {
  return name != "neldermead" && name != "sbplx" && name != "random";
}

class EachNewOptimizer : public testing::TestWithParam<std::string> {
 protected:
  RunResult run(Problem& problem, const RunOptions& options, RunObserver* observer = nullptr) const {
    return make_optimizer(GetParam())->run(problem, options, observer);
  }
};

INSTANTIATE_TEST_SUITE_P(Optimizers, EachNewOptimizer, testing::ValuesIn(kNewOptimizers));

TEST_P(EachNewOptimizer, IsRegisteredUnderItsName) {
  EXPECT_EQ(make_optimizer(GetParam())->name(), GetParam());
  EXPECT_THAT(optimizer_names(), testing::Contains(GetParam()));
  EXPECT_FALSE(make_optimizer(GetParam())->can_resume());
}

TEST_P(EachNewOptimizer, SpendsExactlyTheBudgetAlsoWhenItIsNoMultipleOfThePopulation) {
  for (const std::int64_t budget : {1, 7, 41, 333, 4001}) {
    RecordingProblem problem(paper_bounds(), budget, shifted_sphere);
    const RunResult result = run(problem, options_with(budget, 1));
    EXPECT_EQ(result.evaluations, budget) << GetParam() << " budget " << budget;
    EXPECT_EQ(static_cast<std::int64_t>(problem.points.size()), budget) << GetParam();
    EXPECT_EQ(result.stop_reason, StopReason::budget_spent) << GetParam();
    ASSERT_FALSE(result.history.empty());
    EXPECT_EQ(result.history.back().evaluation, budget);
    ASSERT_FALSE(result.generations.empty());
    EXPECT_EQ(result.generations.back().evaluations, budget);
    for (const ParameterVector& p : problem.points) EXPECT_TRUE(problem.bounds().contains(p));
  }
}

TEST_P(EachNewOptimizer, StopRequestEndsTheRunAfterTheCurrentBatch) {
  RecordingProblem problem(paper_bounds(), 4000, shifted_sphere);
  StoppingObserver observer([](const Progress& progress) { return progress.evaluations >= 100; });
  const RunResult result = run(problem, options_with(4000, 1), &observer);
  EXPECT_EQ(result.stop_reason, StopReason::interrupted);
  ASSERT_FALSE(observer.batches.empty());
  // Nothing after the batch that asked for the stop.
  EXPECT_EQ(result.evaluations, observer.batches.back().evaluations);
  EXPECT_GE(result.evaluations, 100);
  EXPECT_LT(result.evaluations, 100 + static_cast<std::int64_t>(problem.batch_sizes.back()) + 1);
  EXPECT_EQ(result.evaluations, static_cast<std::int64_t>(problem.points.size()));
  EXPECT_EQ(result.history.back().evaluation, result.evaluations);
  EXPECT_EQ(result.best_cost, *std::min_element(problem.costs.begin(), problem.costs.end()));
}

TEST_P(EachNewOptimizer, ReportsGenerationsThatCoverEveryEvaluation) {
  RecordingProblem problem(paper_bounds(), 500, shifted_sphere);
  StoppingObserver observer;
  const RunResult result = run(problem, options_with(500, 3), &observer);
  ASSERT_EQ(observer.generations.size(), result.generations.size());
  std::int64_t previous = 0;
  for (const GenerationStats& g : result.generations) {
    EXPECT_GT(g.evaluations, previous);
    EXPECT_LE(g.best, g.median);
    EXPECT_LE(g.median, g.worst);
    previous = g.evaluations;
  }
  EXPECT_EQ(previous, 500);
  EXPECT_EQ(result.generations.back().best, result.best_cost);
}

TEST_P(EachNewOptimizer, ErrorsOfTheProblemPassThroughUnchanged) {
  RecordingProblem problem(paper_bounds(), 200, [](const ParameterVector& x) -> double {
    if (x[0] > 10) throw InputError("scenario.json: simulated failure");
    return x[0];
  });
  RunOptions options = options_with(200, 1);
  options.initial = {15, 1, 1, 0.7, 0.1};
  EXPECT_THAT([&] { run(problem, options); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("simulated failure")));
}

TEST_P(EachNewOptimizer, SpendsTheBudgetWhenEveryBoundIsFixed) {
  Bounds fixed;
  fixed.lower = fixed.upper = {5, 0.1, 3, 0.9, 0.4};
  RecordingProblem problem(fixed, 90, shifted_sphere);
  const RunResult result = run(problem, options_with(90, 1));
  EXPECT_EQ(result.evaluations, 90);
  for (const ParameterVector& p : problem.points) EXPECT_EQ(p, fixed.lower);
}

// The known minimum (0) of two analytic functions within 4000 evaluations, over seeds 1-5
// (median, so that one unlucky seed of a stochastic method does not decide), within the
// tolerance each method reaches: the bars are about 3 to 10 times the medians measured on this
// build (xnes restarts on its own 1e-6 tolerances long before a sphere's bottom). A wrong
// implementation (no search, a broken mapping of pagmo's points, a lost cost) stays near the
// initial cost 0.79 (sphere) or hundreds (Rosenbrock); random search is the yardstick.
struct Tolerance {
  double sphere;
  double rosenbrock;
};

const std::map<std::string, Tolerance> kTolerances = {
    {"neldermead", {1e-10, 1e-6}}, {"sbplx", {1e-10, 1.0}},  {"cmaes", {1e-6, 1e-6}},
    {"xnes", {0.05, 1e-3}},        {"pso", {1e-3, 10.0}},    {"sade", {1e-6, 1.0}},
    {"de1220", {1e-6, 1.0}},       {"gaco", {1e-2, 1.0}},    {"nsga2", {1e-3, 5.0}},
    {"random", {0.03, 30.0}},
};

double median_best(const std::string& name, const testing_support::Function& function) {
  std::vector<double> best;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RecordingProblem problem(paper_bounds(), 4000, function);
    best.push_back(make_optimizer(name)->run(problem, options_with(4000, seed)).best_cost);
  }
  std::sort(best.begin(), best.end());
  return best[2];
}

TEST_P(EachNewOptimizer, ReachesTheKnownMinimaOfASphereAndRosenbrock) {
  const Tolerance& tolerance = kTolerances.at(GetParam());
  EXPECT_LT(median_best(GetParam(), shifted_sphere), tolerance.sphere);
  EXPECT_LT(median_best(GetParam(), rosenbrock), tolerance.rosenbrock);
}

TEST(PagmoOptimizers, BatchEveryGenerationWithNothingEvaluatedAlone) {
  for (const std::string& name : kNewOptimizers) {
    if (!is_pagmo(name)) continue;
    RecordingProblem problem(paper_bounds(), 1000, rosenbrock);
    const RunResult result = make_optimizer(name)->run(problem, options_with(1000, 2));
    const auto population = static_cast<std::size_t>(result.population);
    EXPECT_EQ(result.details.at("unbatched"), 0) << name;
    // Every batch but the last (cut at the budget) is a whole generation: the population for
    // the initial one and cmaes, xnes, pso, sade, de1220 and nsga2; gaco's are its own size.
    ASSERT_GE(problem.batch_sizes.size(), 2u) << name;
    EXPECT_EQ(problem.batch_sizes.front(), population) << name;
    for (std::size_t b = 1; b + 1 < problem.batch_sizes.size(); ++b) {
      EXPECT_GT(problem.batch_sizes[b], 1u) << name << " batch " << b;
      if (name != "gaco") {
        EXPECT_EQ(problem.batch_sizes[b], population) << name << " batch " << b;
      }
    }
  }
}

TEST(PagmoOptimizers, RestartWhenTheirOwnStoppingTestEndsTheSearch) {
  // A constant cost: cmaes's ftol test ends every start at once; each restart draws a fresh
  // population, so the budget is still spent and the points differ between starts.
  RecordingProblem problem(paper_bounds(), 100, [](const ParameterVector&) { return 1.0; });
  const RunResult result = make_optimizer("cmaes")->run(problem, options_with(100, 1));
  EXPECT_EQ(result.evaluations, 100);
  EXPECT_EQ(result.stop_reason, StopReason::budget_spent);
  EXPECT_EQ(result.details.at("restarts"), 12);  // 8 + 12 * 8 = 104 >= 100
  EXPECT_NE(problem.points[1], problem.points[9]);
}

TEST(PagmoOptimizers, RefuseAPopulationTheirAlgorithmCannotHaveBeforeEvaluating) {
  const std::vector<std::pair<std::string, int>> refused = {
      {"cmaes", 4}, {"xnes", 4}, {"sade", 6}, {"de1220", 6}, {"nsga2", 6}, {"nsga2", 10}};
  for (const auto& refusal : refused) {
    const std::string& name = refusal.first;  // not a structured binding: clang 14 cannot capture one
    const int population = refusal.second;
    RecordingProblem problem(paper_bounds(), 100, shifted_sphere);
    RunOptions options = options_with(100, 1);
    options.population = population;
    EXPECT_THAT([&] { make_optimizer(name)->run(problem, options); },
                testing::ThrowsMessage<InputError>(testing::HasSubstr(
                    "RunOptions::population = " + std::to_string(population) + ": " + name)));
    EXPECT_TRUE(problem.points.empty()) << name;
  }
  RecordingProblem problem(paper_bounds(), 100, shifted_sphere);
  RunOptions options = options_with(100, 1);
  options.population = 12;
  EXPECT_EQ(make_optimizer("nsga2")->run(problem, options).evaluations, 100);
}

TEST(LocalNlopt, StartFromTheInitialPointAndRestartFromSeededPointsOnceConverged) {
  for (const std::string name : {"neldermead", "sbplx"}) {
    RecordingProblem problem(paper_bounds(), 4000, shifted_sphere);
    const RunResult result = make_optimizer(name)->run(problem, options_with(4000, 5));
    EXPECT_EQ(result.population, 1) << name;
    EXPECT_EQ(problem.points.front(), paper_initial_gains().to_vector()) << name;
    EXPECT_EQ(result.evaluations, 4000) << name;
    // A sphere converges long before 4000 evaluations: each restart is at a point of the box
    // drawn from the seed's keys, evaluated first by the new start.
    const std::int64_t restarts = result.details.at("restarts").get<std::int64_t>();
    EXPECT_GE(restarts, 1) << name;
    std::int64_t found = 0;
    for (std::int64_t r = 1; r <= restarts; ++r) {
      const ParameterVector start = RandomSearch::point(paper_bounds(), 5, r);
      found += std::count(problem.points.begin(), problem.points.end(), start) > 0;
    }
    EXPECT_EQ(found, restarts) << name;
  }
}

TEST(RandomSearchBaseline, PointsArePureFunctionsOfTheSeedAndTheirIndex) {
  RecordingProblem by_40(paper_bounds(), 100, shifted_sphere);
  RecordingProblem by_7(paper_bounds(), 100, shifted_sphere);
  RunOptions options = options_with(100, 9);
  make_optimizer("random")->run(by_40, options);
  options.population = 7;
  make_optimizer("random")->run(by_7, options);
  EXPECT_EQ(by_40.points, by_7.points);
  EXPECT_EQ(by_40.batch_sizes, (std::vector<std::size_t>{40, 40, 20}));
  EXPECT_EQ(by_7.batch_sizes.size(), 15u);  // 14 of 7 and one of 2
  EXPECT_EQ(by_40.points[37], RandomSearch::point(paper_bounds(), 9, 37));
  // Uniform: the mean of each unit coordinate over 4000 points is 1/2 within 5 standard errors.
  RecordingProblem many(paper_bounds(), 4000, shifted_sphere);
  make_optimizer("random")->run(many, options_with(4000, 3));
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    double sum = 0.0;
    for (const ParameterVector& p : many.points) sum += testing_support::unit(p)[j];
    EXPECT_NEAR(sum / 4000.0, 0.5, 5 * std::sqrt(1.0 / 12.0 / 4000.0)) << j;
  }
}

// ZDT1 on the box's unit coordinates: f1 = z0, g = 1 + 9 mean(z1..z4), f2 = g (1 - sqrt(f1 / g)).
// Its Pareto front is g = 1: f2 = 1 - sqrt(f1), f1 in [0, 1].
class Zdt1Problem final : public MultiObjectiveProblem {
 public:
  Zdt1Problem(std::int64_t budget) : MultiObjectiveProblem(paper_bounds(), budget) {}
  std::size_t objective_count() const override { return 2; }
  std::span<const double> last_batch_objectives() const override { return last_; }
  std::vector<std::array<double, 2>> all;

 protected:
  void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) override {
    last_.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const ParameterVector z = testing_support::unit(points[i]);
      const double g = 1 + 9 * (z[1] + z[2] + z[3] + z[4]) / 4;
      const double f1 = z[0], f2 = g * (1 - std::sqrt(f1 / g));
      costs[i] = f1;
      last_.push_back(f1);
      last_.push_back(f2);
      all.push_back({f1, f2});
    }
  }

 private:
  std::vector<double> last_;
};

TEST(Nsga2, MinimisesBothObjectivesOfAMultiObjectiveProblem) {
  Zdt1Problem problem(4000);
  const RunResult result = make_optimizer("nsga2")->run(problem, options_with(4000, 1));
  EXPECT_EQ(result.evaluations, 4000);
  ASSERT_EQ(problem.all.size(), 4000u);
  // Along the whole front: in each fifth of f1, a point within 0.05 of the front. A
  // single-objective run would only push f1 to 0.
  for (int bin = 0; bin < 5; ++bin) {
    double closest = 1e9;
    for (const auto& [f1, f2] : problem.all) {
      if (f1 >= 0.2 * bin && f1 < 0.2 * (bin + 1)) closest = std::min(closest, f2 - (1 - std::sqrt(f1)));
    }
    EXPECT_LT(closest, 0.05) << "f1 in [" << 0.2 * bin << ", " << 0.2 * (bin + 1) << ")";
  }
  // The problem's best and history are those of the first objective, as for every optimiser.
  EXPECT_EQ(result.best_cost, problem.best_cost());
}

}  // namespace
}  // namespace fopid
