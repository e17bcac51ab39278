// tune --plant --checkpoint / --resume (docs/plants.md, "Checkpoints"): a run stopped after any
// generation and resumed gives the uninterrupted run's result bit for bit; a robot's checkpoint is
// refused by a plant run and the reverse, and a checkpoint of another plant, controller or
// setting is refused in one line naming what differs.
//
// The stopped run is made here, through the library (the EA on the PlantTuningProblem that tune
// --plant builds, with a CheckpointWriter), so that where it stops does not depend on timing; the
// command line then resumes from its checkpoint, whose job must be the one the command builds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/siso_plant.hpp"
#include "fopid/sim/siso_scenario.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/checkpoint_writer.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::TempDir;
using testing_support::write_file;

const std::string kJob = "tune --plant '1/(s+1)^3' --task both --fix b=1 --budget 120 --population 8 --seed 3 --quiet ";

// Asks for a stop after `batches` batches.
class StopAfter final : public RunObserver {
 public:
  explicit StopAfter(int batches) : left_(batches) {}
  void batch_evaluated(const Progress&) override { --left_; }
  bool stop_requested() override { return left_ <= 0; }

 private:
  int left_;
};

// kJob's EA run through the library, stopped after `generations` generations, its checkpoint in
// `file` (the job identity the command line builds for kJob).
void stopped_run(int generations, const std::string& file) {
  const SisoPlant plant = parse_siso_plant("1/(s+1)^3", "--plant");
  const std::vector<SisoScenario> scenarios = {make_siso_scenario(plant, SisoTask::setpoint),
                                               make_siso_scenario(plant, SisoTask::load)};
  const SisoOptions options;
  const Bounds bounds = plant_bounds(plant_default_bounds(plant.transfer, SisoControllerForm::fopid),
                                     SisoControllerForm::fopid, "", "b=1");
  RunOptions run;
  run.budget = 120;
  run.seed = 3;
  run.population = 8;
  PlantTuningProblem problem(scenarios, options, bounds, run.budget, 1, PlantConstraints{});
  CheckpointWriter writer(file,
                          plant_job_identity_json(scenarios, options, bounds, run, {"ea"}, PlantConstraints{},
                                                  std::nullopt, nullptr),
                          {});
  StopAfter stop(generations);
  ObserverList observers{&stop, &writer};
  const RunResult result = make_optimizer("ea")->run(problem, run, &observers);
  ASSERT_EQ(result.stop_reason, StopReason::interrupted);
  ASSERT_LT(result.evaluations, 120);
}

class PlantRunStoppedAfterGeneration : public ::testing::TestWithParam<int> {};

