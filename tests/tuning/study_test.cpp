// The study job: its runs are tune's runs bit for bit, the same whatever the thread count, the
// ERT is what its own histories give, fixed parameters stay fixed, and a stop keeps what finished.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "fopid/outputs/study_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/fixed_parameters.hpp"
#include "fopid/tuning/study.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/tuning.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "fopid/model/uncertainty.hpp"
#include "support/loopback_evaluator.hpp"
#include "support/test_support.hpp"
#include "support/test_problems.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::expect_same_run;

StudyJob small_study(std::vector<std::string> optimizers, int seeds, std::int64_t budget, int threads) {
  StudyJob job;
  job.scenarios = testing_support::shortened_scenarios("line,circle");
  job.run.budget = budget;
  job.optimizers = std::move(optimizers);
  job.seeds = seeds;
  job.seed_base = 7;
  job.threads = threads;
  return job;
}

TuneJob tune_job_of(const StudyJob& study, const StudyRunSpec& spec) {
  TuneJob job;
  job.scenarios = study.scenarios;
  job.simulation = study.simulation;
  job.bounds = spec.bounds;
  job.run = study.run;
  job.run.seed = spec.seed;
  if (job.run.initial) job.run.initial = spec.run.initial;
  job.optimizers = {spec.optimizer};
  job.threads = 1;
  return job;
}

TEST(Study, EveryRunIsTheTuneRunOfItsSeed) {
  const StudyJob job = small_study({"ea", "crs2"}, 2, 120, 2);
  const StudyOutcome outcome = run_study_job(job);
  ASSERT_EQ(outcome.runs.size(), 4u);
  EXPECT_FALSE(outcome.interrupted);
  const std::vector<std::uint64_t> seeds = {7, 8, 7, 8};
  for (std::size_t i = 0; i < outcome.runs.size(); ++i) {
    const StudyRunOutcome& run = outcome.runs[i];
    EXPECT_EQ(run.spec.seed, seeds[i]);
    EXPECT_EQ(run.spec.optimizer, i < 2 ? "ea" : "crs2");
    const TuneOutcome tuned = run_tune_job(tune_job_of(job, run.spec));
    SCOPED_TRACE(run.spec.optimizer + " seed " + std::to_string(run.spec.seed));
    expect_same_run(run.result, tuned.runs.at(0).result);
  }
  // Different seeds search differently (else the test above would prove little).
  EXPECT_NE(outcome.runs[0].result.best_point, outcome.runs[1].result.best_point);
}

