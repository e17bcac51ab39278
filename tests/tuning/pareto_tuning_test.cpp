// The tracking–effort job (issue 13, item 5): nsga2 on the closed loops, its archive against a
// brute-force filter of every evaluation, the front re-simulated to its recorded objectives bit
// for bit, the same bytes for one and two threads, the budget, a stop request, and the rules of
// TuneJob::objectives.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/results.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"
#include "fopid/tuning/tuning.hpp"
#include "support/test_problems.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::repeatable_part;

TuneJob pareto_job(int threads, std::int64_t budget, const std::string& scenarios = "circle,line") {
  TuneJob job;
  job.scenarios = resolve_scenarios(scenarios);
  job.run.budget = budget;
  job.run.seed = 6;
  job.optimizers = {"nsga2"};
  job.objectives = TrackingEffortObjectives{};
  job.threads = threads;
  return job;
}

// Every candidate the problem evaluated, with its simulated objectives and whether it diverged.
class LoggingProblem final : public TrackingEffortProblem {
 public:
  using TrackingEffortProblem::TrackingEffortProblem;
  struct Entry {
    ParameterVector point;
    TrackingEffort values;
    std::int64_t evaluation;
  };
  std::vector<Entry> log;
  const TuningProblem* simulator = nullptr;

 protected:
  void evaluate_objectives(std::span<const ParameterVector> points, std::span<double> objectives,
                           std::span<char> admissible) override {
    TrackingEffortProblem::evaluate_objectives(points, objectives, admissible);
    std::vector<Gains> gains;
    for (const ParameterVector& p : points) gains.push_back(Gains::from_vector(p));
    const std::vector<TrackingEffort> values = tracking_effort(*simulator, gains);  // independently
    for (std::size_t i = 0; i < points.size(); ++i) {
      log.push_back({points[i], values[i], evaluations() + static_cast<std::int64_t>(i) + 1});
    }
  }
};

TEST(TrackingEffortProblem, ArchiveIsTheNonDominatedSetOfEveryConvergedEvaluation) {
  const TuningProblem simulator(resolve_scenarios("circle,line"), {}, paper_bounds(), 1, 2);
  LoggingProblem problem(simulator, 400);
  problem.simulator = &simulator;
  RunOptions options;
  options.budget = 400;
  options.seed = 2;
  options.initial = paper_initial_gains().to_vector();
  make_optimizer("nsga2")->run(problem, options);
  ASSERT_EQ(problem.log.size(), 400u);

  // Brute force: a converged candidate is on the front unless another converged one dominates it
  // or an earlier one has the same objectives.
  std::vector<const LoggingProblem::Entry*> expected;
  std::int64_t diverged = 0;
  for (std::size_t i = 0; i < problem.log.size(); ++i) {
    const auto& e = problem.log[i];
    if (e.values.diverged) {
      ++diverged;
      continue;
    }
    const std::vector<double> f = {e.values.cost, e.values.effort};
    bool keep = true;
    for (std::size_t j = 0; j < problem.log.size() && keep; ++j) {
      const auto& o = problem.log[j];
      if (j == i || o.values.diverged) continue;
      const std::vector<double> g = {o.values.cost, o.values.effort};
      keep = !dominates(g, f) && !(j < i && g == f);
    }
    if (keep) expected.push_back(&e);
  }
  EXPECT_GT(diverged, 0) << "the paper's box has diverging gains: the test needs some";
  EXPECT_EQ(problem.inadmissible(), diverged);
  std::sort(expected.begin(), expected.end(), [](const auto* a, const auto* b) {
    return std::pair(a->values.cost, a->values.effort) < std::pair(b->values.cost, b->values.effort);
  });
  const std::vector<ParetoPoint>& front = problem.archive().points();
  ASSERT_EQ(front.size(), expected.size());
  ASSERT_GE(front.size(), 5u);
  for (std::size_t i = 0; i < front.size(); ++i) {
    EXPECT_EQ(front[i].point, expected[i]->point) << i;
    EXPECT_EQ(front[i].evaluation, expected[i]->evaluation) << i;
    EXPECT_EQ(front[i].objectives, (std::vector<double>{expected[i]->values.cost, expected[i]->values.effort}));
  }
  // The cost is TuningProblem's, bit for bit.
  TuningProblem single(resolve_scenarios("circle,line"), {}, paper_bounds(), 1, 1);
  EXPECT_EQ(single.evaluate(front.front().point), front.front().objectives[0]);
}

