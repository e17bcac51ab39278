// `fopid_tune study` end to end: its runs repeat as plain `tune` runs, the file, the CSV, the
// figures and the report, --fix on tune, Ctrl-C.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::Background;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;
using testing_support::wait_until;

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_file(path)); }

TEST(CliStudy, ARunOfTheStudyIsTheTuneRunWithItsSeed) {
  TempDir dir;
  const auto s = run_cli("study --scenario line,circle --optimizer ea,crs2 --seeds 2 --seed-base 3 --budget 120 "
                         "--quiet --out " + dir.file("s.json") + " --csv " + dir.file("s.csv"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto study = read_json(dir.file("s.json"));
  EXPECT_EQ(study["schema"], "fopid-tune/study/2");
  for (const char* key : {"budget", "runs", "best_known", "ert", "fixed_budget", "win_rate", "rank_sum",
                          "seeds", "seed_base", "optimizers", "interrupted", "scenario_definitions"}) {
    EXPECT_TRUE(study.contains(key)) << key;
  }
  EXPECT_EQ(study["budget"], 120);
  EXPECT_EQ(study["interrupted"], false);
  ASSERT_EQ(study["runs"].size(), 4u);
  EXPECT_TRUE(study["rank_sum"]["tests"].contains("crs2"));
  EXPECT_EQ(study["rank_sum"]["reference"], "ea");
  for (const auto& run : study["runs"]) {
    const std::string optimizer = run["optimizer"];
    const std::uint64_t seed = run["seed"];
    const auto t = run_cli("--scenario line,circle --optimizer " + optimizer + " --seed " + std::to_string(seed) +
                           " --budget 120 --quiet --out " + dir.file("t.json"));
    ASSERT_EQ(t.exit_code, 0) << t.err;
    const auto tuned = read_json(dir.file("t.json"))["runs"][0];
    nlohmann::json history = nlohmann::json::array();
    for (const auto& h : tuned["history"]) history.push_back({{"evaluation", h["evaluation"]}, {"best_cost", h["best_cost"]}});
    // The same bytes: the history, the best point and cost.
    EXPECT_EQ(run["history"].dump(), history.dump()) << optimizer << " seed " << seed;
    EXPECT_EQ(run["best_point"].dump(), tuned["best_gains"].dump()) << optimizer << " seed " << seed;
    EXPECT_EQ(run["best_cost"].dump(), tuned["best_cost"].dump());
  }
  // The IOHanalyzer CSV: a line per history entry of each run.
  const std::string csv = read_file(dir.file("s.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "function_id,algorithm_id,dimension,run_id,evaluations,best_y");
  std::size_t entries = 0;
  for (const auto& run : study["runs"]) entries += run["history"].size();
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), entries + 1);
}

// A robust study's run with seed s is tune --uncertainty ... --seed s --draw-seed D, D the study's
// --draw-seed or, by default, its --seed-base: every run is on the same draws.
TEST(CliStudy, ARobustRunIsTheTuneRunWithItsSeedAndTheStudysDrawSeed) {
  TempDir dir;
  const std::string robust = " --uncertainty default --samples 2 --risk worst";
  for (const std::string draw_seed : {"", "9"}) {
    SCOPED_TRACE("--draw-seed " + draw_seed);
    const std::string given = draw_seed.empty() ? "" : " --draw-seed " + draw_seed;
    const auto s = run_cli("study --scenario line --optimizer ea --seeds 2 --seed-base 3 --budget 60 --quiet" + robust +
                           given + " --out " + dir.file("s.json"));
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const auto study = read_json(dir.file("s.json"));
    const std::uint64_t expected_draw_seed = draw_seed.empty() ? 3 : 9;
    EXPECT_EQ(study["robust"]["draw_seed"], expected_draw_seed);
    EXPECT_EQ(study["robust"]["samples"], 2);
    EXPECT_EQ(study["robust"]["risk"], "worst");
    ASSERT_EQ(study["runs"].size(), 2u);
    for (const auto& run : study["runs"]) {
      const std::uint64_t seed = run["seed"];
      const auto t = run_cli("--scenario line --optimizer ea --seed " + std::to_string(seed) + " --budget 60 --quiet" +
                             robust + " --validate 0 --draw-seed " + std::to_string(expected_draw_seed) + " --out " +
                             dir.file("t.json"));
      ASSERT_EQ(t.exit_code, 0) << t.err;
      const auto tuned = read_json(dir.file("t.json"));
      EXPECT_EQ(tuned["robust"]["draw_seed"], expected_draw_seed);
      nlohmann::json history = nlohmann::json::array();
      for (const auto& h : tuned["runs"][0]["history"]) {
        history.push_back({{"evaluation", h["evaluation"]}, {"best_cost", h["best_cost"]}});
      }
      EXPECT_EQ(run["history"].dump(), history.dump()) << "seed " << seed;
      EXPECT_EQ(run["best_point"].dump(), tuned["runs"][0]["best_gains"].dump()) << "seed " << seed;
      EXPECT_EQ(run["best_cost"].dump(), tuned["runs"][0]["best_cost"].dump()) << "seed " << seed;
    }
  }
  // tune's draws follow --seed by default: --seed 4 alone is not the study's run of seed 4.
  const auto t = run_cli("--scenario line --optimizer ea --seed 4 --budget 60 --quiet" + robust + " --validate 0 --out " +
                         dir.file("t.json"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto tuned = read_json(dir.file("t.json"));
  EXPECT_EQ(tuned["robust"]["draw_seed"], 4);
  EXPECT_NE(tuned["runs"][0]["best_cost"].dump(), read_json(dir.file("s.json"))["runs"][1]["best_cost"].dump());
  // The report says what the runs minimised.
  const auto r = run_cli("report " + dir.file("s.json") + " --out " + dir.file("s.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(read_file(dir.file("s.md")), HasSubstr("Every run minimises the robust objective: the worst of a "
                                                     "candidate's costs on 2 training draws of the uncertainty set, "
                                                     "the same draws (draw seed 9) in every run."));
}

TEST(CliStudy, TheSameFileForAnyThreadCount) {
  TempDir dir;
  for (const char* threads : {"1", "2", "5"}) {
    const auto r = run_cli("study --scenario line --optimizer ea,isres --seeds 3 --budget 60 --quiet --threads " +
                           std::string(threads) + " --out " + dir.file(std::string("s") + threads + ".json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  auto strip = [](nlohmann::json j) {
    for (const char* key : {"threads", "parallel_runs", "threads_per_run", "wall_seconds", "command"}) j.erase(key);
    return j.dump();
  };
  EXPECT_EQ(strip(read_json(dir.file("s1.json"))), strip(read_json(dir.file("s2.json"))));
  EXPECT_EQ(strip(read_json(dir.file("s1.json"))), strip(read_json(dir.file("s5.json"))));
}

TEST(CliStudy, VariantsFixTheirParametersAndAreComparedAsGroups) {
  TempDir dir;
  const auto r = run_cli("study --scenario line --optimizer ea --seeds 2 --budget 80 --quiet --variants "
                         "'pid:a=1,b=1;fopid:;pd_b:Ki=0,a=1' --out " + dir.file("v.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = read_json(dir.file("v.json"));
  ASSERT_EQ(v["runs"].size(), 6u);
  EXPECT_EQ(v["rank_sum"]["reference"], "fopid");
  EXPECT_TRUE(v["win_rate"].contains("pd_b"));
  EXPECT_EQ(v["variants"][2], nlohmann::json({{"name", "pd_b"}, {"fixed", {{"Ki", 0.0}, {"a", 1.0}}}}));
  for (const auto& run : v["runs"]) {
    if (run["variant"] == "pid") {
      EXPECT_EQ(run["best_point"]["a"], 1.0);
      EXPECT_EQ(run["best_point"]["b"], 1.0);
    }
    if (run["variant"] == "pd_b") {
      EXPECT_EQ(run["best_point"]["Ki"], 0.0);
      EXPECT_EQ(run["best_point"]["a"], 1.0);
    }
  }
}

TEST(CliStudy, TuneFixHoldsTheParametersAndEqualsTheStudyRun) {
  TempDir dir;
  const auto t = run_cli("--scenario line --fix a=1,b=1 --seed 2 --budget 100 --quiet --out " + dir.file("t.json"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto tuned = read_json(dir.file("t.json"));
  EXPECT_EQ(tuned["bounds"]["a"], nlohmann::json({1.0, 1.0}));
  EXPECT_EQ(tuned["table1"]["initial"]["a"], 1.0);  // the initial point takes the fixed value
  for (const auto& h : tuned["runs"][0]["history"]) {
    EXPECT_EQ(h["gains"]["a"], 1.0);
    EXPECT_EQ(h["gains"]["b"], 1.0);
  }
  const auto s = run_cli("study --scenario line --fix a=1,b=1 --seeds 1 --seed-base 2 --budget 100 --quiet --out " +
                         dir.file("s.json"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto study = read_json(dir.file("s.json"));
  EXPECT_EQ(study["fixed"], nlohmann::json({{"a", 1.0}, {"b", 1.0}}));
  EXPECT_EQ(study["runs"][0]["best_point"].dump(), tuned["runs"][0]["best_gains"].dump());
}

TEST(CliStudy, PlotAndReportOfAStudyFile) {
  TempDir dir;
  const std::string study = dir.file("study.json");
  ASSERT_EQ(run_cli("study --scenario line --optimizer ea,esch --seeds 3 --budget 60 --quiet --out " + study +
                    " --plot " + dir.file("figs"))
                .exit_code,
            0);
  for (const char* name : {"study_ecdf", "study_regret", "study_win_rate"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir.file(std::string("figs/") + name + ".png"))) << name;
  }
  const auto p = run_cli("plot " + study + " --out " + dir.file("figures/study") + " --format png");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_THAT(p.out, HasSubstr("wrote 3 figures"));
  const auto r = run_cli("report " + study + " --figures " + dir.file("figures") + " --out " + dir.file("r.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_file(dir.file("r.md"));
  EXPECT_THAT(md, HasSubstr("# Optimiser study"));
  EXPECT_THAT(md, HasSubstr("Expected running time (ERT)"));
  EXPECT_THAT(md, HasSubstr("](figures/study/study_ecdf.png)"));
  // --figures behaves as for a result file: every figure must be there, and without it the report
  // has none.
  const auto missing = run_cli("report " + study + " --figures " + dir.file("nowhere") + " --out " + dir.file("m.md"));
  EXPECT_TRUE(testing_support::refused_in_one_line(
      missing, dir.file("nowhere/study/study_ecdf.png") + ": not found (draw the figures first: fopid_tune plot " + study +
                   " --out " + dir.file("nowhere/study") + ")"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.md")));
  const auto bare = run_cli("report " + study + " --out " + dir.file("bare.md"));
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  EXPECT_THAT(read_file(dir.file("bare.md")), ::testing::Not(HasSubstr("![")));
  EXPECT_THAT(read_file(dir.file("bare.md")), HasSubstr("Expected running time (ERT)"));
  // The report's numbers are the file's: its best known cost is printed.
  const auto j = read_json(study);
  EXPECT_EQ(j["ert"]["esch"].size(), 4u);
}

// A signal test (suite ...Signal: its own CTest entry): 100 runs of a quarter of a second each, so
// that the signal lands mid-study and a lost one fails in half a minute.
TEST(StudySignal, CtrlCWritesTheFinishedRunsMarkedInterrupted) {
  TempDir dir;
  const std::string out = dir.file("s.json");
  Background run({"study", "--scenario", "line", "--optimizer", "ea", "--seeds", "100", "--budget", "400",
                  "--threads", "1", "--out", out},
                 dir.file("out.txt"), dir.file("err.txt"));
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(wait_until(run, [&] { return read_file(dir.file("err.txt")).find("[study] 2/100") != std::string::npos; }));
  run.signal(SIGINT);
  const int status = run.wait();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_THAT(read_file(dir.file("err.txt")), HasSubstr("runs finished and written (\"interrupted\": true)"));
  const auto j = read_json(out);
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_EQ(j["planned_runs"], 100);
  EXPECT_GE(j["runs"].size(), 2u);
  EXPECT_LT(j["runs"].size(), 100u);
  for (const auto& r : j["runs"]) EXPECT_EQ(r["evaluations"], 400);
}

}  // namespace
}  // namespace fopid