// A robust study: every run on the draws of one draw seed (the study's, not the run's), so each
// run is the tune run of its seed with that draw seed; over ranks (the worker rebuilds the job
// with its robust settings) the same runs bit for bit; and the file records the objective.
TEST(Study, ARobustStudysRunsAreTheTuneRunsOfItsSeedsOnTheStudysDraws) {
  StudyJob job = small_study({"ea"}, 2, 60, 2);
  job.scenarios = testing_support::shortened_scenarios("line");
  job.robust = RobustSettings{};
  job.robust->uncertainty = resolve_uncertainty("default");
  job.robust->samples = 3;
  EXPECT_EQ(job.draw_seed(), 7u);  // by default the seed base
  job.robust->draw_seed = 21;
  const StudyOutcome outcome = run_study_job(job);
  ASSERT_EQ(outcome.runs.size(), 2u);
  for (const StudyRunOutcome& run : outcome.runs) {
    SCOPED_TRACE("seed " + std::to_string(run.spec.seed));
    TuneJob tune = tune_job_of(job, run.spec);
    tune.robust = job.robust;
    tune.robust->validation_draws = 0;
    const TuneOutcome tuned = run_tune_job(tune);
    expect_same_run(run.result, tuned.runs.at(0).result);
    // tune's default draws are its own seed's: another objective, so another run.
    TuneJob own_draws = tune;
    own_draws.robust->draw_seed.reset();
    EXPECT_NE(run_tune_job(own_draws).runs.at(0).result.best_cost, run.result.best_cost);
  }
  // Both runs minimise the same objective: each run's best cost is that objective of its point.
  const TuningProblem objective(job.scenarios, job.simulation, paper_bounds(), 100, 1, *job.robust, 21);
  for (const StudyRunOutcome& run : outcome.runs) {
    EXPECT_EQ(run.result.best_cost, objective.objective(Gains::from_vector(run.result.best_point)));
  }
  // Over ranks: the worker's runs are the threads' runs.
  const StudyWorkSource worker(job);
  testing_support::LoopbackEvaluator loopback(worker);
  StudyJob over_ranks = job;
  over_ranks.evaluator = &loopback;
  const StudyOutcome far = run_study_job(over_ranks);
  ASSERT_EQ(far.runs.size(), outcome.runs.size());
  for (std::size_t i = 0; i < far.runs.size(); ++i) expect_same_run(far.runs[i].result, outcome.runs[i].result);
  // The file records the objective, and reads it back.
  const StudyStatistics statistics = compute_study_statistics(study_runs(outcome), study_options(job, {}));
  const nlohmann::json file = study_file_json(job, outcome, statistics, "fopid_tune study", 0.0);
  EXPECT_EQ(file["schema"], kStudySchema);
  EXPECT_EQ(file["robust"]["samples"], 3);
  EXPECT_EQ(file["robust"]["risk"], "cvar:0.9");
  EXPECT_EQ(file["robust"]["draw_seed"], 21);
  EXPECT_EQ(file["robust"]["uncertainty"], uncertainty_to_json(job.robust->uncertainty));
  const StudyFile read = study_file_from_json(file, "s.json");
  ASSERT_TRUE(read.robust.has_value());
  EXPECT_EQ(read.robust->samples, 3);
  EXPECT_EQ(read.robust->risk, "cvar:0.9");
  EXPECT_EQ(read.robust->draw_seed, 21u);
}

// The study file without what depends on how it was executed.
nlohmann::json repeatable_part(nlohmann::json j) {
  for (const char* key : {"threads", "ranks", "parallel_runs", "threads_per_run", "wall_seconds", "command"}) {
    j.erase(key);
  }
  return j;
}

// Over ranks every run is one work item, rebuilt from the job on the other side (what an MPI
// worker does: StudyWorkSource) and carried back whole: every field of every run, and the study
// file, are the threads' own bit for bit.
TEST(Study, RunsElsewhereGiveTheStudyOfTheThreadsBitForBit) {
  const StudyJob job = small_study({"ea", "crs2"}, 3, 90, 2);
  const StudyOutcome on_threads = run_study_job(job);
  const StudyWorkSource worker(job);
  testing_support::LoopbackEvaluator loopback(worker);
  StudyJob over_ranks = job;
  over_ranks.evaluator = &loopback;
  const StudyOutcome far = run_study_job(over_ranks);
  EXPECT_EQ(loopback.items(), 6u) << "one item a run";
  EXPECT_EQ(far.ranks, 2);
  EXPECT_EQ(far.threads_per_run, 1);
  ASSERT_EQ(far.runs.size(), on_threads.runs.size());
  for (std::size_t i = 0; i < far.runs.size(); ++i) {
    SCOPED_TRACE(i);
    expect_same_run(far.runs[i].result, on_threads.runs[i].result);
    nlohmann::json a = run_result_to_json(far.runs[i].result), b = run_result_to_json(on_threads.runs[i].result);
    a.erase("wall_seconds");
    b.erase("wall_seconds");
    EXPECT_EQ(a.dump(), b.dump()) << "every field of the run";
  }
  const auto file_of = [&](const StudyOutcome& outcome) {
    const StudyStatistics statistics = compute_study_statistics(study_runs(outcome), study_options(job, {}));
    return study_file_json(job, outcome, statistics, "", 0.0);
  };
  EXPECT_EQ(file_of(far)["ranks"], 2);
  EXPECT_EQ(repeatable_part(file_of(far)).dump(), repeatable_part(file_of(on_threads)).dump());
  // A worker refuses another study's batch.
  EXPECT_THROW((void)StudyWorkSource(small_study({"ea"}, 2, 90, 1)).rebuild(std::vector<double>{6.0}),
               std::invalid_argument);
}

