// Transfer-function plants under `mpirun --oversubscribe -np N fopid_tune ...` (CTest runs these
// with the variables that let OpenMPI run as root): tune --plant spreads its nominal, training-
// draw, held-out-draw and constraint batches over the ranks (every worker builds the same
// PlantTuningProblem from the command line), so its result file is one process's byte for byte
// but for wall time, command, threads and ranks, for 1, 2 and 3 ranks and any thread count;
// eval --plant answers as one process does; the plant commands with no batches (simulate,
// analyze, export) run on rank 0 alone, printing and writing once.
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

const std::string kLag = "tune --plant \"1/(s+1)^3\" --seed 1 --quiet";

// `job` on one process (--threads 1), then on 2 and 3 ranks with 1 and 2 threads: the same
// result bytes but for what depends on how the batches were spread.
void expect_one_process_bytes(const std::string& job) {
  TempDir dir;
  const auto one = run_cli(job + " --threads 1 --out " + dir.file("one.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("one.json")))["ranks"], 1);
  for (const int ranks : {2, 3}) {
    for (const char* threads : {"1", "2"}) {
      const std::string out = dir.file("r" + std::to_string(ranks) + "-" + threads + ".json");
      const auto r = run_mpi(ranks, job + " --threads " + threads + " --out " + out);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_EQ(repeatable_result(out), repeatable_result(dir.file("one.json"))) << ranks << " ranks, " << threads
                                                                                  << " threads";
      const auto j = nlohmann::json::parse(read_file(out));
      EXPECT_EQ(j["ranks"], ranks);
      EXPECT_EQ(j["threads"], std::stoi(threads));
      EXPECT_EQ(line_count(r.out), line_count(one.out)) << "rank 0 prints, and only it";
    }
  }
}

TEST(MpiPlant, ConstrainedPiOverRanksWritesTheBytesOfOneProcess) {
  expect_one_process_bytes(kLag + " --fix Kd=0,a=1,b=1 --max-sensitivity 1.4 --budget 120");
}

TEST(MpiPlant, RobustFopidWithHeldOutDrawsOverRanksWritesTheBytesOfOneProcess) {
  TempDir dir;
  const std::string job = "tune --plant \"exp(-0.5*s)/(2*s+1)\" --seed 1 --quiet --horizon 20 "
                          "--uncertainty K=0.2,T=0.2,L=0.3 --samples 4 --risk cvar:0.5 --validate 40 --budget 60";
  expect_one_process_bytes(job);
  const auto one = run_cli(job + " --threads 1 --out " + dir.file("one.json"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("one.json")))["robust"]["validation"]["draws"], 40)
      << "the held-out validation ran";
}

TEST(MpiPlant, AParetoFrontOverRanksIsTheOneProcesssBytes) {
  expect_one_process_bytes(kLag + " --horizon 20 --objectives iae,effort --optimizer nsga2 --budget 80");
}

TEST(MpiPlant, EvalAnswersAsOneProcessDoes) {
  const std::string input =
      "[{\"Kp\":1.14,\"Ki\":0.454,\"Kd\":0,\"a\":1,\"b\":1},{\"Kp\":9,\"Ki\":8,\"Kd\":0,\"a\":1,\"b\":1},"
      "{\"Kp\":0.5,\"Ki\":0.2,\"Kd\":0.3,\"a\":0.9,\"b\":0.8}]\n"
      "{\"Kp\":1,\"Ki\":0.5,\"Kd\":0,\"a\":1,\"b\":1}\n"
      "{\"Kp\":1,\"Ki\":0.5,\"Kd\":0,\"a\":3,\"b\":1}\n";
  const std::string job = "eval --plant \"1/(s+1)^3\" --task both --threads 1";
  const auto one = run_cli(job, input);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(line_count(one.out), 5);
  const auto three = run_mpi(3, job + " --rank-timeout 30", input);
  ASSERT_EQ(three.exit_code, 0) << three.err;
  EXPECT_EQ(three.out, one.out);
}

// simulate, analyze and export of a plant have no batches: rank 0 runs them as one process
// would, the workers wait; one terminal output, and the files of one process.
TEST(MpiPlant, CommandsWithoutBatchesRunOnRankZeroAlone) {
  TempDir dir;
  const std::string loop = " --plant \"1/(s+1)^3\" --gains Kp=1.14,Ki=0.454,Kd=0,a=1,b=1";
  const std::vector<std::pair<std::string, std::string>> jobs = {
      {"simulate" + loop + " --task both --out ", "sim"},
      {"analyze" + loop + " --out ", "margins.json"},
      {"export" + loop + " --format json --out ", "controller.json"},
  };
  for (const auto& [job, name] : jobs) {
    const auto one = run_cli(job + dir.file("one-" + name));
    ASSERT_EQ(one.exit_code, 0) << job << ": " << one.err;
    const auto three = run_mpi(3, job + dir.file("three-" + name));
    ASSERT_EQ(three.exit_code, 0) << job << ": " << three.err;
    EXPECT_EQ(line_count(three.out), line_count(one.out)) << job << ": printed once";
    const std::string one_file = dir.file("one-" + name) + (name == "sim" ? "/metrics.json" : "");
    const std::string three_file = dir.file("three-" + name) + (name == "sim" ? "/metrics.json" : "");
    nlohmann::json a = nlohmann::json::parse(read_file(one_file)), b = nlohmann::json::parse(read_file(three_file));
    for (nlohmann::json* j : {&a, &b}) {
      j->erase("command");
      j->erase("wall_seconds");
    }
    EXPECT_EQ(b.dump(), a.dump()) << job;
  }
}

// A worker that cannot build the plant's problem (its command line names a plant file it does not
// see) ends the job before any work: rank 0 names the rank and why in one line, exit status 2,
// nothing written.
TEST(MpiPlant, AWorkerThatCannotBuildThePlantProblemEndsTheJobInOneLine) {
  TempDir dir;
  const std::string job = " --budget 50 --quiet --threads 1 --out " + dir.file("r.json");
  const auto r = testing_support::run_command(std::string(FOPID_MPIEXEC) + " -q --oversubscribe -np 1 " +
                                              FOPID_TUNE_BINARY + " tune --plant \"1/(s+1)^3\"" + job + " : -np 2 " +
                                              FOPID_TUNE_BINARY + " tune --plant " + dir.file("missing.json") + job);
  EXPECT_TRUE(testing_support::refused_in_one_line(r, "rank 1: ")) << r.err;
  EXPECT_THAT(r.err, HasSubstr("missing.json"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "something was written";
}

// Bad input of a plant's tune is found on rank 0 before any work: one line, exit status 2,
// nothing written.
TEST(MpiPlant, BadInputGetsOneLineAndStatusTwoBeforeAnyWork) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--plant \"1/(s+\"", "--plant"},
      {"--plant \"1/(s+1)\" --max-sensitivity 0.5", "--max-sensitivity = 0.5"},
      {"--plant \"1/(s+1)\" --uncertainty Q=0.2", "--uncertainty"},
      {"--plant \"1/(s+1)\" --rank-timeout 0", "--rank-timeout = 0"},
  };
  for (const auto& [flags, named] : cases) {
    const auto r = run_mpi(3, "tune --quiet --budget 40 " + flags + " --out " + dir.file("r.json"));
    EXPECT_TRUE(testing_support::refused_in_one_line(r, named)) << flags << ": " << r.err;
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << flags << ": something was written";
  }
}

}  // namespace
}  // namespace fopid
