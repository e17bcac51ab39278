// `mpirun --oversubscribe -np N fopid_tune ...` (CTest runs these with the variables that let
// OpenMPI run as root): the result bytes of one process for any rank and thread count, eval's
// answers, a checkpoint of 3 ranks resumed on 1 and 2, a killed and a stopped rank, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpi/mpi_test_support.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::Background;
using testing_support::read_file;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::TempDir;
using testing_support::wait_until;
using namespace mpi_testing;

const std::string kNominal = "--scenario circle,s_shape,line_disturbed --budget 400 --seed 3 --quiet";

TEST(MpiRun, ThreeRanksGiveTheResultBytesOfOneProcessForAnyThreadCount) {
  TempDir dir;
  const auto one = run_cli(kNominal + " --threads 1 --out " + dir.file("one.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (const char* threads : {"1", "2"}) {
    const std::string out = dir.file(std::string("three-") + threads + ".json");
    const auto three = run_mpi(3, kNominal + " --threads " + threads + " --out " + out);
    ASSERT_EQ(three.exit_code, 0) << three.err;
    EXPECT_EQ(repeatable_result(out), repeatable_result(dir.file("one.json"))) << threads << " threads";
    const auto j = nlohmann::json::parse(read_file(out));
    EXPECT_EQ(j["ranks"], 3);
    EXPECT_EQ(j["threads"], std::stoi(threads));
    EXPECT_EQ(three.out, one.out) << "Table 1 on stdout";
  }
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("one.json")))["ranks"], 1);
}

// NLopt's optimisers ask for one candidate a batch: 3 items, one on each rank.
TEST(MpiRun, NloptRunsGiveTheResultBytesOfOneProcess) {
  TempDir dir;
  for (const char* optimizer : {"crs2", "isres"}) {
    const std::string job = std::string("--scenario circle,s_shape,line_disturbed --budget 150 ") +
                            "--seed 3 --quiet --threads 1 --optimizer " + optimizer;
    const auto one = run_cli(job + " --out " + dir.file("one.json"));
    ASSERT_EQ(one.exit_code, 0) << one.err;
    const auto three = run_mpi(3, job + " --out " + dir.file("three.json"));
    ASSERT_EQ(three.exit_code, 0) << three.err;
    EXPECT_EQ(repeatable_result(dir.file("three.json")), repeatable_result(dir.file("one.json")))
        << optimizer;
  }
}