// A stop over ranks: no run is handed out after it, and the runs that finished are kept.
TEST(Study, AStopOverRanksHandsOutNoMoreRuns) {
  class StopAfter final : public RunObserver {
   public:
    explicit StopAfter(int runs) : runs_(runs) {}
    void run_finished(const RunResult& /*result*/) override { ++finished_; }
    bool stop_requested() override { return finished_ >= runs_; }

   private:
    int runs_;
    int finished_ = 0;
  };
  StudyJob job = small_study({"ea"}, 5, 60, 1);
  const StudyWorkSource worker(job);
  testing_support::LoopbackEvaluator loopback(worker);
  StopAfter observer(2);
  job.evaluator = &loopback;
  job.observer = &observer;
  const StudyOutcome outcome = run_study_job(job);
  EXPECT_EQ(outcome.runs.size(), 2u);
  EXPECT_EQ(loopback.items(), 2u);
  EXPECT_TRUE(outcome.interrupted);
  EXPECT_EQ(outcome.planned_runs, 5);
}

TEST(Study, TheSameStudyBitForBitWhateverTheThreadCount) {
  std::vector<nlohmann::json> files;
  for (int threads : {1, 2, 3, 8}) {
    const StudyJob job = small_study({"ea", "isres"}, 3, 90, threads);
    const StudyOutcome outcome = run_study_job(job);
    EXPECT_EQ(outcome.parallel_runs, std::min(threads, 6));
    EXPECT_EQ(outcome.threads_per_run, std::max(1, threads / std::min(threads, 6)));
    const StudyStatistics statistics = compute_study_statistics(study_runs(outcome), study_options(job, {}));
    files.push_back(repeatable_part(study_file_json(job, outcome, statistics, "", 0.0)));
  }
  for (std::size_t i = 1; i < files.size(); ++i) EXPECT_EQ(files[i].dump(), files[0].dump()) << i;
}

TEST(Study, ItsErtIsWhatItsOwnHistoriesGive) {
  const StudyJob job = small_study({"ea", "crs2"}, 4, 150, 0);
  const StudyOutcome outcome = run_study_job(job);
  const StudyStatistics statistics = compute_study_statistics(study_runs(outcome), study_options(job, {}));
  const nlohmann::json file = study_file_json(job, outcome, statistics, "", 0.0);
  double best_known = INFINITY;
  for (const auto& run : file["runs"]) best_known = std::min(best_known, run["best_cost"].get<double>());
  EXPECT_EQ(file["best_known"], best_known);
  int checked_with_success = 0;
  for (const std::string optimizer : {"ea", "crs2"}) {
    ASSERT_EQ(file["ert"][optimizer].size(), 4u);
    for (const auto& entry : file["ert"][optimizer]) {
      const double target = best_known * (1.0 + entry["precision"].get<double>());
      EXPECT_DOUBLE_EQ(entry["cost"].get<double>(), target);
      // COCO: every run's evaluations until it reaches the target, or all of them, over the successes.
      double spent = 0.0;
      int successes = 0;
      int runs = 0;
      for (const auto& run : file["runs"]) {
        if (run["group"] != optimizer) continue;
        ++runs;
        std::int64_t used = run["evaluations"];
        for (const auto& h : run["history"]) {
          if (h["best_cost"].get<double>() <= target) {
            used = h["evaluation"];
            ++successes;
            break;
          }
        }
        spent += static_cast<double>(used);
      }
      EXPECT_EQ(entry["runs"], runs);
      EXPECT_EQ(entry["successes"], successes);
      if (successes == 0) {
        EXPECT_TRUE(entry["ert"].is_null());
      } else {
        ++checked_with_success;
        EXPECT_DOUBLE_EQ(entry["ert"].get<double>(), spent / successes);
      }
    }
  }
  EXPECT_GE(checked_with_success, 1);
}

