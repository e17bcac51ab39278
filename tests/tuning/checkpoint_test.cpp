// Checkpoints: a job stopped after any generation (or between runs) and resumed gives the result
// of the uninterrupted job bit for bit; a checkpoint of another job, or a broken one, is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "fopid/outputs/results.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/fixed_parameters.hpp"
#include "fopid/tuning/optimizers/nlopt.hpp"
#include "fopid/tuning/tuning.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::rows;
using testing_support::TempDir;

TuneJob small_job(std::vector<std::string> optimizers, std::int64_t budget, int threads = 2) {
  TuneJob job;
  job.scenarios = testing_support::shortened_scenarios("line,circle");
  job.run.budget = budget;
  job.run.seed = 9;
  job.optimizers = std::move(optimizers);
  job.threads = threads;
  return job;
}

// The result file without what depends on how the run was executed.
std::string repeatable_part(const TuneJob& job, const TuneOutcome& outcome) {
  nlohmann::json j = tune_result_json(job, outcome, "");
  j.erase("threads");
  j.erase("ranks");
  for (auto& run : j["runs"]) run.erase("wall_seconds");
  return j.dump();
}

// Asks for a stop once `stop_when` is true after a batch of the optimiser running.
class StopWhen final : public RunObserver {
 public:
  explicit StopWhen(std::function<bool(const std::string&, const Progress&)> stop_when)
      : stop_when_(std::move(stop_when)) {}
  void run_started(const RunStart& start) override { optimizer_ = std::string(start.optimizer); }
  void batch_evaluated(const Progress& p) override { stop_ = stop_ || stop_when_(optimizer_, p); }
  bool stop_requested() override { return stop_; }

 private:
  std::function<bool(const std::string&, const Progress&)> stop_when_;
  std::string optimizer_;
  bool stop_ = false;
};

// Runs the job until `stop_when` says so after a batch (then the job stops before the next one).
TuneOutcome run_and_stop(TuneJob job, const std::function<bool(const std::string&, const Progress&)>& stop_when) {
  StopWhen observer(stop_when);
  job.observer = &observer;
  return run_tune_job(job);
}

TuneOutcome resume(TuneJob job, const std::string& file) {
  const Checkpoint checkpoint = load_checkpoint(file);
  job.resume_from = &checkpoint;
  job.resume_file = file;
  job.checkpoint_file = file;
  return run_tune_job(job);
}

// The parameter is the number of generations done before the stop; negative: counted from the
// end of the run (-1: all but the last).
class EaStoppedAfterGeneration : public ::testing::TestWithParam<int> {};

TEST_P(EaStoppedAfterGeneration, ResumesToTheUninterruptedResultBitForBit) {
  const TuneJob job = small_job({"ea"}, 400);
  const TuneOutcome whole = run_tune_job(job);
  const std::string uninterrupted = repeatable_part(job, whole);
  const auto total = static_cast<int>(whole.runs[0].result.generations.size());
  const int stop_after = GetParam() > 0 ? GetParam() : total + GetParam();
  ASSERT_GT(total, 7);

  TempDir dir;
  TuneJob checkpointed = job;
  checkpointed.checkpoint_file = dir.file("ck.json");
  int batches = 0;
  const TuneOutcome stopped =
      run_and_stop(checkpointed, [&](const std::string&, const Progress&) { return ++batches == stop_after; });
  ASSERT_EQ(stopped.runs.size(), 1u);
  EXPECT_EQ(stopped.runs[0].result.stop_reason, StopReason::interrupted);
  EXPECT_LT(stopped.runs[0].result.evaluations, 400);

  const Checkpoint checkpoint = load_checkpoint(dir.file("ck.json"));
  ASSERT_TRUE(checkpoint.current.has_value());
  EXPECT_EQ(checkpoint.current->state.generation, stop_after);
  EXPECT_EQ(checkpoint.current->problem.evaluations, stopped.runs[0].result.evaluations);
  EXPECT_TRUE(checkpoint.completed.empty());

  TuneJob resumed_job = job;
  resumed_job.threads = 1;  // the thread count changes nothing
  EXPECT_EQ(repeatable_part(job, resume(resumed_job, dir.file("ck.json"))), uninterrupted);
  // The finished job's checkpoint holds the whole run, and resuming it changes nothing.
  const Checkpoint finished = load_checkpoint(dir.file("ck.json"));
  EXPECT_FALSE(finished.current.has_value());
  ASSERT_EQ(finished.completed.size(), 1u);
  EXPECT_EQ(repeatable_part(job, resume(job, dir.file("ck.json"))), uninterrupted);
}