TEST(TuneJobPareto, FrontResimulatesToItsRecordedObjectivesBitForBit) {
  const TuneJob job = pareto_job(2, 240);
  const TuneOutcome outcome = run_tune_job(job);
  // Through the file: written, parsed, read back.
  const ResultFile r = result_file_from_json(
      nlohmann::json::parse(tune_result_json(job, outcome, "t").dump(2)), "r.json");
  ASSERT_TRUE(r.pareto.has_value());
  ASSERT_GE(r.pareto->front.size(), 5u);
  EXPECT_EQ(r.pareto->evaluated, 240);
  for (const ResultObjectivePoint& p : r.pareto->front) {
    double cost = 0.0, effort = 0.0;
    bool diverged = false;
    for (const Scenario& s : r.scenarios) {  // one closed loop at a time, in scenario order
      const SimResult one = simulate(CompiledScenario(s), p.gains, r.options);
      cost += one.cost;
      effort += one.metrics.effort;
      diverged = diverged || one.metrics.diverged;
    }
    EXPECT_FALSE(diverged);
    EXPECT_EQ(cost, p.objectives[0]);
    EXPECT_EQ(effort, p.objectives[1]);
  }
  // The knee as knee_of finds it, and the run's best is the front's best end (it converged).
  ASSERT_TRUE(r.pareto->knee.has_value());
  EXPECT_EQ(*r.pareto->knee, knee_of(outcome.pareto->front).index);
  EXPECT_EQ(r.optimal, r.pareto->front.front().gains);
  EXPECT_EQ(r.optimal_cost, r.pareto->front.front().objectives[0]);
  // The paper's gains beside it: the job's paper cost, and their effort (docs/model.md §8 gives
  // 4.19 over all five scenarios; here circle and line).
  ASSERT_EQ(r.pareto->references.size(), 1u);
  EXPECT_EQ(r.pareto->references[0].label, "paper (Table 1)");
  EXPECT_EQ(r.pareto->references[0].objectives[0], r.paper_cost);
  EXPECT_GT(r.pareto->references[0].objectives[1], 0.0);
}


TEST(TuneJobPareto, SameSeedGivesTheSameBytesForOneAndTwoThreads) {
  const TuneJob one = pareto_job(1, 200);
  const TuneJob two = pareto_job(2, 200);
  const nlohmann::json a = tune_result_json(one, run_tune_job(one), "a");
  const nlohmann::json b = tune_result_json(two, run_tune_job(two), "b");
  EXPECT_EQ(repeatable_part(a).dump(), repeatable_part(b).dump());
  EXPECT_FALSE(a["pareto"].empty());
}

TEST(TuneJobPareto, SpendsTheBudgetExactlyInGenerationsOfThePopulation) {
  // 130 = 40 (generation 0) + 40 + 40 + 10: the last generation is cut at the budget, and its ten
  // evaluations count in the archive too.
  const TuneJob job = pareto_job(2, 130, "circle");
  const TuneOutcome outcome = run_tune_job(job);
  ASSERT_EQ(outcome.runs.size(), 1u);
  EXPECT_EQ(outcome.runs[0].result.evaluations, 130);
  EXPECT_EQ(outcome.runs[0].result.stop_reason, StopReason::budget_spent);
  ASSERT_TRUE(outcome.pareto.has_value());
  EXPECT_EQ(outcome.pareto->evaluated, 130);
  std::vector<std::int64_t> batches;
  for (const GenerationStats& g : outcome.runs[0].result.generations) batches.push_back(g.evaluations);
  EXPECT_EQ(batches, (std::vector<std::int64_t>{40, 80, 120, 130}));
  std::int64_t latest = 0;
  for (const ParetoPoint& p : outcome.pareto->front) latest = std::max(latest, p.evaluation);
  EXPECT_LE(latest, 130);
}