TEST(Study, TheFileReadsBackToTheSameStatistics) {
  StudyJob job = small_study({"ea", "esch"}, 3, 80, 0);
  const StudyOutcome outcome = run_study_job(job);
  const StudyStatistics statistics = compute_study_statistics(study_runs(outcome), study_options(job, 12.5));
  const nlohmann::json file = study_file_json(job, outcome, statistics, "fopid_tune study", 0.0);
  ASSERT_TRUE(is_study_json(file));
  const StudyFile read = study_file_from_json(nlohmann::json::parse(file.dump()), "s.json");
  EXPECT_EQ(read.runs.size(), 6u);
  EXPECT_EQ(read.options.best_known, 12.5);
  EXPECT_EQ(read.options.reference, "ea");
  const nlohmann::json again = study_file_json(job, outcome, statistics_of(read), "fopid_tune study", 0.0);
  EXPECT_EQ(again.dump(), file.dump());
  EXPECT_TRUE(file["robust"].is_null());
  EXPECT_FALSE(read.robust.has_value());
  // A file of schema /1 (before robust studies: no "robust") still reads, to the same runs.
  nlohmann::json v1 = file;
  v1["schema"] = kStudySchemaV1;
  v1.erase("robust");
  EXPECT_EQ(study_file_from_json(v1, "v1.json").runs.size(), 6u);
  v1["schema"] = "fopid-tune/study/3";
  EXPECT_THAT([&] { study_file_from_json(v1, "v3.json"); },
              ThrowsMessage<InputError>(HasSubstr("expected \"fopid-tune/study/2\" or \"fopid-tune/study/1\"")));
}

TEST(FixedParameters, ParseApplyAndRefuse) {
  const FixedParameters fixed = parse_fixed_parameters("a=1, b=0.5", "--fix");
  EXPECT_EQ(fixed.to_string(), "a=1,b=0.5");
  EXPECT_EQ(fixed.to_json(), nlohmann::json({{"a", 1.0}, {"b", 0.5}}));
  Bounds box = paper_bounds();
  fixed.apply_to_bounds(box, "--fix");
  EXPECT_EQ(box.lower[3], 1.0);
  EXPECT_EQ(box.upper[3], 1.0);
  EXPECT_EQ(box.lower[4], 0.5);
  EXPECT_EQ(box.upper[4], 0.5);
  EXPECT_EQ(box.upper[0], 20.0);
  EXPECT_EQ(fixed.apply_to_point({1, 2, 3, 0.7, 0.1}), (ParameterVector{1, 2, 3, 1, 0.5}));
  EXPECT_TRUE(parse_fixed_parameters("", "--fix").empty());
  Bounds other = paper_bounds();
  EXPECT_THROW(parse_fixed_parameters("a=1.5", "--fix").apply_to_bounds(other, "--fix"), InputError);
  EXPECT_EQ(other.lower[3], 0.0) << "a refused fix leaves the bounds";
  for (const char* bad : {"a", "a=1,a=1", "q=1", "Kp=-1", "b=2.5", "a=x", "a=inf"}) {
    EXPECT_THROW(parse_fixed_parameters(bad, "--fix"), InputError) << bad;
  }
  EXPECT_THROW(fixed.merged_with(parse_fixed_parameters("b=1", "v"), "v"), InputError);
  EXPECT_EQ(fixed.merged_with(parse_fixed_parameters("Ki=0", "v"), "v").to_string(), "Ki=0,a=1,b=0.5");
}

TEST(FixedParameters, EveryOptimiserKeepsThemExactlyAndSpendsTheBudget) {
  for (const std::string optimizer : {"ea", "crs2", "isres", "esch"}) {
    StudyJob job = small_study({optimizer}, 1, 150, 0);
    job.fixed = parse_fixed_parameters("Ki=0,a=1", "--fix");
    job.run.initial = job.fixed.apply_to_point(*job.run.initial);
    const StudyOutcome outcome = run_study_job(job);
    ASSERT_EQ(outcome.runs.size(), 1u);
    const RunResult& r = outcome.runs[0].result;
    EXPECT_EQ(r.evaluations, 150) << optimizer;
    EXPECT_EQ(r.stop_reason, StopReason::budget_spent) << optimizer;
    for (const HistoryEntry& h : r.history) {
      EXPECT_EQ(h.point[1], 0.0) << optimizer;
      EXPECT_EQ(h.point[3], 1.0) << optimizer;
    }
    // The free parameters moved off the initial point.
    EXPECT_NE(r.best_point[0], 1.0) << optimizer;
  }
}

