// Optimizer::run as a template method and the run observer: what every optimiser gets from the
// base class (validation, the fresh-problem check, the observer, the stop reason, the outcome
// record), shown with a scripted search.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/run_observer.hpp"
#include "support/test_problems.hpp"

namespace fopid {
namespace {

using testing::ElementsAre;
using testing::HasSubstr;
using testing::ThrowsMessage;
using testing_support::RecordingProblem;
using testing_support::shifted_sphere;
using testing_support::StoppingObserver;

// Evaluates batches of three points on a line through the box, one generation each, and ends on
// its own (converged) after `own_end_after` evaluations, or never if that is 0.
class ScriptedOptimizer final : public Optimizer {
 public:
  explicit ScriptedOptimizer(std::int64_t own_end_after = 0, bool give_a_reason = true)
      : own_end_after_(own_end_after), give_a_reason_(give_a_reason) {}
  std::string name() const override { return "scripted"; }
  std::int64_t population(const RunOptions&, const Bounds&) const override { return 3; }

  int searches = 0;

 private:
  SearchEnd search(Problem& problem, const RunOptions& options, GenerationLog& log) override {
    ++searches;
    std::int64_t generation = 0;
    while (problem.remaining() > 0 && !problem.stop_requested()) {
      if (own_end_after_ > 0 && problem.evaluations() >= own_end_after_) {
        if (!give_a_reason_) return {};
        SearchEnd end{StopReason::converged, "scripted: nothing left to try"};
        end.details = {{"scripted_batches", generation}};
        return end;
      }
      const auto count = static_cast<std::size_t>(std::min<std::int64_t>(3, problem.remaining()));
      std::vector<ParameterVector> points(count);
      for (std::size_t i = 0; i < count; ++i) {
        const double t = static_cast<double>((problem.evaluations() + i) % 10) / 10.0;
        for (std::size_t j = 0; j < kParameterCount; ++j) {
          points[i][j] = options.start_point(problem.bounds())[j] * (1 - t) +
                         problem.bounds().upper[j] * t;
        }
      }
      std::vector<double> costs(count);
      problem.evaluate(points, costs);
      log.add(generation_stats(generation++, problem, costs), nullptr);
    }
    return {};
  }