// The tracking-effort front: every candidate's closed loops go over the ranks, and the archive
// is built on rank 0 in evaluation order, so the front is the one process's.
TEST(MpiRun, AParetoFrontIsTheOneProcesssBytes) {
  TempDir dir;
  const std::string job = "--scenario circle,line --budget 200 --seed 3 --quiet --threads 1 "
                          "--objectives iae,effort --optimizer nsga2";
  const auto one = run_cli(job + " --out " + dir.file("one.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto three = run_mpi(3, job + " --out " + dir.file("three.json"));
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(repeatable_result(dir.file("three.json")), repeatable_result(dir.file("one.json")));
  EXPECT_FALSE(nlohmann::json::parse(read_file(dir.file("three.json")))["pareto"].empty());
}

TEST(MpiRun, EvalAnswersAsOneProcessDoes) {
  const std::string input =
      "[{\"Kp\": 5.7, \"Ki\": 0.01, \"Kd\": 3.3, \"a\": 0.9, \"b\": 0.4}, "
      "{\"Kp\": 1, \"Ki\": 1, \"Kd\": 1, \"a\": 0.7, \"b\": 0.1}, "
      "{\"Kp\": 200, \"Ki\": 200, \"Kd\": 0, \"a\": 2, \"b\": 0}]\n"
      "{\"Kp\": 12, \"Ki\": 0.5, \"Kd\": 6, \"a\": 0.8, \"b\": 0.6}\n"
      "{\"Kp\": -1, \"Ki\": 0.5, \"Kd\": 6, \"a\": 0.8, \"b\": 0.6}\n";
  const auto one = run_cli("eval --scenario all --threads 1", input);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(line_count(one.out), 5);
  const auto three = run_mpi(3, "eval --scenario all --threads 1", input);
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(three.out, one.out);
}

// eval --gains FILE: every rank restores the controller the file records (here the offset point
// with a latency and a derivative filter), so the answers are the single process's, and not those
// of the flags' defaults.
TEST(MpiRun, EvalWithTheGainsOfARecordedControllerAnswersAsOneProcessDoes) {
  TempDir dir;
  const auto exported = run_cli("export 4,0.5,4,0.9,0.8 --controller offset_point --latency 1 --derivative-filter 0.05 "
                                "--format json --out " + dir.file("g.json"));
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const std::string input =
      "[{\"Kp\": 4, \"Ki\": 0.5, \"Kd\": 4, \"a\": 0.9, \"b\": 0.8}, {\"Kp\": 3, \"Ki\": 0.3, \"Kd\": 3, "
      "\"a\": 0.9, \"b\": 0.8}, {\"Kp\": 6, \"Ki\": 0.2, \"Kd\": 5, \"a\": 0.7, \"b\": 0.9}]\n";
  const std::string job = "eval --threads 1 --gains " + dir.file("g.json");
  const auto one = run_cli(job, input);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto three = run_mpi(3, job, input);
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(three.out, one.out);
  EXPECT_NE(run_cli("eval --threads 1", input).out, one.out);
}

// A study over ranks: every run is one item, run on one thread of some rank and sent back whole;
// the study file and the CSV are the single process's, but for how the runs were spread.
TEST(MpiRun, StudyOverThreeRanksWritesTheStudyOfOneProcess) {
  TempDir dir;
  const std::string job = "study --scenario circle,line --optimizer ea,crs2 --seeds 3 --budget 100 --quiet";
  const auto one = run_cli(job + " --threads 2 --out " + dir.file("one.json") + " --csv " + dir.file("one.csv"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto three = run_mpi(3, job + " --threads 1 --out " + dir.file("three.json") + " --csv " + dir.file("three.csv"));
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(repeatable_study(dir.file("three.json")), repeatable_study(dir.file("one.json")));
  EXPECT_EQ(read_file(dir.file("three.csv")), read_file(dir.file("one.csv")));
  const auto j = nlohmann::json::parse(read_file(dir.file("three.json")));
  EXPECT_EQ(j["ranks"], 3);
  EXPECT_EQ(j["runs"].size(), 6u);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("one.json")))["ranks"], 1);
}

// SIGUSR1 to mpirun stops a study over ranks: rank 0 hands out no more runs, the runs the ranks
// hold finish, and the study of the finished runs is written, interrupted, with exit status 130.
TEST(MpiRun, StudyStoppedBySigusr1KeepsTheFinishedRuns) {
  TempDir dir;
  const std::string out = dir.file("study.json");
  const std::vector<std::string> words = {"study", "--scenario", "circle,line", "--seeds", "60", "--budget",
                                          "400", "--threads", "1", "--out", out};
  Background mpirun(FOPID_MPIEXEC, mpi_words(3, words), dir.file("out"), dir.file("err"));
  ASSERT_TRUE(wait_until(mpirun, [&] { return read_file(dir.file("err")).find("[study] 3/60") != std::string::npos; }))
      << read_file(dir.file("err"));
  const std::vector<pid_t> ranks = children_of(mpirun.pid());
  mpirun.signal(SIGUSR1);
  const int status = mpirun.wait();
  ASSERT_TRUE(WIFEXITED(status)) << read_file(dir.file("err"));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(dir.file("err"));
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_EQ(j["ranks"], 3);
  EXPECT_GE(j["runs"].size(), 3u);
  EXPECT_LT(j["runs"].size(), 60u) << "the stop came before the end";
  for (const auto& run : j["runs"]) EXPECT_EQ(run["evaluations"], 400) << "only whole runs are kept";
  expect_no_rank_outlives_mpirun(ranks);
}

// A worker killed mid-run: mpirun ends every rank (no orphan), rank 0 says so in one line, no
// result is written, and the last checkpoint resumes on 1 process and on 2 ranks to the
// uninterrupted result bit for bit.
TEST(MpiRun, KilledRankEndsTheJobAndItsCheckpointResumesOnOtherRankCounts) {
  TempDir dir;
  const std::string job = "--scenario circle,line --budget 2000 --seed 4 --quiet --threads 1";
  const auto whole = run_cli(job + " --out " + dir.file("whole.json"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;

  const std::string checkpoint = dir.file("run.ckpt");
  std::string err;
  ASSERT_NO_FATAL_FAILURE(kill_a_worker_midway(dir, job, checkpoint, 2000, err));
  EXPECT_EQ(line_count(err), 1) << "rank 0's line on mpirun's SIGTERM: " << err;
  expect_resumes_on_other_rank_counts(dir, job, checkpoint, dir.file("whole.json"));
}

// A worker that stops answering (SIGSTOP): rank 0 ends the job after --rank-timeout with one
// line naming the rank, exit status 3, and mpirun ends the stopped rank too. Two ranks, so that
// the only rank that can fall silent is the stopped one, and a timeout of 5 s: a healthy rank
// answers an item of these runs in milliseconds, even on a loaded machine.
TEST(MpiRun, StoppedRankEndsTheJobAfterTheTimeoutWithOneLine) {
  TempDir dir;
  const std::string checkpoint = dir.file("run.ckpt");
  std::vector<std::string> words = {"--scenario", "circle,line", "--budget", "20000", "--seed", "4",
                                    "--quiet", "--threads", "1", "--out", dir.file("stopped.json"),
                                    "--checkpoint", checkpoint, "--rank-timeout", "5"};
  Background mpirun(FOPID_MPIEXEC, mpi_words(2, words), dir.file("out"), dir.file("err"));
  ASSERT_TRUE(wait_until(mpirun, [&] { return checkpoint_generation(checkpoint) >= 2; }))
      << read_file(dir.file("err"));
  const std::vector<pid_t> ranks = children_of(mpirun.pid());
  const pid_t worker = process_of_rank(ranks, 1);
  ASSERT_GT(worker, 0);
  ::kill(worker, SIGSTOP);
  const auto stopped_at = std::chrono::steady_clock::now();
  const int status = mpirun.wait();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped_at).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_GE(seconds, 5.0);
  EXPECT_LT(seconds, 90.0);
  const std::string err = read_file(dir.file("err"));
  EXPECT_EQ(line_count(err), 1) << err;
  EXPECT_THAT(err, HasSubstr("fopid_tune: rank 1 has not answered for 5 s"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("stopped.json")));
  EXPECT_GE(checkpoint_generation(checkpoint), 2) << "the last checkpoint stays";
  expect_no_rank_outlives_mpirun(ranks);
}

// A tuning job of 3 ranks with a budget that a lost signal spends in well under a minute, writing
// to `out`, its progress lines (not --quiet) to dir/err.
std::vector<std::string> stoppable_job(const std::string& out) {
  return mpi_words(3, {"--scenario", "circle,line", "--budget", "20000", "--seed", "4", "--threads", "1", "--out", out});
}

// Whether the job's progress line, which shows a speed, says that the optimiser is under way.
bool under_way(Background& mpirun, const TempDir& dir) {
  return wait_until(mpirun, [&] { return read_file(dir.file("err")).find("eval/s") != std::string::npos; });
}

// Stopping a job: SIGUSR1 to mpirun reaches every rank, and rank 0 stops after the batch with
// the interrupted result and exit status 130, as Ctrl-C stops one process.
TEST(MpiRun, Sigusr1StopsAfterTheBatchWithTheInterruptedResult) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  Background mpirun(FOPID_MPIEXEC, stoppable_job(out), dir.file("out"), dir.file("err"));
  ASSERT_TRUE(under_way(mpirun, dir)) << read_file(dir.file("err"));
  const std::vector<pid_t> ranks = children_of(mpirun.pid());
  mpirun.signal(SIGUSR1);
  const int status = mpirun.wait();
  ASSERT_TRUE(WIFEXITED(status)) << read_file(dir.file("err"));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(dir.file("err"));
  ASSERT_TRUE(std::filesystem::exists(out)) << read_file(dir.file("err"));
  EXPECT_EQ(not_an_interrupted_result(out, 20000), "");
  EXPECT_EQ(nlohmann::json::parse(read_file(out))["ranks"], 3);
  expect_no_rank_outlives_mpirun(ranks);
}

// Ctrl-C (SIGINT) or SIGTERM to mpirun: mpirun sends SIGTERM to every rank and kills them about a
// second later. Rank 0 stops after its batch and writes the interrupted result if the batch ends
// inside that second, which depends on the machine's load: so the result is either absent or a
// whole interrupted result (never a finished or half-written one), mpirun fails, and no rank
// outlives it.
class MpiRunTerminated : public ::testing::TestWithParam<int> {};

TEST_P(MpiRunTerminated, EndsEveryRankAndLeavesNoResultOrAnInterruptedOne) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  Background mpirun(FOPID_MPIEXEC, stoppable_job(out), dir.file("out"), dir.file("err"));
  ASSERT_TRUE(under_way(mpirun, dir)) << read_file(dir.file("err"));
  const std::vector<pid_t> ranks = children_of(mpirun.pid());
  mpirun.signal(GetParam());
  const auto signalled_at = std::chrono::steady_clock::now();
  const int status = mpirun.wait();
  EXPECT_LT(std::chrono::steady_clock::now() - signalled_at, std::chrono::seconds(30));
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file(dir.file("err"));
  expect_no_rank_outlives_mpirun(ranks);
  if (std::filesystem::exists(out)) {
    EXPECT_EQ(not_an_interrupted_result(out, 20000), "") << read_file(out);
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, MpiRunTerminated, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& param_info) {
                           return std::string(param_info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

// A worker that cannot build the problem (here: its own command line names a file that is not
// there, as a rank on another machine might not see rank 0's file) ends the job before any work:
// rank 0 says which rank and why in one line, mpirun exits with status 2, nothing is written.
TEST(MpiRun, AWorkerThatCannotBuildTheProblemEndsTheJobInOneLine) {
  TempDir dir;
  const std::string job = " --budget 50 --quiet --threads 1 --out " + dir.file("r.json");
  const auto r = testing_support::run_command(
      std::string(FOPID_MPIEXEC) + " -q --oversubscribe -np 1 " + FOPID_TUNE_BINARY + " --scenario line" + job +
      " : -np 2 " + FOPID_TUNE_BINARY + " --scenario " + dir.file("missing.json") + job);
  EXPECT_TRUE(testing_support::refused_in_one_line(r, "rank 1: ")) << r.err;
  EXPECT_THAT(r.err, HasSubstr("missing.json"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "something was written";
}

// Bad input is found on rank 0 before any work: one line, exit status 2 from mpirun, nothing
// written, whether the flag does not parse, the library refuses it or a file is missing.
TEST(MpiRun, BadInputGetsOneLineAndStatusTwoBeforeAnyWork) {
  TempDir dir;
  const std::string out = " --out " + dir.file("r.json") + " --checkpoint " + dir.file("c.ckpt");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--budget x", "--budget = \"x\""},
      {"--budget 0", "--budget = 0"},
      {"--scenario " + dir.file("missing.json"), "missing.json"},
      {"--rank-timeout 0", "--rank-timeout = 0"},
      {"--threads -1", "--threads = -1"},
  };
  for (const auto& [flags, named] : cases) {
    const auto r = run_mpi(3, "--quiet " + flags + out);
    EXPECT_TRUE(testing_support::refused_in_one_line(r, named)) << flags;
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << flags << ": something was written";
  }
}

}  // namespace
}  // namespace fopid