// After the first generation, in the middle, and before the last generations, where the
// population has shrunk and the last batch is cut to the remaining budget.
INSTANTIATE_TEST_SUITE_P(Generations, EaStoppedAfterGeneration, ::testing::Values(1, 2, 7, -2, -1));

// A job whose EA restarts mid-run (one free gain: the population converges well inside the
// budget, and a restart draws a new one), stopped a few generations after a restart and resumed:
// the checkpoint (schema /4) carries the evaluation at which the population was drawn again, and
// the resumed run is the uninterrupted one bit for bit. A restart evaluation lost, or reset on
// resume, would shrink the population on another schedule.
TEST(Checkpoint, AnEaRunResumesBitForBitAfterARestart) {
  TuneJob job = small_job({"ea"}, 600);
  job.scenarios = testing_support::shortened_scenarios("line");
  const FixedParameters fixed = parse_fixed_parameters("Kp=20,Ki=5,a=0,b=0.67", "--fix");
  fixed.apply_to_bounds(job.bounds, "--fix");
  job.run.initial = fixed.apply_to_point(*job.run.initial);
  const TuneOutcome whole = run_tune_job(job);
  const std::string uninterrupted = repeatable_part(job, whole);

  // The restarts: a generation larger than the one before it is a population drawn afresh.
  const std::vector<GenerationStats>& generations = whole.runs[0].result.generations;
  std::vector<std::int64_t> before = {0};  // evaluations before each generation
  for (const GenerationStats& g : generations) before.push_back(g.evaluations);
  std::vector<std::size_t> restarts;
  for (std::size_t g = 2; g < generations.size(); ++g) {
    if (before[g + 1] - before[g] > before[g] - before[g - 1]) restarts.push_back(g);
  }
  ASSERT_GE(restarts.size(), 2u) << "this job no longer restarts: choose another";

  for (const std::size_t restart : {restarts[0], restarts[1]}) {
    const int stop_after = static_cast<int>(restart) + 3;  // three generations of the new population
    ASSERT_LT(stop_after, static_cast<int>(generations.size()));
    TempDir dir;
    TuneJob checkpointed = job;
    checkpointed.checkpoint_file = dir.file("ck.json");
    int batches = 0;
    run_and_stop(checkpointed, [&](const std::string&, const Progress&) { return ++batches == stop_after; });
    const Checkpoint checkpoint = load_checkpoint(dir.file("ck.json"));
    ASSERT_TRUE(checkpoint.current.has_value());
    EXPECT_EQ(checkpoint.current->state.generation, stop_after);
    EXPECT_EQ(checkpoint.current->state.restart_evaluation, before[restart]) << "generation " << restart;
    EXPECT_EQ(checkpoint.current->problem.evaluations, before[static_cast<std::size_t>(stop_after)]);
    EXPECT_EQ(repeatable_part(job, resume(job, dir.file("ck.json"))), uninterrupted) << "generation " << restart;
  }
}

