// Ctrl-C and SIGTERM everywhere (issue 21, defect 3): during a robust run's held-out validation,
// simulate --draws, a long simulation, the probes of analyze and plot's held-out figures, the
// command stops after its current chunk of work, keeps what is complete (marked interrupted) or
// writes nothing where a part would mislead, and exits with status 130. A second signal two
// seconds after the first ends it at once.
//
// Every job here is far too long to end by itself (minutes to hours), so a run that ignored the
// signal is caught by the deadline, which is a hang detector, not a measurement: a stop takes a
// fraction of a second, the deadline is a minute.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <optional>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::Background;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::wait_until;
using testing_support::write_file;

constexpr auto kDeadline = std::chrono::seconds(60);

struct Stopped {
  std::optional<int> status;  // none: still running at the deadline (then killed)
  std::string out, err;
};

// Runs fopid_tune `arguments` in the background, waits until `ready` (polled while it runs),
// sends `signal_number` (and again `again_after_s` later, if given and it still runs), and waits
// for its end until kDeadline.
Stopped stop_when(const TempDir& dir, const std::vector<std::string>& arguments,
                  const std::function<bool()>& ready, int signal_number = SIGINT,
                  std::optional<double> again_after_s = std::nullopt) {
  Background run(arguments, dir.file("o.txt"), dir.file("e.txt"));
  Stopped stopped;
  if (!run.started() || !wait_until(run, ready)) {
    stopped.err = "did not get ready: " + read_file(dir.file("e.txt"));
    return stopped;
  }
  run.signal(signal_number);
  if (again_after_s) {
    std::this_thread::sleep_for(std::chrono::duration<double>(*again_after_s));
    if (run.running()) run.signal(signal_number);
  }
  const auto end = std::chrono::steady_clock::now() + kDeadline;
  while (run.running() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (run.running()) {
    run.signal(SIGKILL);
    run.wait();
  } else {
    const int status = run.wait();
    stopped.status = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }
  stopped.out = read_file(dir.file("o.txt"));
  stopped.err = read_file(dir.file("e.txt"));
  return stopped;
}

// Ready once the validation's progress line reports draws scored (its first chunk is done).
std::function<bool()> scored_draws(const TempDir& dir) {
  return [&dir] { return std::regex_search(read_file(dir.file("e.txt")), std::regex(R"(\[validation\] [1-9][0-9]*/)")); };
}

// Ready `seconds` after the start: for a command that shows no sign of its signal handlers, and
// whose work takes minutes.
std::function<bool()> after(double seconds) {
  const auto when = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  return [when] { return std::chrono::steady_clock::now() >= when; };
}

// A scenario file of the circle continued for `horizon_s` (full-memory GL: a run costs N²).
std::string long_circle(const TempDir& dir, int horizon_s) {
  std::string text = read_file(source_path("scenarios/circle.json"));
  text.replace(text.find("\"horizon_s\": 63"), 15, "\"horizon_s\": " + std::to_string(horizon_s));
  write_file(dir.file("long.json"), text);
  return dir.file("long.json");
}

TEST(CliSignal, ARobustRunStoppedInItsValidationWritesTheDrawsScoredMarkedInterrupted) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  const Stopped r = stop_when(dir, {"--scenario", "line", "--budget", "20", "--uncertainty", "default", "--samples", "2",
                                    "--validate", "1000000", "--out", out},
                              scored_draws(dir));
  ASSERT_TRUE(r.status) << "still validating a minute after SIGINT; " << r.err;
  EXPECT_EQ(*r.status, 130) << r.err;
  const auto j = nlohmann::json::parse(read_file(out));
  const auto& validation = j["robust"]["validation"];
  const auto draws = validation["draws"].get<std::int64_t>();
  EXPECT_GE(draws, 128);
  EXPECT_LT(draws, 1000000);
  EXPECT_EQ(draws % 128, 0) << "whole chunks only";
  EXPECT_EQ(validation["requested_draws"], 1000000);
  EXPECT_EQ(validation["gain_sets"].size(), 3u);  // the paper's, the initial point, the optimum
  EXPECT_EQ(j["runs"][0]["stop_reason"], "budget");  // the search itself was complete
  EXPECT_THAT(r.out, HasSubstr("Interrupted: the held-out validation stopped after " + std::to_string(draws) +
                               " of 1000000 draws."));
}

TEST(CliSignal, SimulateDrawsStoppedBySigtermWritesTheDrawsScoredMarkedInterrupted) {
  TempDir dir;
  const std::string out = dir.file("sim");
  const Stopped r = stop_when(
      dir, {"simulate", "--scenario", "line", "--uncertainty", "default", "--draws", "1000000", "--out", out},
      scored_draws(dir), SIGTERM);
  ASSERT_TRUE(r.status) << "still drawing a minute after SIGTERM; " << r.err;
  EXPECT_EQ(*r.status, 130);
  const auto j = nlohmann::json::parse(read_file(out + "/draws.json"));
  const auto draws = j["draws"].get<std::int64_t>();
  EXPECT_GT(draws, 0);
  EXPECT_LT(draws, 1000000);
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_EQ(j["requested_draws"], 1000000);
  EXPECT_EQ(testing_support::line_count(read_file(out + "/draws.csv")), draws + 1);  // and its header
  EXPECT_THAT(r.err, HasSubstr("fopid_tune: interrupted after " + std::to_string(draws) + " of 1000000 draws"));
}