// Asks for a stop after `batches` batches.
class StopAfter final : public RunObserver {
 public:
  explicit StopAfter(int batches) : left_(batches) {}
  void batch_evaluated(const Progress&) override { --left_; }
  bool stop_requested() override { return left_ <= 0; }

 private:
  int left_;
};

TEST(TuneJobPareto, AStopRequestEndsAfterTheBatchWithTheFrontSoFar) {
  TuneJob job = pareto_job(2, 4000, "circle");
  StopAfter observer(3);
  job.observer = &observer;
  const TuneOutcome outcome = run_tune_job(job);
  EXPECT_TRUE(outcome.interrupted);
  ASSERT_EQ(outcome.runs.size(), 1u);
  EXPECT_EQ(outcome.runs[0].result.stop_reason, StopReason::interrupted);
  EXPECT_EQ(outcome.runs[0].result.evaluations, 120);
  ASSERT_TRUE(outcome.pareto.has_value());
  EXPECT_EQ(outcome.pareto->evaluated, 120);
  ASSERT_FALSE(outcome.pareto->front.empty());
  EXPECT_TRUE(outcome.pareto->knee.has_value());
  for (const ParetoPoint& p : outcome.pareto->front) EXPECT_LE(p.evaluation, 120);
  // The result file says so and still holds the front.
  const nlohmann::json j = tune_result_json(job, outcome, "t");
  EXPECT_EQ(j["runs"][0]["stop_reason"], "interrupted");
  EXPECT_EQ(j["pareto"].size(), outcome.pareto->front.size());
}

TEST(TuneJobPareto, OneMultiObjectiveOptimiserOnTheNominalCriterionWithoutCheckpoints) {
  const auto refused = [](TuneJob job, const std::string& message) {
    EXPECT_THAT([&] { job.validate(); }, ThrowsMessage<InputError>(HasSubstr(message))) << message;
  };
  TuneJob job = pareto_job(1, 100, "circle");
  job.validate();
  job.optimizers = {"ea"};
  refused(job, "TuneJob::objectives = iae,effort with TuneJob::optimizers ea: needs one multi-objective optimiser (nsga2)");
  job.optimizers = {"nsga2", "nsga2"};
  refused(job, "TuneJob::optimizers: \"nsga2\" is given twice");
  job.optimizers = {"nsga2", "crs2", "random"};
  refused(job, "with TuneJob::optimizers nsga2,crs2,random: needs one multi-objective optimiser (nsga2), last");
  job.optimizers = {"nsga2", "ea"};
  refused(job, "with TuneJob::optimizers nsga2,ea: needs one multi-objective optimiser (nsga2), last");
  job.optimizers = {"ea", "crs2", "nsga2"};
  job.validate();
  job.optimizers = {"nsga2"};
  job.simulation.criterion = Criterion::ise;
  refused(job, "TuneJob::objectives = iae,effort: its tracking objective must be the job's criterion "
               "(SimOptions::criterion = ise)");
  job.objectives->criterion = Criterion::ise;
  job.validate();
  job.checkpoint_file = "ck.json";
  refused(job, "TuneJob::checkpoint_file with TuneJob::objectives = ise,effort: a multi-objective run (nsga2) "
               "cannot be checkpointed or resumed");
  job.checkpoint_file.clear();
  job.robust = RobustSettings{};
  refused(job, "TuneJob::objectives = ise,effort with TuneJob::robust");
  job.robust.reset();
  job.objectives.reset();
  job.reference_gains = {{"ref.json", paper_optimal_gains()}};
  refused(job, "TuneJob::reference_gains = ref.json: only used with TuneJob::objectives");
  // A single-objective nsga2 run is still allowed, and writes no front.
  job.reference_gains.clear();
  const nlohmann::json j = tune_result_json(job, run_tune_job(job), "t");
  EXPECT_TRUE(j["pareto"].is_null());
  EXPECT_TRUE(j["multi_objective"].is_null());
}