  std::int64_t own_end_after_;
  bool give_a_reason_;
};

// Records the order of its calls.
class CallOrder : public RunObserver {
 public:
  void run_started(const RunStart& start) override {
    calls.push_back("start " + std::string(start.optimizer) + " " + std::to_string(start.budget));
  }
  void batch_evaluated(const Progress& p) override {
    calls.push_back("batch " + std::to_string(p.evaluations));
  }
  void generation_finished(const GenerationReport& r) override {
    calls.push_back("generation " + std::to_string(r.generations.back().generation) + " at " +
                    std::to_string(r.problem.evaluations()));
  }
  void run_finished(const RunResult& result) override {
    calls.push_back("finished " + std::string(to_string(result.stop_reason)));
  }
  std::vector<std::string> calls;
};

RunOptions options_for(std::int64_t budget) {
  RunOptions options = paper_run_options();
  options.budget = budget;
  return options;
}

TEST(OptimizerRun, TellsTheObserverInOrderAndRecordsTheOutcome) {
  RecordingProblem problem(paper_bounds(), 7, shifted_sphere);
  ScriptedOptimizer optimizer;
  CallOrder observer;
  const RunResult result = optimizer.run(problem, options_for(7), &observer);
  EXPECT_THAT(observer.calls,
              ElementsAre("start scripted 7", "batch 3", "generation 0 at 3", "batch 6",
                          "generation 1 at 6", "batch 7", "generation 2 at 7", "finished budget"));
  EXPECT_EQ(result.optimizer, "scripted");
  EXPECT_EQ(result.population, 3);
  EXPECT_EQ(result.evaluations, 7);
  EXPECT_EQ(result.stop_reason, StopReason::budget_spent);
  EXPECT_EQ(result.stop_message, "spent the budget of 7 evaluations");
  EXPECT_EQ(result.best_cost, problem.best_cost());
  EXPECT_EQ(result.best_point, problem.best_point());
  ASSERT_EQ(result.generations.size(), 3u);
  EXPECT_EQ(result.generations[2].evaluations, 7);
  EXPECT_EQ(result.history.back().evaluation, 7) << "an entry for the last evaluation";
  EXPECT_EQ(result.history.back().best_cost, result.best_cost);
}

TEST(OptimizerRun, AnEndingOfTheSearchsOwnKeepsItsReasonMessageAndDetails) {
  RecordingProblem problem(paper_bounds(), 100, shifted_sphere);
  const RunResult result = ScriptedOptimizer(6).run(problem, options_for(100));
  EXPECT_EQ(result.evaluations, 6);
  EXPECT_EQ(result.stop_reason, StopReason::converged);
  EXPECT_EQ(result.stop_message, "scripted: nothing left to try");
  EXPECT_EQ(result.details, nlohmann::json({{"scripted_batches", 2}}));
}

TEST(OptimizerRun, ASearchThatEndsEarlyWithoutAReasonIsALogicError) {
  RecordingProblem problem(paper_bounds(), 100, shifted_sphere);
  ScriptedOptimizer quits(6, false);
  EXPECT_THAT([&] { quits.run(problem, options_for(100)); },
              ThrowsMessage<std::logic_error>(HasSubstr("ended early without a reason")));
}

TEST(OptimizerRun, ChecksOptionsAndTheProblemBeforeSearching) {
  ScriptedOptimizer optimizer;
  RecordingProblem problem(paper_bounds(), 10, shifted_sphere);
  RunOptions bad = options_for(10);
  bad.population = 2;
  EXPECT_THAT([&] { optimizer.run(problem, bad); },
              ThrowsMessage<InputError>(HasSubstr("RunOptions::population = 2")));
  EXPECT_THROW(optimizer.run(problem, options_for(11)), std::logic_error) << "budget differs";
  problem.evaluate(ParameterVector{1, 1, 1, 0.5, 0.5});
  EXPECT_THAT([&] { optimizer.run(problem, options_for(10)); },
              ThrowsMessage<std::logic_error>(HasSubstr("scripted: the problem must be fresh")));
  EXPECT_EQ(optimizer.searches, 0);
  EXPECT_EQ(problem.points.size(), 1u);
}

TEST(OptimizerRun, AStopRequestBeforeTheFirstBatchEvaluatesNothing) {
  RecordingProblem problem(paper_bounds(), 10, shifted_sphere);
  // The observer asks for a stop from its first poll on: not a single batch is evaluated.
  class AlwaysStop : public RunObserver {
    bool stop_requested() override { return true; }
  } always;
  const RunResult result = ScriptedOptimizer().run(problem, options_for(10), &always);
  EXPECT_EQ(result.evaluations, 0);
  EXPECT_EQ(result.stop_reason, StopReason::interrupted);
  EXPECT_TRUE(problem.points.empty());
}

TEST(OptimizerRun, AStopOnceRequestedStaysRequestedForTheRun) {
  // Answers true once, on its second poll: the run must still end as interrupted.
  class StopOnce : public RunObserver {
   public:
    bool stop_requested() override { return ++polls == 2; }
    int polls = 0;
  } once;
  RecordingProblem problem(paper_bounds(), 30, shifted_sphere);
  const RunResult result = ScriptedOptimizer().run(problem, options_for(30), &once);
  EXPECT_EQ(result.stop_reason, StopReason::interrupted);
  EXPECT_EQ(result.evaluations, 3);
  EXPECT_EQ(result.stop_message, "stopped on request after 3 of 30 evaluations");
}

TEST(OptimizerRun, TheObserverIsOnTheProblemOnlyWhileTheRunLasts) {
  RecordingProblem problem(paper_bounds(), 9, shifted_sphere);
  StoppingObserver observer;
  ScriptedOptimizer().run(problem, options_for(6 + 3), &observer);
  const std::size_t told = observer.batches.size();
  problem.reset(5);
  problem.evaluate(ParameterVector{1, 1, 1, 0.5, 0.5});
  EXPECT_EQ(observer.batches.size(), told) << "a batch after the run reached the observer";

  // Also when the search throws: the problem's error passes through, run_finished is not called.
  RecordingProblem failing(paper_bounds(), 9, [](const ParameterVector&) -> double {
    throw InputError("scenario.json: simulated failure");
  });
  StoppingObserver watcher;
  EXPECT_THAT([&] { ScriptedOptimizer().run(failing, options_for(9), &watcher); },
              ThrowsMessage<InputError>(HasSubstr("simulated failure")));
  EXPECT_TRUE(watcher.finished.empty());
  failing.reset(9);
  EXPECT_THROW(failing.evaluate(ParameterVector{1, 1, 1, 0.5, 0.5}), InputError);
  EXPECT_TRUE(watcher.batches.empty());
}

TEST(OptimizerRun, AnOptimiserThatCannotResumeSaysSo) {
  RecordingProblem problem(paper_bounds(), 9, shifted_sphere);
  ScriptedOptimizer optimizer;
  EXPECT_FALSE(optimizer.can_resume());
  class NoState : public SearchState {} state;
  RunSnapshot from;
  from.problem.budget = 9;
  EXPECT_THAT([&] { optimizer.resume(problem, options_for(9), state, from); },
              ThrowsMessage<std::logic_error>(HasSubstr("cannot resume")));
}

TEST(ObserverList, PassesEveryCallToEachAndStopsWhenAnyAsks) {
  CallOrder first, second;
  StoppingObserver stopper([](const Progress& p) { return p.evaluations >= 6; });
  ObserverList all{&first, nullptr, &second, &stopper};
  RecordingProblem problem(paper_bounds(), 30, shifted_sphere);
  const RunResult result = ScriptedOptimizer().run(problem, options_for(30), &all);
  EXPECT_EQ(result.evaluations, 6);
  EXPECT_EQ(result.stop_reason, StopReason::interrupted);
  EXPECT_EQ(first.calls, second.calls);
  EXPECT_THAT(first.calls, ElementsAre("start scripted 30", "batch 3", "generation 0 at 3", "batch 6",
                                       "generation 1 at 6", "finished interrupted"));
}

TEST(StopReason, NamesReadBackAndNothingElseDoes) {
  for (const StopReason reason :
       {StopReason::budget_spent, StopReason::interrupted, StopReason::converged,
        StopReason::roundoff_limited, StopReason::out_of_memory, StopReason::failed}) {
    EXPECT_EQ(stop_reason_from_string(to_string(reason)), reason);
  }
  EXPECT_EQ(to_string(StopReason::budget_spent), "budget");
  EXPECT_EQ(to_string(StopReason::failed), "failure");
  EXPECT_EQ(stop_reason_from_string("xtol_reached"), std::nullopt);
  EXPECT_EQ(stop_reason_names(),
            "budget, interrupted, converged, roundoff_limited, out_of_memory, failure");
}

TEST(GenerationStats, MedianOfAnOddAndAnEvenCount) {
  RecordingProblem problem(paper_bounds(), 9, shifted_sphere);
  problem.evaluate(ParameterVector{1, 1, 1, 0.5, 0.5});
  const GenerationStats odd = generation_stats(4, problem, {5, 1, 3});
  EXPECT_EQ(odd.generation, 4);
  EXPECT_EQ(odd.evaluations, 1);
  EXPECT_EQ(odd.best, problem.best_cost());
  EXPECT_EQ(odd.median, 3);
  EXPECT_EQ(odd.worst, 5);
  EXPECT_EQ(generation_stats(0, problem, {4, 1, 3, 10}).median, 3.5);
  EXPECT_THROW(generation_stats(0, problem, {}), std::logic_error);
}

}  // namespace
}  // namespace fopid
