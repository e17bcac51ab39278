// Ctrl-C in every long command that the other signal tests do not cover: analyze (its long
// probes), simulate --draws, a robust tune and a robust study. Each stops, exits with status 130
// and writes what is complete marked interrupted (or, where nothing is complete, nothing), within
// a deadline far beyond the second the README promises: what the deadline catches is a signal
// that is ignored, not a slow machine. Each test is its own CTest entry (suite ...Signal).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::Background;
using testing_support::read_file;
using testing_support::TempDir;
using testing_support::wait_until;

// Far beyond the second the README promises (and the sanitizer build's 15-20 times slower work):
// what it catches is a signal that waits for the end of the work, not a slow machine. The work
// of each test takes several times as long.
const auto kDeadline = std::chrono::seconds(testing_support::sized_for_build(10, 60));

// Starts `arguments`, waits until `ready` (and until the process catches SIGINT, so that the signal
// meets the program's handler, not the default action), sends SIGINT and waits for the end.
// Checks that the process exited by itself with status 130 within kDeadline; `err` gets stderr.
void interrupt(const TempDir& dir, const std::vector<std::string>& arguments, const std::function<bool()>& ready,
               std::string& err) {
  Background run(arguments, dir.file("out.txt"), dir.file("err.txt"));
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(wait_until(run, [&] { return testing_support::catches(run.pid(), SIGINT) && ready(); }))
      << "the run ended before it was interrupted: " << read_file(dir.file("err.txt"));
  run.signal(SIGINT);
  const auto signalled_at = std::chrono::steady_clock::now();
  const int status = run.wait();
  EXPECT_LT(std::chrono::steady_clock::now() - signalled_at, kDeadline);
  err = read_file(dir.file("err.txt"));
  ASSERT_TRUE(WIFEXITED(status)) << "killed by SIGINT instead of stopping: " << err;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  EXPECT_THAT(err, HasSubstr("interrupted"));
}

// No output, or one marked interrupted; never a half-written file.
void expect_nothing_or_marked_interrupted(const std::string& file) {
  if (!std::filesystem::exists(file)) return;
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << file << " is not whole";
  EXPECT_EQ(j.value("interrupted", false), true) << file;
}

// DISABLED_ until the `defects` branch lands (issue 21: analyze answers Ctrl-C within a second;
// today it stops only after its last probe, some 40 s here).
TEST(AnalyzeSignal, DISABLED_CtrlCDuringTheProbesStopsWithStatus130) {
  TempDir dir;
  // Eight probes of 100 000 s (a million samples each) on one thread: some 40 s of work.
  std::string scenarios;
  for (int i = 0; i < 8; ++i) {
    nlohmann::json line = nlohmann::json::parse(read_file(testing_support::source_path("scenarios/line.json")));
    line["id"] = "line" + std::to_string(i);
    testing_support::write_file(dir.file("line" + std::to_string(i) + ".json"), line.dump());
    scenarios += (i == 0 ? "" : ",") + dir.file("line" + std::to_string(i) + ".json");
  }
  const std::string out = dir.file("a.json");
  std::string err;
  ASSERT_NO_FATAL_FAILURE(interrupt(dir,
                                    {"analyze", "--gains", "paper", "--scenario", scenarios, "--probe-horizon",
                                     "100000", "--threads", "1", "--out", out, "--markdown", dir.file("a.md")},
                                    [] { return true; }, err));
  expect_nothing_or_marked_interrupted(out);
  if (!std::filesystem::exists(out)) {
    EXPECT_FALSE(std::filesystem::exists(dir.file("a.md"))) << "one output of two";
  }
}

// DISABLED_ until the `defects` branch lands (issue 21: simulate --draws answers Ctrl-C within a
// second; today it stops only after its last draw, some 40 s here).
TEST(SimulateSignal, DISABLED_CtrlCDuringTheDrawsStopsWithStatus130) {
  TempDir dir;
  const std::string out = dir.file("draws");
  // Some 40 s of work on two threads.
  const std::string draws = std::to_string(testing_support::sized_for_build(20000, 2000));
  std::string err;
  ASSERT_NO_FATAL_FAILURE(interrupt(dir,
                                    {"simulate", "--scenario", "all", "--uncertainty", "default", "--draws", draws,
                                     "--gains", "paper", "--threads", "2", "--out", out},
                                    [] { return true; }, err));
  expect_nothing_or_marked_interrupted(out + "/draws.json");
  if (!std::filesystem::exists(out + "/draws.json")) {
    EXPECT_FALSE(std::filesystem::exists(out + "/draws.csv")) << "one output of two";
  }
}

TEST(RobustTuneSignal, CtrlCStopsAfterTheBatchWithTheInterruptedResult) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  const std::string budget = std::to_string(testing_support::sized_for_build(20000, 1500));
  std::string err;
  // Not --quiet: the first progress line says that evaluations have been made.
  ASSERT_NO_FATAL_FAILURE(interrupt(dir,
                                    {"--scenario", "circle,line", "--uncertainty", "default", "--samples", "8",
                                     "--budget", budget, "--threads", "2", "--out", out},
                                    [&] { return read_file(dir.file("err.txt")).find("evaluations") != std::string::npos; },
                                    err));
  const auto j = nlohmann::json::parse(read_file(out));
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["runs"][0]["stop_reason"], "interrupted");
  EXPECT_GT(j["runs"][0]["evaluations"].get<std::int64_t>(), 0);
  EXPECT_LT(j["runs"][0]["evaluations"].get<std::int64_t>(), std::stoll(budget));
  EXPECT_EQ(j["robust"]["samples"], 8);
  EXPECT_EQ(j["table1"]["optimal_cost"], j["runs"][0]["best_cost"]);
}

TEST(RobustStudySignal, CtrlCWritesTheFinishedRunsMarkedInterrupted) {
  TempDir dir;
  const std::string out = dir.file("s.json");
  std::string err;
  ASSERT_NO_FATAL_FAILURE(interrupt(dir,
                                    {"study", "--scenario", "line", "--optimizer", "ea", "--seeds", "60", "--budget",
                                     "200", "--uncertainty", "default", "--samples", "4", "--threads", "1", "--out", out},
                                    [&] { return read_file(dir.file("err.txt")).find("[study] 1/60") != std::string::npos; },
                                    err));
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_EQ(j["planned_runs"], 60);
  EXPECT_GE(j["runs"].size(), 1u);
  EXPECT_LT(j["runs"].size(), 60u);
  for (const auto& r : j["runs"]) EXPECT_EQ(r["evaluations"], 200) << "only whole runs are kept";
  EXPECT_EQ(j["robust"]["samples"], 4);
}

}  // namespace
}  // namespace fopid