TEST(StudyVariants, ParsedByNameOrWithTheirFixes) {
  const auto v = parse_study_variants("pid:a=1,b=1;fopid:;pd_b:Ki=0,a=1;pi_a", "--variants");
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].name, "pid");
  EXPECT_EQ(v[0].fixed.to_string(), "a=1,b=1");
  EXPECT_TRUE(v[1].fixed.empty());
  EXPECT_EQ(v[2].fixed.to_string(), "Ki=0,a=1");
  EXPECT_EQ(v[3].fixed.to_string(), "Kd=0,b=1");
  for (const char* bad : {"", "foo", "pid:a=1;pid:", "pid:a=1;;fopid:", "P:a=1", "pid:a=3", ":a=1"}) {
    EXPECT_THROW(parse_study_variants(bad, "--variants"), InputError) << bad;
  }
}

TEST(StudyVariants, GroupedByVariantAndComparedAgainstFopid) {
  StudyJob job = small_study({"ea"}, 2, 80, 0);
  job.variants = parse_study_variants("pid;fopid", "--variants");
  EXPECT_EQ(study_reference(job), "fopid");
  const StudyOutcome outcome = run_study_job(job);
  ASSERT_EQ(outcome.runs.size(), 4u);
  EXPECT_EQ(outcome.runs[0].spec.group, "pid");
  EXPECT_EQ(outcome.runs[3].spec.group, "fopid");
  EXPECT_EQ(outcome.runs[0].result.best_point[3], 1.0);
  EXPECT_EQ(outcome.runs[0].result.best_point[4], 1.0);
  const StudyStatistics s = compute_study_statistics(study_runs(outcome), study_options(job, {}));
  ASSERT_EQ(s.optimizers.size(), 2u);
  EXPECT_TRUE(s.optimizers[0].rank_sum.has_value());
  job.optimizers = {"crs2", "ea"};
  EXPECT_EQ(study_reference(job), "fopid/ea");
  EXPECT_EQ(plan_study(job).size(), 8u);
}

TEST(Study, RefusesBadJobsBeforeAnyWork) {
  StudyJob job = small_study({"ea"}, 0, 80, 0);
  EXPECT_THROW(run_study_job(job), InputError);
  job.seeds = 2;
  job.optimizers = {"ea", "pso2"};
  EXPECT_THROW(job.validate(), InputError);
  job.optimizers = {"ea", "ea"};
  EXPECT_THROW(job.validate(), InputError);
  job.optimizers = {"ea"};
  job.fixed = parse_fixed_parameters("Kp=21", "--fix");
  try {
    job.validate();
    FAIL() << "a fixed value outside the bounds";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("StudyJob::fixed Kp = 21: must lie inside the bounds [0, 20]"));
  }
}

// Asks for a stop once `after` runs have finished.
class StopAfterRuns final : public RunObserver {
 public:
  explicit StopAfterRuns(int after) : after_(after) {}
  void run_finished(const RunResult&) override { ++finished_; }
  bool stop_requested() override { return finished_ >= after_; }

 private:
  int after_;
  int finished_ = 0;
};

TEST(Study, AStopKeepsTheFinishedRunsAsTheyWouldBe) {
  const StudyJob full_job = small_study({"ea"}, 5, 100, 1);
  const StudyOutcome full = run_study_job(full_job);
  StudyJob job = full_job;
  StopAfterRuns stop(2);
  job.observer = &stop;
  const StudyOutcome cut = run_study_job(job);
  EXPECT_TRUE(cut.interrupted);
  EXPECT_EQ(cut.planned_runs, 5);
  ASSERT_EQ(cut.runs.size(), 2u);
  for (std::size_t i = 0; i < cut.runs.size(); ++i) {
    EXPECT_EQ(cut.runs[i].spec.seed, full.runs[i].spec.seed);
    expect_same_run(cut.runs[i].result, full.runs[i].result);
  }
}

}  // namespace
}  // namespace fopid
