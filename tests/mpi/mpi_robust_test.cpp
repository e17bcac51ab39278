// Robust jobs (--uncertainty) under `mpirun --oversubscribe -np N fopid_tune ...` (CTest runs
// these with the variables that let OpenMPI run as root): the candidate × draw × scenario items
// go over the ranks, each rank making the draws again from their keys, so a robust tune job
// (with its held-out validation), `simulate --draws` and `eval --uncertainty` give the bytes of
// one process for any rank and thread count, and so does a robust study; a robust checkpoint resumes on another N; a killed
// rank ends the job with one line and no orphan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpi/mpi_test_support.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::TempDir;
using namespace mpi_testing;

const std::string kRobust =
    "--scenario circle,s_shape,line_disturbed --budget 80 --seed 3 --quiet --uncertainty default "
    "--samples 5 --risk cvar:0.8 --validate 150";

TEST(MpiRobust, ThreeRanksGiveTheRobustResultBytesOfOneProcessForAnyThreadCount) {
  TempDir dir;
  const auto one = run_cli(kRobust + " --threads 1 --out " + dir.file("one.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto single = nlohmann::json::parse(read_file(dir.file("one.json")));
  ASSERT_EQ(single["robust"]["validation"]["draws"], 150) << "the held-out validation ran";
  EXPECT_EQ(single["ranks"], 1);
  for (const char* threads : {"1", "2"}) {
    const std::string out = dir.file(std::string("three-") + threads + ".json");
    const auto three = run_mpi(3, kRobust + " --threads " + threads + " --out " + out);
    ASSERT_EQ(three.exit_code, 0) << three.err;
    EXPECT_EQ(repeatable_result(out), repeatable_result(dir.file("one.json"))) << threads << " threads";
    const auto j = nlohmann::json::parse(read_file(out));
    EXPECT_EQ(j["ranks"], 3) << "the draws went over the ranks";
    EXPECT_EQ(j["threads"], std::stoi(threads));
    EXPECT_EQ(three.out, one.out) << "Table 1 on stdout";
  }
}

// A robust study over ranks: each worker rebuilds the job, its uncertainty set, samples, risk and
// draw seed included, from the same command line, and runs whole runs on those draws.
TEST(MpiRobust, ARobustStudyOverThreeRanksWritesTheStudyOfOneProcess) {
  TempDir dir;
  const std::string job = "study --scenario line --variants 'pid:a=1,b=1;fopid:' --seeds 2 --budget 60 --quiet "
                          "--uncertainty default --samples 3 --risk mean --draw-seed 5";
  const auto one = run_cli(job + " --threads 2 --out " + dir.file("one.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto three = run_mpi(3, job + " --threads 1 --out " + dir.file("three.json"));
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(repeatable_study(dir.file("three.json")), repeatable_study(dir.file("one.json")));
  const auto j = nlohmann::json::parse(read_file(dir.file("three.json")));
  EXPECT_EQ(j["ranks"], 3);
  EXPECT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["robust"]["draw_seed"], 5);
}

TEST(MpiRobust, SimulateDrawsWritesTheFilesOfOneProcess) {
  TempDir dir;
  // 300 draws: three batches of draws (128, 128, 44).
  const std::string job = "simulate --scenario all --uncertainty default --draws 300 --seed 9 --gains paper";
  const auto one = run_cli(job + " --threads 1 --out " + dir.file("one"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto three = run_mpi(3, job + " --threads 2 --out " + dir.file("three"));
  ASSERT_EQ(three.exit_code, 0) << three.err;
  for (const char* file : {"draws.csv", "draws.json"}) {
    const std::string mine = read_file(dir.file(std::string("one/") + file));
    ASSERT_FALSE(mine.empty()) << file;
    EXPECT_EQ(read_file(dir.file(std::string("three/") + file)), mine) << file;
  }
  EXPECT_EQ(three.out, one.out) << "the summary on stdout";
  EXPECT_EQ(std::count(one.out.begin(), one.out.end(), '\n') > 3, true) << one.out;

  // Bad input is found on rank 0 before any draw: one line, exit status 2, nothing written.
  const std::string out = dir.file("bad");
  for (const auto& [flags, named] : std::vector<std::pair<std::string, std::string>>{
           {"--draws 0", "--draws = 0"}, {"--rank-timeout -1", "--rank-timeout = -1"}}) {
    const auto r = run_mpi(3, "simulate --scenario all --uncertainty default --gains paper --out " + out + " " + flags);
    EXPECT_TRUE(testing_support::refused_in_one_line(r, named)) << flags;
    EXPECT_FALSE(std::filesystem::exists(out)) << flags;
  }
}

TEST(MpiRobust, EvalWithUncertaintyAnswersAsOneProcessDoes) {
  const std::string input =
      "[{\"Kp\": 5.7, \"Ki\": 0.01, \"Kd\": 3.3, \"a\": 0.9, \"b\": 0.4}, "
      "{\"Kp\": 200, \"Ki\": 200, \"Kd\": 0, \"a\": 2, \"b\": 0}]\n"
      "{\"Kp\": 12, \"Ki\": 0.5, \"Kd\": 6, \"a\": 0.8, \"b\": 0.6}\n";
  const std::string job = "eval --scenario all --uncertainty default --samples 6 --seed 5";
  const auto one = run_cli(job + " --threads 1", input);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(line_count(one.out), 3);
  const auto three = run_mpi(3, job + " --threads 2", input);
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(three.out, one.out);
}

// A worker killed in the middle of a robust job: mpirun ends every rank within seconds (no
// orphan), rank 0 says so in one line, no result is written, and the last checkpoint resumes on
// one process and on 2 ranks to the uninterrupted result bit for bit.
TEST(MpiRobust, KilledRankEndsTheJobInOneLineAndItsCheckpointResumesOnOtherRankCounts) {
  TempDir dir;
  const std::string job =
      "--scenario circle,line --budget 2000 --seed 4 --quiet --threads 1 --uncertainty default "
      "--samples 4 --validate 100";
  const auto whole = run_cli(job + " --out " + dir.file("whole.json"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;

  const std::string checkpoint = dir.file("run.ckpt");
  std::string err;
  ASSERT_NO_FATAL_FAILURE(kill_a_worker_midway(dir, job, checkpoint, 2000, err));
  EXPECT_EQ(line_count(err), 1) << err;
  EXPECT_THAT(err, HasSubstr("fopid_tune: SIGTERM from mpirun (a rank ended"));
  expect_resumes_on_other_rank_counts(dir, job, checkpoint, dir.file("whole.json"));
}

}  // namespace
}  // namespace fopid
