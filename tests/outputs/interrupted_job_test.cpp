// A tuning job stopped by Ctrl-C, as a user runs it: every output of `tune` says that it was
// interrupted and how far it got — the Table 1 it prints, --markdown, --export and the C header
// of --export-header — and `report` does too.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::Background;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;

// A signal test (suite ...Signal: its own CTest entry), with a budget that a lost signal spends in
// seconds.
TEST(InterruptedJobSignal, EveryOutputOfTuneAndTheReportSayHowFarItGot) {
  TempDir dir;
  // Not --quiet: the first progress line says the run, and its signal handlers, started.
  Background run({"--scenario", "circle", "--budget", "20000", "--optimizer", "all", "--threads", "2", "--out",
                  dir.file("all.json"), "--markdown", dir.file("all.md"), "--export", dir.file("best.json"),
                  "--export-header", dir.file("best.h")},
                 dir.file("out.txt"), dir.file("err.txt"));
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(testing_support::wait_until(run, [&] { return read_file(dir.file("err.txt")).find("[ea]") != std::string::npos; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  run.signal(SIGINT);
  const int status = run.wait();
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130) << read_file(dir.file("err.txt"));

  const auto result = nlohmann::json::parse(read_file(dir.file("all.json")));
  ASSERT_EQ(result["runs"].size(), 1u);
  const std::string evaluations = std::to_string(result["runs"][0]["evaluations"].get<std::int64_t>());
  const std::string stopped = "ea stopped after " + evaluations + " of 20000 evaluations; crs2, isres and esch did not run";

  const std::string table = read_file(dir.file("out.txt"));
  EXPECT_THAT(table, HasSubstr("| Best so far (ea), interrupted after " + evaluations + " of 20000 evaluations |"));
  EXPECT_THAT(table, HasSubstr("\nInterrupted: " + stopped + ".\n"));
  EXPECT_EQ(read_file(dir.file("all.md")), table);

  const auto best = nlohmann::json::parse(read_file(dir.file("best.json")));
  EXPECT_EQ(best["tuned"]["interrupted"], true);
  EXPECT_EQ(best["tuned"]["evaluations"], result["runs"][0]["evaluations"]);
  EXPECT_EQ(best["tuned"]["note"], "Interrupted: " + stopped + ".");
  EXPECT_EQ(best["Kp"], result["table1"]["optimal"]["Kp"]);
  // The marked export is still gains that simulate and plot read.
  EXPECT_EQ(run_cli("simulate --scenario circle --gains " + dir.file("best.json")).exit_code, 0);

  const std::string header = read_file(dir.file("best.h"));
  EXPECT_THAT(header, HasSubstr("; INTERRUPTED: " + stopped + "; these gains are the best found so far\n"));

  // The report (its figures stand in as empty files: the report only links them).
  const std::string figures = dir.file("figures/all");
  std::filesystem::create_directories(figures);
  for (const char* name : {"circle_path", "circle_errors", "circle_torques", "convergence_cost", "convergence_parameters_ea"}) {
    testing_support::write_file(figures + "/" + name + ".png", "");
  }
  const auto report = run_cli("report " + dir.file("all.json") + " --figures " + dir.file("figures") + " --out " +
                              dir.file("README.md"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string text = read_file(dir.file("README.md"));
  EXPECT_THAT(text, HasSubstr("(interrupted)\n"));
  EXPECT_THAT(text, HasSubstr("**Interrupted: " + stopped + ".**"));
}

}  // namespace
}  // namespace fopid
