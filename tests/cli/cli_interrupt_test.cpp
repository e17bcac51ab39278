// `fopid_tune` runs stopped from outside: SIGKILL mid-run and --resume from the checkpoint give
// the uninterrupted result bit for bit; SIGINT and SIGTERM stop cleanly, after the current
// batch, with the best result so far written, "stop_reason": "interrupted" and exit status 130,
// for the EA and for NLopt. The tests that signal a running process are in suites named
// ...Signal, each its own CTest entry with a timeout of 120 s, and run finite budgets that a lost
// signal spends in well under a minute.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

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

// The checkpoint's generation, 0 while there is none. The file is replaced atomically, so it is
// either absent or whole.
std::int64_t checkpoint_generation(const std::string& file) {
  if (!std::filesystem::exists(file)) return 0;
  const auto j = nlohmann::json::parse(read_file(file), nullptr, false);
  if (j.is_discarded() || !j.contains("current") || j["current"].is_null()) return 0;
  return j["current"]["generation"].get<std::int64_t>();
}

// Long enough (50 generations in Release) for the kill to land mid-run; the sanitizer build runs
// 15-20 times slower, so 15 generations are as long there.
const std::string kBudget = std::to_string(testing_support::sized_for_build(2000, 600));
const std::vector<std::string> kJob = {"--scenario", "circle,line", "--budget", kBudget,
                                       "--seed", "4", "--quiet"};

std::vector<std::string> job_with(std::vector<std::string> extra) {
  std::vector<std::string> all = kJob;
  all.insert(all.end(), extra.begin(), extra.end());
  return all;
}

TEST(TuneSignal, KilledRunResumesToTheUninterruptedResultBitForBit) {
  TempDir dir;
  const std::string checkpoint = dir.file("ck.json");
  std::int64_t generation_at_kill = 0;
  {
    Background run(job_with({"--threads", "1", "--out", dir.file("killed.json"), "--checkpoint", checkpoint}),
                   dir.file("killed.out"), dir.file("killed.err"));
    ASSERT_TRUE(run.started());
    ASSERT_TRUE(wait_until(run, [&] { return (generation_at_kill = checkpoint_generation(checkpoint)) >= 3; }))
        << "the run ended before its checkpoint reached generation 3: " << read_file(dir.file("killed.err"));
    run.signal(SIGKILL);
    const int status = run.wait();
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run ended before the kill";
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("killed.json")));
  const auto saved = nlohmann::json::parse(read_file(checkpoint));
  EXPECT_LT(saved["current"]["problem"]["evaluations"].get<std::int64_t>(), std::stoll(kBudget)) << "killed mid-way";
  EXPECT_GE(saved["current"]["generation"].get<std::int64_t>(), generation_at_kill);

  const auto resumed = run_cli(
      "--scenario circle,line --budget " + kBudget + " --seed 4 --quiet --threads 2 --resume " + checkpoint +
      " --checkpoint " + checkpoint + " --out " + dir.file("resumed.json"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto whole = run_cli("--scenario circle,line --budget " + kBudget + " --seed 4 --quiet --threads 1 --out " +
                             dir.file("whole.json"));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_EQ(repeatable_result(dir.file("resumed.json")), repeatable_result(dir.file("whole.json")));
  EXPECT_EQ(resumed.out, whole.out);  // Table 1
}

TEST(CliInterrupt, ResumeRefusesTheCheckpointOfAnotherJob) {
  TempDir dir;
  const auto first = run_cli("--scenario line --budget 60 --quiet --checkpoint " + dir.file("ck.json") +
                             " --out " + dir.file("r.json"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  testing_support::write_file(dir.file("previous.json"), "previous\n");
  const auto other = run_cli("--scenario line --budget 80 --quiet --resume " + dir.file("ck.json") +
                             " --out " + dir.file("previous.json"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_EQ(other.err, "fopid_tune: " + dir.file("ck.json") +
                           ": checkpoint of another job: budget = 60 there, 80 in this run\n");
  EXPECT_EQ(read_file(dir.file("previous.json")), "previous\n");
  const auto nlopt = run_cli("--scenario line --budget 60 --quiet --optimizer isres --resume " +
                             dir.file("ck.json") + " --out " + dir.file("n.json"));
  EXPECT_EQ(nlopt.exit_code, 2);
  EXPECT_THAT(nlopt.err, HasSubstr("--resume with --optimizer isres: none of these runs can be "
                                   "checkpointed or resumed"));
}

struct Interruption {
  int signal_number;
  std::string optimizer;
};
void PrintTo(const Interruption& p, std::ostream* os) {
  *os << (p.signal_number == SIGINT ? "SIGINT " : "SIGTERM ") << p.optimizer;
}

class CliStopSignal : public ::testing::TestWithParam<Interruption> {};

// Some 20 s of work on two threads (the sanitizer build is 15-20 times slower).
const std::string kStopBudget = std::to_string(testing_support::sized_for_build(20000, 1500));

TEST_P(CliStopSignal, StopsAfterTheBatchWritingTheBestSoFarWithStatus130) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  const std::string checkpoint = dir.file("ck.json");
  // Not --quiet: the first progress line says that the run (and its signal handlers) started.
  std::vector<std::string> arguments = {"--scenario", "all", "--budget", kStopBudget, "--threads", "2",
                                        "--optimizer", GetParam().optimizer, "--out", out};
  if (GetParam().optimizer == "ea") arguments.insert(arguments.end(), {"--checkpoint", checkpoint});
  Background run(arguments, dir.file("out.txt"), dir.file("err.txt"));
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(wait_until(run, [&] { return read_file(dir.file("err.txt")).find("evaluations") != std::string::npos; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  run.signal(GetParam().signal_number);
  const int status = run.wait();
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string err = read_file(dir.file("err.txt"));
  EXPECT_THAT(err, HasSubstr("(interrupted)"));
  EXPECT_THAT(err, HasSubstr("wrote " + out));
  // Table 1 marks the run as stopped (outputs/table1.hpp).
  EXPECT_THAT(read_file(dir.file("out.txt")),
              HasSubstr("| Best so far (" + GetParam().optimizer + "), interrupted after "));

  const auto j = nlohmann::json::parse(read_file(out));
  ASSERT_EQ(j["runs"].size(), 1u);
  const auto& r = j["runs"][0];
  EXPECT_EQ(r["stop_reason"], "interrupted");
  const auto evaluations = r["evaluations"].get<std::int64_t>();
  EXPECT_GT(evaluations, 0);
  EXPECT_LT(evaluations, std::stoll(kStopBudget));
  EXPECT_EQ(r["history"].back()["evaluation"], evaluations);
  EXPECT_EQ(j["table1"]["optimal_cost"], r["best_cost"]);
  EXPECT_TRUE(r["best_cost"].is_number());
  if (GetParam().optimizer == "ea") {
    // The EA stops between generations, so its last checkpoint is the state it stopped in.
    const auto saved = nlohmann::json::parse(read_file(checkpoint));
    EXPECT_EQ(saved["current"]["generation"], r["generations"].size());
    EXPECT_EQ(saved["current"]["problem"]["evaluations"], evaluations);
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, CliStopSignal,
                         ::testing::Values(Interruption{SIGINT, "ea"}, Interruption{SIGTERM, "ea"},
                                           Interruption{SIGINT, "crs2"}, Interruption{SIGTERM, "isres"}));

}  // namespace
}  // namespace fopid