// ea,nsga2: the EA minimises the tracking cost alone on the same problem, nsga2 starts from the
// EA's best, and the front is that of every candidate of both runs.
TEST(TuneJobPareto, SingleObjectiveRunsFirstSeedTheFrontWithTheirBestTracking) {
  TuneJob job = pareto_job(2, 200);
  job.optimizers = {"ea", "nsga2"};
  const TuneOutcome outcome = run_tune_job(job);
  ASSERT_EQ(outcome.runs.size(), 2u);
  const RunResult& ea = outcome.runs[0].result;
  const RunResult& nsga2 = outcome.runs[1].result;
  EXPECT_EQ(ea.evaluations, 200);
  EXPECT_EQ(nsga2.evaluations, 200);
  // The EA's run is the one a plain single-objective job would have made, bit for bit: the
  // tracking-effort problem's first objective is the job's cost.
  TuneJob alone = job;
  alone.objectives.reset();
  alone.optimizers = {"ea"};
  testing_support::expect_same_run(run_tune_job(alone).runs[0].result, ea);
  // nsga2's first batch holds the EA's best: its best from the first generation on is no worse.
  ASSERT_FALSE(nsga2.history.empty());
  EXPECT_LE(nsga2.history.front().best_cost, ea.best_cost);
  EXPECT_LE(nsga2.history.front().evaluation, nsga2.population);
  // The front of both runs: evaluations counted through them, the best end the job's best.
  ASSERT_TRUE(outcome.pareto.has_value());
  const ParetoOutcome& pareto = *outcome.pareto;
  EXPECT_EQ(pareto.evaluated, 400);
  bool from_nsga2 = false;
  for (const ParetoPoint& p : pareto.front) {
    EXPECT_GE(p.evaluation, 1);
    EXPECT_LE(p.evaluation, 400);
    if (p.evaluation > 200) from_nsga2 = true;
  }
  EXPECT_TRUE(from_nsga2);
  EXPECT_EQ(pareto.front.front().objectives[0], std::min(ea.best_cost, nsga2.best_cost));
  EXPECT_EQ(outcome.runs[outcome.best_run].result.best_cost, pareto.front.front().objectives[0]);
  for (std::size_t i = 0; i < pareto.front.size(); ++i) {
    for (std::size_t j = 0; j < pareto.front.size(); ++j) {
      if (i != j) {
        EXPECT_FALSE(dominates(pareto.front[j].objectives, pareto.front[i].objectives)) << i << " " << j;
      }
    }
  }
}

TEST(ParseObjectives, ACriterionThenEffort) {
  EXPECT_EQ(parse_objectives("iae,effort", "--objectives").criterion, Criterion::iae);
  EXPECT_EQ(parse_objectives(" itse , effort ", "--objectives").criterion, Criterion::itse);
  EXPECT_EQ(parse_objectives("ise,effort", "--objectives").names(), (std::vector<std::string>{"ise", "effort"}));
  const auto refused = [](const std::string& text, const std::string& message) {
    EXPECT_THAT([&] { parse_objectives(text, "--objectives"); }, ThrowsMessage<InputError>(HasSubstr(message)))
        << text;
  };
  refused("iae", "--objectives = \"iae\": needs two objectives, a tracking criterion then effort (e.g. iae,effort)");
  refused("", "--objectives = \"\": needs two objectives");
  refused("iae,effort,ise", "needs two objectives");
  refused("iae,energy", "--objectives = \"iae,energy\": unknown objective \"energy\" (expected one of: iae, ise, "
                        "itae, itse, effort)");
  refused("IAE,effort", "unknown objective \"IAE\"");
  refused("effort,iae", "--objectives = \"effort,iae\": the first objective must be a tracking criterion "
                        "(iae, ise, itae, itse) and the second effort");
  refused("iae,ise", "the first objective must be a tracking criterion");
  refused("effort,effort", "the first objective must be a tracking criterion");
}

}  // namespace
}  // namespace fopid