// One run of a long scenario (thousands of seconds of full-memory GL: minutes) stops within it.
TEST(CliSignal, ALongSimulationStopsWithinTheRunAndWritesNothing) {
  TempDir dir;
  const std::string out = dir.file("out");
  const std::string scenario = long_circle(dir, 20000);
  const Stopped r = stop_when(dir, {"simulate", "--scenario", scenario, "--out", out},
                              [&] { return fs::exists(out); });  // made once the handlers are in place
  ASSERT_TRUE(r.status) << "still simulating a minute after SIGINT";
  EXPECT_EQ(*r.status, 130);
  EXPECT_EQ(r.err, "fopid_tune: interrupted; nothing written\n");
  EXPECT_FALSE(fs::exists(out));
}

// analyze's probes (here a million samples of a long-memory operator each) stop within a probe.
// The circle: the paper's gains hold it (on the line their probe diverges within a second).
TEST(CliSignal, AnalyzeStopsWithinItsProbes) {
  TempDir dir;
  const Stopped r = stop_when(dir, {"analyze", "--scenario", "circle", "--fractional", "gl_short", "--memory-length", "50000",
                                    "--probe-horizon", "100000", "--out", dir.file("a.json")},
                              after(2.0));
  ASSERT_TRUE(r.status) << "still probing a minute after SIGINT";
  EXPECT_EQ(*r.status, 130);
  EXPECT_EQ(r.err, "fopid_tune: interrupted; nothing written\n");
  EXPECT_FALSE(fs::exists(dir.file("a.json")));
}

// plot re-makes a robust result's held-out draws for its figures: a million here.
TEST(CliSignal, PlotStopsWhileItRemakesTheHeldOutDraws) {
  TempDir dir;
  const auto tuned = run_cli("--scenario line --budget 20 --uncertainty default --samples 2 --validate 3 --quiet --out " +
                             dir.file("r.json"));
  ASSERT_EQ(tuned.exit_code, 0) << tuned.err;
  nlohmann::json j = nlohmann::json::parse(read_file(dir.file("r.json")));
  j["robust"]["validation"]["draws"] = 1000000;
  write_file(dir.file("many.json"), j.dump());
  const Stopped r = stop_when(dir, {"plot", dir.file("many.json"), "--out", dir.file("figs")}, after(2.0));
  ASSERT_TRUE(r.status) << "still drawing a minute after SIGINT";
  EXPECT_EQ(*r.status, 130);
  EXPECT_EQ(r.err, "fopid_tune: interrupted; no figure written\n");
  EXPECT_FALSE(fs::exists(dir.file("figs")));
}

// A stop that cannot be answered soon (tune waits for its batch, here the long scenario's first
// simulations, which take minutes): a second signal two seconds later ends the process at once,
// writing nothing.
TEST(CliSignal, ASecondSignalTwoSecondsLaterEndsAtOnce) {
  TempDir dir;
  const std::string scenario = long_circle(dir, 20000);
  // The first signal after 3 s (the handlers are in place once the scenario is read and checked,
  // a fraction of a second), the second 2.5 s after it.
  const Stopped r = stop_when(dir, {"--scenario", scenario, "--budget", "20", "--out", dir.file("r.json")}, after(3.0),
                              SIGINT, 2.5);
  ASSERT_TRUE(r.status) << "still running a minute after the second SIGINT";
  EXPECT_EQ(*r.status, 130);
  EXPECT_THAT(r.err, HasSubstr("fopid_tune: stopped at once (a second signal): nothing more is written"));
  EXPECT_FALSE(fs::exists(dir.file("r.json")));
}

// A robust tune stopped in its search: the result of the batches done, marked interrupted.
TEST(CliSignal, ARobustTuneStoppedInItsSearchWritesTheInterruptedResult) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  const std::string budget = std::to_string(testing_support::sized_for_build(20000, 1500));
  // Not --quiet: the first progress line says that evaluations have been made.
  const Stopped stopped = stop_when(dir,
                                    {"--scenario", "circle,line", "--uncertainty", "default", "--samples", "8",
                                     "--budget", budget, "--threads", "2", "--out", out},
                                    [&] { return read_file(dir.file("e.txt")).find("evaluations") != std::string::npos; });
  ASSERT_EQ(stopped.status, std::optional<int>(130)) << stopped.err;
  const auto j = nlohmann::json::parse(read_file(out));
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["runs"][0]["stop_reason"], "interrupted");
  EXPECT_GT(j["runs"][0]["evaluations"].get<std::int64_t>(), 0);
  EXPECT_LT(j["runs"][0]["evaluations"].get<std::int64_t>(), std::stoll(budget));
  EXPECT_EQ(j["robust"]["samples"], 8);
  EXPECT_EQ(j["table1"]["optimal_cost"], j["runs"][0]["best_cost"]);
}

// A robust study stopped after its first run: the whole runs, the file marked interrupted.
TEST(CliSignal, ARobustStudyStoppedWritesTheFinishedRunsMarkedInterrupted) {
  TempDir dir;
  const std::string out = dir.file("s.json");
  const Stopped stopped = stop_when(dir,
                                    {"study", "--scenario", "line", "--optimizer", "ea", "--seeds", "60", "--budget",
                                     "200", "--uncertainty", "default", "--samples", "4", "--threads", "1", "--out", out},
                                    [&] { return read_file(dir.file("e.txt")).find("[study] 1/60") != std::string::npos; });
  ASSERT_EQ(stopped.status, std::optional<int>(130)) << stopped.err;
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
