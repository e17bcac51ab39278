// `fopid_tune [tune]` end to end: the result file's fields, Table 1 on stdout, bad flags.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "support/reference_values.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::refused_in_one_line;
using testing_support::run_cli;
using testing_support::TempDir;

TEST(CliTune, WritesEveryFieldOfTheResultAndTable1) {
  TempDir dir;
  const std::string out = dir.file("r/tune.json");
  const auto r = run_cli("--scenario all --budget 120 --optimizer all --seed 3 --quiet --out " + out +
                         " --markdown " + dir.file("r/table1.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // --quiet
  for (const char* label : {"| Initial value |", "| Optimal value (ea) |", "| Optimal value (crs2) |",
                            "| Optimal value (isres) |", "| Optimal value (esch) |", "| Paper's optimum |"}) {
    EXPECT_THAT(r.out, HasSubstr(label));
  }
  EXPECT_EQ(testing_support::before_verdict(testing_support::read_file(dir.file("r/table1.md"))),
            testing_support::before_verdict(r.out));
  const auto j = nlohmann::json::parse(testing_support::read_file(out));
  EXPECT_EQ(j["schema"], "fopid-tune/result/6");
  for (const char* key : {"version", "command", "scenarios", "criterion", "fractional", "budget", "seed",
                          "threads", "bounds", "table1", "paper", "runs", "robust", "metric_units"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["robust"].is_null());  // a nominal job
  EXPECT_EQ(j["scenarios"], nlohmann::json({"circle", "s_shape", "lemniscate", "line", "line_disturbed"}));
  EXPECT_EQ(j["criterion"], "iae");
  EXPECT_EQ(j["fractional"], "gl");
  EXPECT_EQ(j["budget"], 120);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["bounds"]["Kp"], nlohmann::json({0, 20}));
  EXPECT_EQ(j["table1"]["initial"], nlohmann::json({{"Kp", 1}, {"Ki", 1}, {"Kd", 1}, {"a", 0.7}, {"b", 0.1}}));
  EXPECT_EQ(j["paper"]["gains"]["Kp"], 5.7632);
  // The paper's row and the initial point's cost: the independent model's values.
  EXPECT_NEAR(j["paper"]["cost"].get<double>(), testing_support::kPaperGainsCost,
              testing_support::kIndependentTolerance * testing_support::kPaperGainsCost);
  EXPECT_NEAR(j["table1"]["initial_cost"].get<double>(), testing_support::kInitialPointCost,
              testing_support::kIndependentTolerance * testing_support::kInitialPointCost);
  // Every per-channel metric names its channels; metric_units gives their units.
  EXPECT_EQ(j["paper"]["scenarios"]["circle"]["iae"].size(), 3u);
  EXPECT_TRUE(j["paper"]["scenarios"]["circle"]["iae"]["theta"].is_number());
  EXPECT_EQ(j["metric_units"]["iae"], nlohmann::json({{"x", "m s"}, {"y", "m s"}, {"theta", "rad s"}}));
  EXPECT_EQ(j["metric_units"]["itse"]["y"], "m^2 s^2");
  EXPECT_EQ(j["metric_units"]["max_abs_error"]["theta"], "rad");
  EXPECT_TRUE(j["population"].is_null()) << "each optimiser's default";
  ASSERT_EQ(j["runs"].size(), 4u);
  double best = 1e300;
  std::string best_name;
  for (const auto& run : j["runs"]) {
    for (const char* key : {"optimizer", "best_gains", "best_cost", "evaluations", "population",
                            "wall_seconds", "stop_reason", "stop_message", "history", "generations",
                            "scenarios"}) {
      EXPECT_TRUE(run.contains(key)) << key;
    }
    EXPECT_EQ(run["evaluations"], 120);
    EXPECT_EQ(run["stop_reason"], "budget");
    EXPECT_EQ(run["stop_message"], "spent the budget of 120 evaluations");
    EXPECT_FALSE(run.contains("nlopt_result_code"));
    // The population used, not 0: the EA's 15, NLopt's defaults; NLopt's result apart.
    const std::string name = run["optimizer"];
    EXPECT_EQ(run["population"], name == "ea" ? 15 : name == "crs2" ? 60 : name == "isres" ? 120 : 40);
    if (name == "ea") {
      EXPECT_FALSE(run.contains("details")) << "the EA has no optimiser-specific details";
    } else if (name == "crs2") {
      // crs2's local mutation may ask for a point past maxeval, which the objective refuses.
      EXPECT_THAT(run["details"]["nlopt_result"].get<std::string>(),
                  testing::AnyOf("maxeval_reached", "forced_stop"));
    } else {
      EXPECT_EQ(run["details"], nlohmann::json({{"nlopt_result", "maxeval_reached"}, {"nlopt_result_code", 5}}));
    }
    EXPECT_EQ(run["history"].back()["evaluation"], 120);
    for (const auto& h : run["history"]) {
      for (const char* key : {"evaluation", "best_cost", "gains"}) EXPECT_TRUE(h.contains(key));
    }
    for (const auto& g : run["generations"]) {
      for (const char* key : {"generation", "evaluations", "best", "median", "worst"}) EXPECT_TRUE(g.contains(key));
      EXPECT_LE(g["best"].get<double>(), g["median"].get<double>());
      EXPECT_LE(g["median"].get<double>(), g["worst"].get<double>());
    }
    for (const char* key : {"iae", "max_abs_error", "final_error", "cost"}) {
      EXPECT_TRUE(run["scenarios"]["lemniscate"].contains(key)) << key;
    }
    if (run["best_cost"].get<double>() < best) {
      best = run["best_cost"].get<double>();
      best_name = run["optimizer"].get<std::string>();
    }
  }
  EXPECT_EQ(j["table1"]["optimizer"], best_name);  // table1.optimal is the best over the runs
  EXPECT_EQ(j["table1"]["optimal_cost"], best);
}

// The quality of the main job: `--scenario all --budget 4000 --seed 1` reaches the optimum of
// results/table1.json (within 0.1 %), beside the paper's gains at their independent cost. In the
// sanitizer build a tenth of the budget runs the same path, without the quality bar.
TEST(CliTune, TheMainJobReachesItsOptimumWithinATenthOfAPercent) {
  TempDir dir;
  const int budget = testing_support::sized_for_build(4000, 400);
  const auto r = run_cli("--scenario all --budget " + std::to_string(budget) + " --seed 1 --quiet --out " +
                         dir.file("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(testing_support::read_file(dir.file("r.json")));
  const double optimum = j["table1"]["optimal_cost"].get<double>();
  if (budget == 4000) {
    EXPECT_LE(optimum, testing_support::kMainJobOptimumCost * 1.001);
    EXPECT_GE(optimum, testing_support::kMainJobOptimumCost * 0.999);
  }
  EXPECT_NEAR(j["paper"]["cost"].get<double>(), testing_support::kPaperGainsCost,
              testing_support::kIndependentTolerance * testing_support::kPaperGainsCost);
  EXPECT_THAT(r.out, HasSubstr("| Paper's optimum | 5.7632 | 0.005596 | 3.296 | 0.893 | 0.394 | 31.3482 |"));
}

TEST(CliTune, TuneIsTheDefaultCommandAndShowsProgress) {
  TempDir dir;
  const auto a = run_cli("--scenario line --budget 50 --out " + dir.file("a.json"));
  const auto b = run_cli("tune --scenario line --budget 50 --quiet --out " + dir.file("b.json"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_THAT(a.err, HasSubstr("[ea] 50/50 evaluations"));
  EXPECT_THAT(a.err, HasSubstr("eval/s"));
}

// The first progress line comes after the first batch, before any speed can be measured: it
// says so instead of "0 eval/s 0.0 s left"; the later lines have the speed.
TEST(CliTune, TheProgressLineNeverShowsASpeedItHasNotMeasured) {
  TempDir dir;
  const auto r = run_cli("--scenario line --budget 120 --out " + dir.file("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.err);
  std::string first, line, last_progress;
  std::getline(lines, first);
  EXPECT_THAT(first, ::testing::MatchesRegex(R"(\[ea\] 15/120 evaluations  best [0-9.e+-]+  \(measuring the speed\))"));
  for (std::istringstream all(r.err); std::getline(all, line);) {
    EXPECT_THAT(line, ::testing::Not(HasSubstr(" 0 eval/s"))) << line;
    if (line.rfind("[ea]", 0) == 0) last_progress = line;
  }
  EXPECT_THAT(last_progress, ::testing::MatchesRegex(R"(\[ea\] 120/120 evaluations  best [0-9.e+-]+  [1-9][0-9]* eval/s)"));
}

// A budget that buys only the first batch searches nothing; a best point that diverges is no
// controller. Both are said on stderr (even with --quiet), and the run goes on (exit 0).
TEST(CliTune, WarnsWhenNothingIsSearchedOrTheBestGainsDiverge) {
  TempDir dir;
  const std::string out = " --quiet --scenario line --out " + dir.file("r.json");
  const auto one = run_cli("--budget 1" + out);
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_THAT(one.err, HasSubstr("fopid_tune: warning: --budget = 1: ea evaluates the initial point only and "
                                 "searches nothing\n"));
  const auto population = run_cli("--budget 50 --population 50" + out);
  EXPECT_EQ(population.exit_code, 0) << population.err;
  EXPECT_EQ(population.err, "fopid_tune: warning: --budget = 50: not above ea's initial population (50), so it "
                            "evaluates that population only and searches nothing (raise --budget above 50 or "
                            "lower --population)\n");
  const auto nlopt = run_cli("--budget 1 --optimizer crs2" + out);
  EXPECT_THAT(nlopt.err, HasSubstr("warning: --budget = 1: crs2 evaluates the initial point only"));
  // One evaluation more than the EA's default population of 15: a search, and no warning.
  const auto searched = run_cli("--budget 16" + out);
  EXPECT_EQ(searched.exit_code, 0);
  EXPECT_EQ(searched.err, "");
  // Every run diverges at once when the error cap is below the first sample's error.
  const auto diverged = run_cli("--budget 60 --error-cap 1e-9" + out);
  EXPECT_EQ(diverged.exit_code, 0) << diverged.err;
  EXPECT_THAT(diverged.err, ::testing::MatchesRegex("fopid_tune: warning: the best gains found \\(ea, cost "
                                                    "[0-9.e+-]+\\) diverge on line, so they are no working "
                                                    "controller \\(.*\\)\n"));
  EXPECT_TRUE(nlohmann::json::parse(testing_support::read_file(dir.file("r.json")))["runs"].is_array());
}

struct BadTune {
  std::string arguments;
  std::string message;
};
// Readable test names in ctest.
inline void PrintTo(const BadTune& p, std::ostream* os) { *os << p.arguments; }


class CliTuneBadInput : public ::testing::TestWithParam<BadTune> {};

TEST_P(CliTuneBadInput, OneLineExitTwoNoOutput) {
  TempDir dir;
  const auto r = run_cli("--scenario line --quiet " + GetParam().arguments + " --out " + dir.file("t.json"));
  EXPECT_TRUE(refused_in_one_line(r, GetParam().message));
  EXPECT_FALSE(std::filesystem::exists(dir.file("t.json")));
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, CliTuneBadInput,
    ::testing::Values(BadTune{"--budget 0", "--budget = 0: must be >= 1"},
                      BadTune{"--budget -5", "--budget = -5: must be >= 1"},
                      BadTune{"--budget 100000000000", "--budget = 100000000000: must be <= 10000000"},
                      BadTune{"--optimizer pso2", "--optimizer = \"pso2\": unknown optimiser (expected one of: ea, crs2, isres, esch, neldermead, sbplx, cmaes, xnes, pso, sade, de1220, gaco, nsga2, random)"},
                      BadTune{"--bounds Kp=5:1", "--bounds Kp=5:1: lower bound 5 > upper bound 1"},
                      BadTune{"--initial Kp=30,Ki=1,Kd=1,a=0.7,b=0.1", "--initial Kp = 30: must lie inside the bounds"},
                      BadTune{"--threads -1", "--threads = -1: must be in [0, 1024]"},
                      BadTune{"--population 2", "--population = 2"},
                      BadTune{"--seed x", "--seed"}));

}  // namespace
}  // namespace fopid