TEST(Checkpoint, ARobustJobResumesToTheUninterruptedResultBitForBit) {
  // The training draws are made again from the seed on resume (and on another thread count):
  // the resumed search meets the same draws, and the validation too.
  TuneJob job = small_job({"ea"}, 200);
  job.scenarios = testing_support::shortened_scenarios("line");
  job.robust = RobustSettings{};
  job.robust->uncertainty = resolve_uncertainty("default");
  job.robust->samples = 4;
  job.robust->validation_draws = 16;
  const std::string uninterrupted = repeatable_part(job, run_tune_job(job));
  EXPECT_THAT(uninterrupted, HasSubstr("\"paper (Table 1)\""));
  TempDir dir;
  TuneJob checkpointed = job;
  checkpointed.checkpoint_file = dir.file("ck.json");
  int batches = 0;
  const TuneOutcome stopped =
      run_and_stop(checkpointed, [&](const std::string&, const Progress&) { return ++batches == 2; });
  EXPECT_TRUE(stopped.validation.empty());  // an interrupted job is not validated
  TuneJob resumed_job = job;
  resumed_job.threads = 1;
  EXPECT_EQ(repeatable_part(job, resume(resumed_job, dir.file("ck.json"))), uninterrupted);
  // Another objective is another job.
  TuneJob other = job;
  other.robust->samples = 5;
  const Checkpoint checkpoint = load_checkpoint(dir.file("ck.json"));
  EXPECT_THAT([&] { check_checkpoint_fits(checkpoint, other, "ck.json"); },
              ThrowsMessage<InputError>(HasSubstr("ck.json: checkpoint of another job: robust.samples = 4 there, 5 in this run")));
  // So are the draws of another seed; the draw seed given as the run's seed is the default job.
  TuneJob drawn = job;
  drawn.robust->draw_seed = 4;  // the run's seed is 9
  EXPECT_THAT([&] { check_checkpoint_fits(checkpoint, drawn, "ck.json"); },
              ThrowsMessage<InputError>(HasSubstr("ck.json: checkpoint of another job: robust.draw_seed = (absent) there, 4 in this run")));
  drawn.robust->draw_seed = job.run.seed;
  EXPECT_NO_THROW(check_checkpoint_fits(checkpoint, drawn, "ck.json"));
  EXPECT_FALSE(load_checkpoint(dir.file("ck.json")).job["robust"].contains("draw_seed"));
}

TEST(Checkpoint, ResumesAJobOfSeveralOptimisersCutInAnNloptRun) {
  const TuneJob job = small_job({"ea", "crs2", "esch"}, 200, 1);
  const std::string uninterrupted = repeatable_part(job, run_tune_job(job));
  TempDir dir;
  TuneJob checkpointed = job;
  checkpointed.checkpoint_file = dir.file("ck.json");
  const TuneOutcome stopped = run_and_stop(checkpointed, [](const std::string& name, const Progress& p) {
    return name == "crs2" && p.evaluations == 120;
  });
  ASSERT_EQ(stopped.runs.size(), 2u);
  EXPECT_EQ(stopped.runs[0].result.stop_reason, StopReason::budget_spent);
  EXPECT_EQ(stopped.runs[1].result.stop_reason, StopReason::interrupted);
  const Checkpoint checkpoint = load_checkpoint(dir.file("ck.json"));
  ASSERT_EQ(checkpoint.completed.size(), 1u);  // the EA's run; crs2 is run again from its start
  EXPECT_EQ(checkpoint.completed[0].optimizer, "ea");
  EXPECT_FALSE(checkpoint.current.has_value());
  EXPECT_EQ(repeatable_part(job, resume(job, dir.file("ck.json"))), uninterrupted);
}

