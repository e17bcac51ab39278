// The tracking–effort Pareto front from the command line (issue 13, item 5): tune --objectives
// end to end (the result's pareto and multi_objective, the same bytes for any --threads, the
// figure and the report's section), and Ctrl-C with the front so far.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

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
using testing_support::write_file;

TEST(CliPareto, TuneWritesTheFrontItsKneeAndTheReferencesTheSameForAnyThreadCount) {
  TempDir dir;
  write_file(dir.file("optimum.json"), R"({"Kp": 20, "Ki": 5, "Kd": 9.51, "a": 0, "b": 0.672})");
  const std::string common = "--scenario circle,line --budget 160 --seed 3 --objectives iae,effort --optimizer nsga2 "
                             "--reference-gains " + dir.file("optimum.json") + " --quiet";
  const auto one = run_cli(common + " --threads 1 --out " + dir.file("one.json"));
  const auto two = run_cli(common + " --threads 2 --out " + dir.file("two.json") + " --plot " + dir.file("figs"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(repeatable_result(dir.file("one.json")), repeatable_result(dir.file("two.json")));

  const auto j = nlohmann::json::parse(read_file(dir.file("one.json")));
  EXPECT_EQ(j["schema"], "fopid-tune/result/6");
  EXPECT_EQ(j["criterion"], "iae");
  const auto& front = j["pareto"];
  ASSERT_GE(front.size(), 3u);
  for (std::size_t i = 0; i < front.size(); ++i) {
    EXPECT_EQ(front[i]["gains"].size(), 5u);
    EXPECT_EQ(front[i]["objectives"].size(), 2u);
    if (i > 0) {
      EXPECT_GT(front[i]["objectives"]["iae"], front[i - 1]["objectives"]["iae"]);
      EXPECT_LT(front[i]["objectives"]["effort"], front[i - 1]["objectives"]["effort"]);
    }
  }
  const auto& multi = j["multi_objective"];
  EXPECT_EQ(multi["objectives"], nlohmann::json({"iae", "effort"}));
  EXPECT_EQ(multi["evaluated"], 160);
  EXPECT_EQ(j["runs"][0]["evaluations"], 160);
  const std::size_t knee = multi["knee"]["index"].get<std::size_t>();
  ASSERT_LT(knee, front.size());
  EXPECT_EQ(multi["knee"]["gains"], front[knee]["gains"]);
  EXPECT_THAT(multi["knee"]["definition"].get<std::string>(), HasSubstr("farthest from the line through its two ends"));
  ASSERT_EQ(multi["references"].size(), 2u);
  EXPECT_EQ(multi["references"][0]["label"], "paper (Table 1)");
  EXPECT_EQ(multi["references"][0]["objectives"]["iae"], j["paper"]["cost"]);
  EXPECT_EQ(multi["references"][1]["label"], dir.file("optimum.json"));
  EXPECT_EQ(j["table1"]["optimal"], front[0]["gains"]);  // the best-IAE end
  // Table 1 is printed as for any run.
  EXPECT_THAT(one.out, HasSubstr("Optimal value (nsga2)"));

  // The figure, and the report's section with the knee's row and both references.
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.file("figs/pareto_front.png")));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.file("figs/pareto_front.svg")));
  const std::string script = read_file(dir.file("figs/plots.gp"));
  EXPECT_THAT(script, HasSubstr("every ::" + std::to_string(knee) + "::" + std::to_string(knee)));
  EXPECT_THAT(script, HasSubstr("knee: "));
  const auto plotted = run_cli("plot " + dir.file("one.json") + " --format png --out " + dir.file("figures/one"));
  ASSERT_EQ(plotted.exit_code, 0) << plotted.err;
  const auto report = run_cli("report " + dir.file("one.json") + " --figures " + dir.file("figures") + " --out " +
                              dir.file("report.md"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string md = read_file(dir.file("report.md"));
  EXPECT_THAT(md, HasSubstr("## The tracking–effort Pareto front without a torque limit"));
  EXPECT_THAT(md, HasSubstr(", knee**"));
  EXPECT_THAT(md, HasSubstr("| paper (Table 1) |"));
  EXPECT_THAT(md, HasSubstr("| " + dir.file("optimum.json") + " |"));
  EXPECT_THAT(md, HasSubstr("pareto_front.png"));
}

// A signal test (its own CTest entry): a finite budget that a lost signal spends in seconds.
TEST(ParetoSignal, CtrlCStopsAfterTheGenerationWithTheFrontSoFar) {
  TempDir dir;
  const std::string out = dir.file("r.json");
  // Not --quiet: the first progress line says that the run (and its signal handlers) started.
  Background run({"--scenario", "all", "--budget", "20000", "--threads", "2", "--objectives", "iae,effort",
                  "--optimizer", "nsga2", "--out", out},
                 dir.file("out.txt"), dir.file("err.txt"));
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(wait_until(run, [&] { return read_file(dir.file("err.txt")).find("evaluations") != std::string::npos; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  run.signal(SIGINT);
  const int status = run.wait();
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(j["runs"][0]["stop_reason"], "interrupted");
  const auto evaluations = j["runs"][0]["evaluations"].get<std::int64_t>();
  EXPECT_GT(evaluations, 0);
  EXPECT_LT(evaluations, 20000);
  EXPECT_EQ(evaluations % 40, 0) << "stopped after a whole generation of 40";
  EXPECT_EQ(j["multi_objective"]["evaluated"], evaluations);
  EXPECT_FALSE(j["pareto"].empty());
  EXPECT_TRUE(j["multi_objective"]["knee"].is_object());
}

}  // namespace
}  // namespace fopid
