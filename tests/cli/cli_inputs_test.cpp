// Inputs as a new user gives them (issue 21): a pipe for every input flag (bash's <(...)), read
// once, never a hang; no arguments at all; the recorded command as typed; staging folders of a
// killed run cleaned up by the next.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::Background;
using testing_support::line_count;
using testing_support::read_file;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::run_command;
using testing_support::shell_word;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::write_file;

// `arguments` of fopid_tune run by bash, which has <(...).
testing_support::CommandResult run_in_bash(const std::string& arguments) {
  return run_command("bash -c " + shell_word(std::string(FOPID_TUNE_BINARY) + " " + arguments));
}

// Every input flag takes a pipe, and reads it as it reads the file: the same result.
TEST(CliInputs, EveryInputFlagTakesAPipeAsItTakesTheFile) {
  TempDir dir;
  const std::string line = source_path("scenarios/line.json");
  const std::string robot = source_path("scenarios/robot.json");
  const std::string common = " --budget 30 --quiet --seed 2";
  const auto files = run_cli("--scenario " + line + " --robot " + robot + " --initial " + source_path("results/table1.json") +
                             common + " --out " + dir.file("a.json") + " --checkpoint " + dir.file("ck.json"));
  ASSERT_EQ(files.exit_code, 0) << files.err;
  const auto pipes = run_in_bash("--scenario <(cat " + line + ") --robot <(cat " + robot + ") --initial <(cat " +
                                 source_path("results/table1.json") + ")" + common + " --out " + dir.file("b.json"));
  ASSERT_EQ(pipes.exit_code, 0) << pipes.err;
  EXPECT_EQ(pipes.out, files.out);
  // --resume from a pipe: the checkpoint of the finished job, whose result it repeats.
  const auto resumed = run_in_bash("--scenario " + line + " --robot " + robot + " --initial " +
                                   source_path("results/table1.json") + common + " --resume <(cat " +
                                   dir.file("ck.json") + ") --out " + dir.file("c.json"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(repeatable_result(dir.file("c.json")), repeatable_result(dir.file("a.json")));
  // A result file through a pipe: simulate --gains, analyze --gains, report, and plot, which
  // tells a study, an analysis and a result apart from the one reading.
  const std::string result = source_path("results/table1.json");
  const auto gains = run_in_bash("simulate --scenario line --gains <(cat " + result + ")");
  ASSERT_EQ(gains.exit_code, 0) << gains.err;
  EXPECT_EQ(gains.out, run_cli("simulate --scenario line --gains " + result).out);  // the verdict too
  // report reads it as a result (and then wants its figures, which this test does not draw).
  const auto report = run_in_bash("report <(cat " + result + ") --figures " + dir.file("none") + " --out -");
  EXPECT_THAT(report.err, HasSubstr("draw the figures first: fopid_tune plot /dev/fd/"));
  const auto plot = run_in_bash("plot <(cat " + source_path("results/study/optimizers.json") + ") --out " +
                                dir.file("figs"));
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_TRUE(fs::exists(dir.file("figs/study_ecdf.png")));
  const auto uncertainty = run_in_bash("eval --scenario line --uncertainty <(cat " +
                                       source_path("scenarios/uncertainty.json") + ")");
  EXPECT_EQ(uncertainty.exit_code, 0) << uncertainty.err;
}

// No arguments: the usage, and no tuning run that nobody asked for (it wrote ./results/tune.json).
TEST(CliInputs, NoArgumentsPrintTheUsageAndRunNothing) {
  TempDir dir;
  const auto r = run_command("cd " + shell_word(dir.path().string()) + " && " + FOPID_TUNE_BINARY);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("Usage: fopid_tune [OPTIONS] SUBCOMMAND"));
  EXPECT_THAT(r.out, HasSubstr("simulate"));
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("fopid_tune: no command given"));
  EXPECT_TRUE(fs::is_empty(dir.path())) << "something was written";
}

// The recorded command starts with the program as typed (build/fopid_tune, a path, or the
// name found on PATH), so that it runs again as it is.
TEST(CliInputs, TheRecordedCommandIsTheProgramAsTyped) {
  TempDir dir;
  fs::create_directory(dir.file("build"));
  fs::create_symlink(FOPID_TUNE_BINARY, dir.file("build/fopid_tune"));
  const auto r = run_command("cd " + shell_word(dir.path().string()) +
                             " && build/fopid_tune --scenario line --budget 20 --quiet --out r.json && "
                             "build/fopid_tune plot r.json --format png --out f/r && "
                             "build/fopid_tune report r.json --figures f --out r.md");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(dir.file("r.json")));
  EXPECT_EQ(j["command"], "build/fopid_tune --scenario line --budget 20 --quiet --out r.json");
  EXPECT_THAT(read_file(dir.file("r.md")), HasSubstr("`build/fopid_tune report r.json --figures f --out r.md`"));
  // A program name with bytes that are not UTF-8 is recorded in bash's $'...' form.
  fs::create_symlink(FOPID_TUNE_BINARY, dir.file("build/fopid\xff"));
  const auto odd = run_command("cd " + shell_word(dir.path().string()) +
                               " && build/fopid$(printf '\\377') --scenario line --budget 20 --quiet --out s.json");
  ASSERT_EQ(odd.exit_code, 0) << odd.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("s.json")))["command"],
            "$'build/fopid\\xff' --scenario line --budget 20 --quiet --out s.json");
}

// The staging folder a killed simulate (or plot) leaves is removed by the next one in the folder;
// one that a living process holds is not.
TEST(CliInputs, AStagingFolderOfAKilledRunIsCleanedByTheNext) {
  TempDir dir;
  std::string text = read_file(source_path("scenarios/circle.json"));
  text.replace(text.find("\"horizon_s\": 63"), 15, "\"horizon_s\": 9000");
  write_file(dir.file("long.json"), text);
  const std::string out = dir.file("out");
  const auto staging = [&] {
    std::vector<std::string> found;
    if (!fs::exists(out)) return found;
    for (const auto& e : fs::directory_iterator(out)) {
      if (e.path().filename().string().rfind(".fopid_tune-staging-", 0) == 0) found.push_back(e.path().string());
    }
    return found;
  };
  {
    Background killed({"simulate", "--scenario", dir.file("long.json"), "--out", out}, dir.file("o.txt"), dir.file("e.txt"));
    ASSERT_TRUE(killed.started());
    // Killed once its staging folder holds its lock (made a moment after the folder: a folder
    // killed in between has none, and is removed once it is a minute old).
    ASSERT_TRUE(testing_support::wait_until(
        killed, [&] { return !staging().empty() && fs::exists(staging().front() + "/.lock"); }));
    killed.signal(SIGKILL);
    killed.wait();
  }
  ASSERT_EQ(staging().size(), 1u);
  // One held by a living process (its lock taken, as OutputFolder takes it) stays.
  fs::create_directory(out + "/.fopid_tune-staging-alive0");
  const int held = ::open((out + "/.fopid_tune-staging-alive0/.lock").c_str(), O_RDWR | O_CREAT, 0600);
  ASSERT_EQ(::flock(held, LOCK_EX), 0);
  const auto next = run_cli("simulate --scenario line --out " + out);
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(staging(), std::vector<std::string>{out + "/.fopid_tune-staging-alive0"});
  ::close(held);
  EXPECT_TRUE(fs::exists(out + "/line.csv"));
}

}  // namespace
}  // namespace fopid