// pagmo's and random search's runs cannot be resumed mid-run either: a cut one is run again from
// its start (every pagmo seed is set from the run's seed), and the job's result is the same.
TEST(Checkpoint, ResumesAJobCutInAPagmoRunAndARandomRun) {
  for (const std::string cut : {"cmaes", "random"}) {
    const TuneJob job = small_job({"ea", cut, "sade"}, 120, 1);
    const std::string uninterrupted = repeatable_part(job, run_tune_job(job));
    TempDir dir;
    TuneJob checkpointed = job;
    checkpointed.checkpoint_file = dir.file("ck.json");
    const TuneOutcome stopped = run_and_stop(checkpointed, [&](const std::string& name, const Progress& p) {
      return name == cut && p.evaluations >= 60;
    });
    ASSERT_EQ(stopped.runs.size(), 2u) << cut;
    EXPECT_EQ(stopped.runs[1].result.stop_reason, StopReason::interrupted) << cut;
    const Checkpoint checkpoint = load_checkpoint(dir.file("ck.json"));
    ASSERT_EQ(checkpoint.completed.size(), 1u) << cut;
    EXPECT_FALSE(checkpoint.current.has_value()) << cut;
    EXPECT_EQ(repeatable_part(job, resume(job, dir.file("ck.json"))), uninterrupted) << cut;
  }
}

// A checkpoint with two finished runs (ea, crs2), cut in the third (esch).
struct CutInTheThirdRun {
  TuneJob job = small_job({"ea", "crs2", "esch"}, 200, 1);
  TempDir dir;
  nlohmann::json checkpoint;

  CutInTheThirdRun() {
    TuneJob checkpointed = job;
    checkpointed.checkpoint_file = dir.file("ck.json");
    run_and_stop(checkpointed, [](const std::string& name, const Progress& p) {
      return name == "esch" && p.evaluations == 120;
    });
    checkpoint = nlohmann::json::parse(testing_support::read_file(dir.file("ck.json")));
  }
};

TEST(Checkpoint, FinishedRunsKeepTheirClosedStopReasonPopulationAndDetails) {
  const CutInTheThirdRun cut;
  const Checkpoint read = checkpoint_from_json(cut.checkpoint, "ck.json");
  ASSERT_EQ(read.completed.size(), 2u);
  EXPECT_EQ(read.completed[0].stop_reason, StopReason::budget_spent);
  EXPECT_EQ(read.completed[0].population, 15);
  EXPECT_TRUE(read.completed[0].details.empty());
  EXPECT_EQ(read.completed[1].population, 60);
  EXPECT_EQ(read.completed[1].stop_message, "spent the budget of 200 evaluations");
  // CRS2 ends at the budget either by NLopt's own count (NLOPT_MAXEVAL_REACHED, 5) or by our
  // metered door stopping it (NLOPT_FORCED_STOP, -5), depending on where its last batch falls.
  EXPECT_THAT(NloptDetails::of(read.completed[1]).result_code, ::testing::AnyOf(5, -5));
  // Each field of a finished run is checked.
  const std::vector<std::pair<std::string, std::string>> broken = {
      {"stop_reason", "completed[1].stop_reason = \"xtol_reached\": must be one of: budget, interrupted, converged"},
      {"details", "completed[1].details = []: must be a JSON object"},
      {"population", "completed[1].population = 0: must be in [1,"}};
  for (const auto& [field, message] : broken) {
    nlohmann::json j = cut.checkpoint;
    j["completed"][1][field] = field == "stop_reason" ? nlohmann::json("xtol_reached")
                               : field == "details"   ? nlohmann::json::array()
                                                      : nlohmann::json(0);
    EXPECT_THAT([&] { checkpoint_from_json(j, "ck.json"); },
                ThrowsMessage<InputError>(HasSubstr("ck.json: " + message))) << field;
  }
}