TEST_P(PlantRunStoppedAfterGeneration, ResumesToTheUninterruptedResultBitForBit) {
  TempDir dir;
  const auto whole = run_cli(kJob + "--out " + dir.file("whole.json"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  stopped_run(GetParam(), dir.file("ck.json"));
  const Checkpoint saved = load_checkpoint(dir.file("ck.json"));
  ASSERT_TRUE(saved.current.has_value());
  EXPECT_EQ(saved.current->state.generation, GetParam());
  // On another thread count, checkpointing on: the uninterrupted result, and a finished checkpoint.
  const auto resumed = run_cli(kJob + "--threads 2 --resume " + dir.file("ck.json") + " --checkpoint " +
                               dir.file("ck.json") + " --out " + dir.file("resumed.json"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(repeatable_result(dir.file("resumed.json")), repeatable_result(dir.file("whole.json")));
  const Checkpoint finished = load_checkpoint(dir.file("ck.json"));
  EXPECT_FALSE(finished.current.has_value());
  ASSERT_EQ(finished.completed.size(), 1u);
  EXPECT_EQ(finished.completed[0].evaluations, 120);
  // Resuming the finished checkpoint runs nothing more: the same result again.
  const auto again = run_cli(kJob + "--resume " + dir.file("ck.json") + " --out " + dir.file("again.json"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(repeatable_result(dir.file("again.json")), repeatable_result(dir.file("whole.json")));
}

INSTANTIATE_TEST_SUITE_P(Generations, PlantRunStoppedAfterGeneration, ::testing::Values(1, 4, 12));

TEST(CliPlantResume, TheCheckpointOfAWholeRunHoldsItsResult) {
  TempDir dir;
  const auto r = run_cli(kJob + "--checkpoint " + dir.file("ck.json") + " --out " + dir.file("t.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(dir.file("t.json")));
  const Checkpoint saved = load_checkpoint(dir.file("ck.json"));
  EXPECT_EQ(saved.job["kind"], "plant");
  ASSERT_EQ(saved.completed.size(), 1u);
  EXPECT_EQ(nlohmann::json(saved.completed[0].best_cost).dump(), result["runs"][0]["best_cost"].dump());
  EXPECT_EQ(saved.completed[0].best_point[0], result["gains"]["Kp"].get<double>());
}

TEST(CliPlantResume, ARobotCheckpointIsRefusedByAPlantRunAndTheReverse) {
  TempDir dir;
  const auto robot = run_cli("tune --scenario line --budget 8 --population 8 --quiet --checkpoint " + dir.file("robot.json") +
                             " --out " + dir.file("r.json"));
  ASSERT_EQ(robot.exit_code, 0) << robot.err;
  const auto plant = run_cli(kJob + "--checkpoint " + dir.file("plant.json") + " --out " + dir.file("p.json"));
  ASSERT_EQ(plant.exit_code, 0) << plant.err;
  write_file(dir.file("out.json"), "previous\n");
  EXPECT_TRUE(refused_in_one_line(run_cli(kJob + "--resume " + dir.file("robot.json") + " --out " + dir.file("out.json")),
                                  dir.file("robot.json") + ": checkpoint of the robot's job, not of a plant's: resume it on the robot"));
  EXPECT_TRUE(refused_in_one_line(run_cli("tune --scenario line --budget 8 --population 8 --quiet --resume " +
                                          dir.file("plant.json") + " --out " + dir.file("out.json")),
                                  dir.file("plant.json") + ": checkpoint of a plant's job, not of the robot's"));
  EXPECT_EQ(read_file(dir.file("out.json")), "previous\n");
}

struct OtherPlantJob {
  std::string resumed;  // kJob's flags changed so
  std::string message;  // after "checkpoint of another job: "
};

TEST(CliPlantResume, ACheckpointOfAnotherPlantControllerOrSettingIsRefusedNamingIt) {
  TempDir dir;
  const auto made = run_cli(kJob + "--checkpoint " + dir.file("ck.json") + " --out " + dir.file("made.json"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const std::vector<OtherPlantJob> cases = {
      {"--plant '1/(s+1)^2'", "plant.denominator"},
      {"--controller fopid_series --fix nu=1", "controller.form = \"fopid\" there, \"fopid_series\" in this run"},
      {"--derivative-filter 0.1", "controller.derivative_filter_s = null there, 0.1 in this run"},
      {"--task setpoint", "tasks = "},
      {"--horizon 30", "tasks[0].horizon_s = 60.0 there, 30.0 in this run"},
      {"--budget 200", "budget = 120 there, 200 in this run"},
      {"--seed 4", "seed = 3 there, 4 in this run"},
      {"--criterion ise", "criterion = \"iae\" there, \"ise\" in this run"},
      {"--fix b=0.9", "bounds.b[0] = 1.0 there, 0.9 in this run"},
      {"--max-sensitivity 1.4", "constraints.max_sensitivity = null there, 1.4 in this run"},
      {"--uncertainty K=0.2 --samples 2 --validate 0", "robust = null there, {"},
      {"--optimizer ea,neldermead", "optimizers = [\"ea\"] there, [\"ea\",\"neldermead\"] in this run"},
  };
  for (const OtherPlantJob& c : cases) {
    SCOPED_TRACE(c.resumed);
    write_file(dir.file("out.json"), "previous\n");
    std::string job = kJob;
    if (c.resumed.rfind("--plant", 0) == 0) job.replace(job.find("--plant '1/(s+1)^3'"), 19, "");
    if (c.resumed.find("--fix") != std::string::npos) job.replace(job.find("--fix b=1"), 9, "");
    if (c.resumed.find("--task") != std::string::npos) job.replace(job.find("--task both"), 11, "");
    if (c.resumed.find("--budget") != std::string::npos) job.replace(job.find("--budget 120"), 12, "");
    if (c.resumed.find("--seed") != std::string::npos) job.replace(job.find("--seed 3"), 8, "");
    const auto resumed = run_cli(job + c.resumed + " --resume " + dir.file("ck.json") + " --out " + dir.file("out.json"));
    EXPECT_TRUE(refused_in_one_line(resumed, dir.file("ck.json") + ": checkpoint of another job: " + c.message));
    EXPECT_EQ(read_file(dir.file("out.json")), "previous\n");
  }
}

}  // namespace
}  // namespace fopid