// A checkpoint as version /1 of the schema wrote it still resumes, to the same result.
TEST(Checkpoint, SchemaOneIsStillRead) {
  const CutInTheThirdRun cut;
  nlohmann::json old = cut.checkpoint;
  old["schema"] = kCheckpointSchemaV1;
  for (auto& run : old["completed"]) {
    run["nlopt_result_code"] = run["details"].value("nlopt_result_code", 0);
    for (const char* key : {"details", "population", "stop_message"}) run.erase(key);
  }
  old["completed"][1]["stop_reason"] = "budget";
  testing_support::write_file(cut.dir.file("old.json"), old.dump());
  const Checkpoint read = load_checkpoint(cut.dir.file("old.json"));
  EXPECT_EQ(read.completed[1].details, checkpoint_from_json(cut.checkpoint, "ck.json").completed[1].details);
  EXPECT_EQ(read.completed[0].population, 0) << "not in /1: filled in from the job on resume";
  EXPECT_EQ(repeatable_part(cut.job, resume(cut.job, cut.dir.file("old.json"))),
            repeatable_part(cut.job, run_tune_job(cut.job)));
  // /1's NLopt names as stop reasons.
  old["completed"][1]["stop_reason"] = "failure: a message of NLopt";
  const Checkpoint failed = checkpoint_from_json(old, "old.json");
  EXPECT_EQ(failed.completed[1].stop_reason, StopReason::failed);
  EXPECT_EQ(failed.completed[1].stop_message, "NLopt: a message of NLopt");
  old["completed"][1]["stop_reason"] = "xtol_reached";
  EXPECT_EQ(checkpoint_from_json(old, "old.json").completed[1].stop_reason, StopReason::converged);
  old["completed"][1]["stop_reason"] = "sideways";
  EXPECT_THAT([&] { checkpoint_from_json(old, "old.json"); },
              ThrowsMessage<InputError>(HasSubstr("completed[1].stop_reason = \"sideways\": unknown stop reason")));
}

TEST(Checkpoint, RoundTripsThroughJsonExactly) {
  TempDir dir;
  TuneJob job = small_job({"ea", "crs2"}, 150);
  job.checkpoint_file = dir.file("ck.json");
  run_and_stop(job, [](const std::string& name, const Progress& p) {
    return name == "ea" && p.evaluations >= 100;
  });
  const nlohmann::json written = nlohmann::json::parse(testing_support::read_file(dir.file("ck.json")));
  EXPECT_EQ(written["schema"], kCheckpointSchema);
  const Checkpoint read = checkpoint_from_json(written, "ck.json");
  EXPECT_EQ(checkpoint_to_json(read).dump(), written.dump());
  ASSERT_TRUE(read.current.has_value());
  std::mt19937_64 engine = read.current->state.engine;
  std::mt19937_64 again = checkpoint_from_json(written, "ck.json").current->state.engine;
  EXPECT_EQ(engine(), again());
  EXPECT_EQ(read.job, job_identity_json(job));
}

// An EA state in progress from a file of schema /3, /2 or /1 was made by an earlier version of
// the EA: refused, naming the schema, rather than resumed into a run neither EA makes.
TEST(Checkpoint, AnEaStateOfAnEarlierSchemaIsRefused) {
  TempDir dir;
  TuneJob job = small_job({"ea"}, 150);
  job.checkpoint_file = dir.file("ck.json");
  run_and_stop(job, [](const std::string&, const Progress& p) { return p.evaluations >= 100; });
  nlohmann::json written = nlohmann::json::parse(testing_support::read_file(dir.file("ck.json")));
  ASSERT_FALSE(written["current"].is_null());
  EXPECT_NO_THROW(checkpoint_from_json(written, "ck.json"));
  for (const char* old : {kCheckpointSchemaV3, kCheckpointSchemaV2, kCheckpointSchemaV1}) {
    written["schema"] = old;
    EXPECT_THAT([&] { checkpoint_from_json(written, "ck.json"); },
                ThrowsMessage<InputError>(HasSubstr(
                    "ck.json: current (schema \"" + std::string(old) +
                    "\"): an EA run in progress saved by an earlier version of the EA, which this "
                    "EA cannot go on from; run the job again from its start")));
  }
}

TEST(Checkpoint, NloptOnlyJobsCannotBeCheckpointed) {
  TuneJob job = small_job({"crs2"}, 50);
  job.checkpoint_file = "unused.json";
  EXPECT_THAT([&] { job.validate(); },
              ThrowsMessage<InputError>(HasSubstr(
                  "TuneJob::checkpoint_file with TuneJob::optimizers crs2: none of these runs can "
                  "be checkpointed or resumed")));
  job.checkpoint_file.clear();
  const Checkpoint checkpoint;
  job.resume_from = &checkpoint;
  job.optimizers = {"crs2", "esch"};
  EXPECT_THAT([&] { job.validate(); }, ThrowsMessage<InputError>(HasSubstr(
                                           "TuneJob::resume_from with TuneJob::optimizers crs2,esch")));
}

// A checkpoint made for `made`, resumed with `changed`: the message names the first difference.
struct OtherJob {
  std::string name;
  std::function<void(TuneJob&)> change;
  std::string message;
};
void PrintTo(const OtherJob& p, std::ostream* os) { *os << p.name; }

class CheckpointOfAnotherJob : public ::testing::TestWithParam<OtherJob> {};

TEST_P(CheckpointOfAnotherJob, IsRefusedNamingTheDifference) {
  TempDir dir;
  TuneJob job = small_job({"ea"}, 120);
  job.checkpoint_file = dir.file("ck.json");
  run_and_stop(job, [](const std::string&, const Progress& p) { return p.evaluations >= 60; });
  TuneJob changed = small_job({"ea"}, 120);
  GetParam().change(changed);
  EXPECT_THAT([&] { resume(changed, dir.file("ck.json")); },
              ThrowsMessage<InputError>(HasSubstr(dir.file("ck.json") + ": checkpoint of another job: " +
                                                  GetParam().message)));
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, CheckpointOfAnotherJob,
    ::testing::ValuesIn(std::vector<OtherJob>{
        OtherJob{"budget", [](TuneJob& j) { j.run.budget = 300; }, "budget = 120 there, 300 in this run"},
        OtherJob{"seed", [](TuneJob& j) { j.run.seed = 10; }, "seed = 9 there, 10 in this run"},
        OtherJob{"population", [](TuneJob& j) { j.run.population = 12; }, "population = 0 there, 12 in this run"},
        OtherJob{"initial", [](TuneJob& j) { (*j.run.initial)[1] = 0.5; }, "initial.Ki = 1.0 there, 0.5 in this run"},
        OtherJob{"bounds", [](TuneJob& j) { j.bounds.upper[0] = 30; }, "bounds.Kp[1] = 20.0 there, 30.0 in this run"},
        OtherJob{"criterion", [](TuneJob& j) { j.simulation.criterion = Criterion::ise; },
                 "simulation.criterion = \"iae\" there, \"ise\" in this run"},
        OtherJob{"error_cap", [](TuneJob& j) { j.simulation.error_cap = 5; }, "simulation.error_cap = 10.0 there, 5.0 in this run"},
        OtherJob{"optimizers", [](TuneJob& j) { j.optimizers = {"ea", "crs2"}; }, "optimizers = [\"ea\"] there"},
        OtherJob{"scenarios", [](TuneJob& j) { j.scenarios.pop_back(); }, "scenarios = "},
        OtherJob{"scenario_field", [](TuneJob& j) { j.scenarios[1].robot.tau_max_N_m = 0.5; },
                 "scenarios[1].robot.tau_max_N_m = null there, 0.5 in this run"}}));

// A broken checkpoint file: each change to a good one, and the message it gets.
struct BrokenCheckpoint {
  std::string pointer;     // JSON pointer of the changed field
  std::string value;       // the new value as JSON text; empty: the field is removed
  std::string message;
};
void PrintTo(const BrokenCheckpoint& p, std::ostream* os) { *os << p.pointer << " " << p.value; }

class BrokenCheckpointFile : public ::testing::TestWithParam<BrokenCheckpoint> {};

TEST_P(BrokenCheckpointFile, IsRefusedNamingTheField) {
  TempDir dir;
  TuneJob job = small_job({"ea"}, 200);
  job.checkpoint_file = dir.file("ck.json");
  run_and_stop(job, [](const std::string&, const Progress& p) { return p.evaluations >= 100; });
  nlohmann::json j = nlohmann::json::parse(testing_support::read_file(dir.file("ck.json")));
  const nlohmann::json::json_pointer pointer(GetParam().pointer);
  if (GetParam().value.empty()) {
    j[pointer.parent_pointer()].erase(pointer.back());
  } else {
    j[pointer] = nlohmann::json::parse(GetParam().value);
  }
  testing_support::write_file(dir.file("broken.json"), j.dump());
  job.checkpoint_file.clear();
  EXPECT_THAT([&] { resume(job, dir.file("broken.json")); },
              ThrowsMessage<InputError>(HasSubstr(GetParam().message)));
}

const char* const kBrokenCheckpointFileCases[][3] = {
    {"/schema", "\"fopid-tune/result/1\"", "schema = \"fopid-tune/result/1\": not a checkpoint"},
    {"/job", "", "job: missing"},
    {"/current/costs/0", "\"x\"", "current.costs[0] = \"x\": must be a finite number"},
    {"/current/costs", "[1, 2]", "current: costs has 2 entries for a population of"},
    {"/current/population/0", "[1, 2]", "current.population[0] = [1,2]: must be an array of 5 numbers"},
    {"/current/population/0", "[99, 1, 1, 0.5, 0.5]", "current: population[0] lies outside the bounds"},
    {"/current/engine", "\"1 2 3\"", "current.engine = \"1 2 3\": must be the text form of a std::mt19937_64"},
    {"/current/memory_position", "99", "current: memory_position 99 is not below 6"},
    {"/current/restart_evaluation", "", "current.restart_evaluation: missing"},
    {"/current/restart_evaluation", "-1", "current.restart_evaluation = -1: must be in [0,"},
    {"/current/restart_evaluation", "100", "current: restart_evaluation 100 does not lie in [0, the evaluations 100)"},
    {"/current/restart_evaluation", "95", "evaluations since it was drawn"},
    {"/current/memory_F/0", "0", "current: memory_F[0] does not lie in (0, 1]"},
    {"/current/generation", "0", "current.generation = 0: must be in [1,"},
    {"/current/problem/evaluations", "100000", "current.problem: 100000 evaluations lie outside [0, the budget 200]"},
    {"/current/problem/history", "[]", "current.problem: the history must be empty exactly when no evaluation is done"},
    {"/current/problem/best_cost", "0.5", "current.problem: the best point and cost are not those of the last history entry"},
    {"/current/wall_seconds", "-1", "current.wall_seconds = -1: must be >= 0"},
    {"/current/colour", "1", "current.colour = 1: unknown field"},
    {"/completed", "{}", "completed = {}: must be an array"}
};

INSTANTIATE_TEST_SUITE_P(Catalogue, BrokenCheckpointFile,
                         ::testing::ValuesIn(rows<BrokenCheckpoint>(kBrokenCheckpointFileCases)));

TEST(Checkpoint, AnEngineStateOfZerosIsRefused) {
  TempDir dir;
  TuneJob job = small_job({"ea"}, 200);
  job.checkpoint_file = dir.file("ck.json");
  run_and_stop(job, [](const std::string&, const Progress& p) { return p.evaluations >= 100; });
  nlohmann::json j = nlohmann::json::parse(testing_support::read_file(dir.file("ck.json")));
  std::string zeros;
  for (std::size_t i = 0; i < std::mt19937_64::state_size; ++i) zeros += "0 ";
  j["current"]["engine"] = zeros + "312";
  testing_support::write_file(dir.file("zeros.json"), j.dump());
  job.checkpoint_file.clear();
  EXPECT_THAT([&] { resume(job, dir.file("zeros.json")); },
              ThrowsMessage<InputError>(HasSubstr("current: the engine's state is all zeros")));
}

}  // namespace
}  // namespace fopid
