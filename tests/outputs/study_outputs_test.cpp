// The outputs of an optimiser study on a tiny hand-made study: the JSON pieces (study_json.hpp),
// the IOHanalyzer CSV (iohanalyzer_csv.hpp), the figures' data and their drawing
// (study_figures.hpp) and the Markdown section (study_report.hpp), checked byte for byte or value
// for value against numbers worked out by hand below.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "fopid/outputs/iohanalyzer_csv.hpp"
#include "fopid/outputs/study_figures.hpp"
#include "fopid/outputs/study_json.hpp"
#include "fopid/outputs/study_report.hpp"
#include "fopid/support/errors.hpp"
#include "support/figure_checks.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::is_png;
using testing_support::read_file;
using testing_support::TempDir;

StudyRun run(const std::string& optimizer, std::uint64_t seed, std::vector<StudyImprovement> history) {
  StudyRun r;
  r.optimizer = optimizer;
  r.seed = seed;
  r.evaluations = 20;
  r.budget = 20;
  r.history = std::move(history);
  r.best_cost = r.history.back().best_cost;
  r.best_point = {20, 5, 9.5, 0.25, 0.5};
  return r;
}

// Best known 1 (ea, seed 1), so a target is 1 + precision and a regret is cost - 1:
//   ea 1:   cost 4 from evaluation 1, 2 from 5, 1 from 12   (evaluations 20)
//   ea 2:   cost 3 from evaluation 2, 1.5 from 20
//   crs2 1: cost 10 from evaluation 1, 1.75 from 3
std::vector<StudyRun> tiny_study() {
  return {run("ea", 1, {{1, 4.0}, {5, 2.0}, {12, 1.0}}), run("ea", 2, {{2, 3.0}, {20, 1.5}}),
          run("crs2", 1, {{1, 10.0}, {3, 1.75}})};
}

StudyStatistics tiny_statistics() { return compute_study_statistics(tiny_study()); }

TEST(StudyJson, RunAsTheStudyFileHasIt) {
  const nlohmann::json j = study_run_json(tiny_study()[1]);
  EXPECT_EQ(
      j.dump(),
      R"({"best_cost":1.5,"best_point":{"Kd":9.5,"Ki":5.0,"Kp":20.0,"a":0.25,"b":0.5},"budget":20,)"
      R"("evaluations":20,"history":[{"best_cost":3.0,"evaluation":2},{"best_cost":1.5,"evaluation":20}],)"
      R"("optimizer":"ea","seed":2})");
}

TEST(StudyJson, StatisticsWorkedOutByHand) {
  const nlohmann::json j = study_statistics_json(tiny_statistics());
  EXPECT_EQ(j["best_known"], 1.0);
  EXPECT_EQ(j["best_known_given"], false);
  EXPECT_EQ(j["budget"], 20);
  EXPECT_EQ(j["bootstrap"]["resamples"], kBootstrapResamples);
  EXPECT_EQ(j["bootstrap"]["generator"], "counter_random");
  // ea at precision 0.1 (target 1.1): seed 1 reaches it at 12, seed 2 never (20 evaluations):
  // ERT (12 + 20) / 1 = 32. Resamples {1, 1}: 12, {1, 2}: 32, {2, 2}: none (a quarter of them),
  // so the interval is [12, unbounded].
  const nlohmann::json& ea = j["ert"]["ea"];
  ASSERT_EQ(ea.size(), 4u);
  EXPECT_EQ(ea[0]["precision"], 0.1);
  EXPECT_DOUBLE_EQ(ea[0]["cost"].get<double>(), 1.1);
  EXPECT_EQ(ea[0]["ert"], 32.0);
  EXPECT_EQ(ea[0]["ci95"], nlohmann::json::parse("[12.0, null]"));
  EXPECT_EQ(ea[0]["successes"], 1);
  EXPECT_EQ(ea[0]["runs"], 2);
  EXPECT_EQ(ea[3]["ert"], 32.0);  // 1e-4: seed 1 ends exactly at the best known cost
  // crs2 never gets within 10 %: null ERT and interval.
  EXPECT_EQ(j["ert"]["crs2"][0]["ert"], nullptr);
  EXPECT_EQ(j["ert"]["crs2"][0]["ci95"], nlohmann::json::parse("[null, null]"));
  // Fixed budgets 10 and 20: ea has 2 and 3 at 10 (median 2.5), 1 and 1.5 at 20.
  EXPECT_EQ(j["fixed_budget"]["ea"], nlohmann::json::parse(R"([
      {"budget": 10, "runs": 2, "q1": 2.25, "median": 2.5, "q3": 2.75},
      {"budget": 20, "runs": 2, "q1": 1.125, "median": 1.25, "q3": 1.375}])"));
  EXPECT_EQ(j["fixed_budget"]["crs2"][1]["median"], 1.75);
  // Both ea runs beat crs2's 1.75.
  EXPECT_EQ(j["win_rate"], nlohmann::json::parse(R"({"ea": {"ea": 0.5, "crs2": 1.0},
                                                       "crs2": {"ea": 0.0, "crs2": 0.5}})"));
  // crs2's 1.75 against ea's 1 and 1.5: U = 2 of the 2 pairs; exact, P(U >= 2) = 1/3, p = 2/3.
  EXPECT_EQ(j["rank_sum"]["reference"], "ea");
  const nlohmann::json& test = j["rank_sum"]["tests"];
  ASSERT_EQ(test.size(), 1u);
  EXPECT_EQ(test["crs2"]["u"], 2.0);
  EXPECT_DOUBLE_EQ(test["crs2"]["p"].get<double>(), 2.0 / 3.0);
  EXPECT_EQ(test["crs2"]["method"], "exact");
  EXPECT_EQ(test["crs2"]["runs"], 1);
  EXPECT_EQ(test["crs2"]["reference_runs"], 2);
}

TEST(IohAnalyzerCsv, ExactBytesOfATinyStudy) {
  EXPECT_EQ(iohanalyzer_csv(tiny_study(), "fopid_iae"),
            "function_id,algorithm_id,dimension,run_id,evaluations,best_y\n"
            "fopid_iae,ea,5,1,1,4\n"
            "fopid_iae,ea,5,1,5,2\n"
            "fopid_iae,ea,5,1,12,1\n"
            "fopid_iae,ea,5,1,20,1\n"  // the run's length: its last evaluation
            "fopid_iae,ea,5,2,2,3\n"
            "fopid_iae,ea,5,2,20,1.5\n"  // an improvement at the last evaluation: no extra line
            "fopid_iae,crs2,5,1,1,10\n"
            "fopid_iae,crs2,5,1,3,1.75\n"
            "fopid_iae,crs2,5,1,20,1.75\n");
}

TEST(IohAnalyzerCsv, QuotesNamesWithCommasAndRefusesBadInput) {
  std::vector<StudyRun> runs = {run("pid:a=1,b=1", 7, {{1, 0.1}})};
  EXPECT_EQ(iohanalyzer_csv(runs, "say \"hi\""),
            "function_id,algorithm_id,dimension,run_id,evaluations,best_y\n"
            "\"say \"\"hi\"\"\",\"pid:a=1,b=1\",5,7,1,0.1\n"
            "\"say \"\"hi\"\"\",\"pid:a=1,b=1\",5,7,20,0.1\n");
  EXPECT_THROW(iohanalyzer_csv(runs, ""), InputError);
  runs[0].evaluations = 0;
  EXPECT_THROW(iohanalyzer_csv(runs, "f"), InputError);
}

TEST(StudyFigures, DataFilesWorkedOutByHand) {
  const auto data = study_figure_data(tiny_statistics());
  ASSERT_EQ(data.size(), 3u);
  // ECDF over 51 targets 1 + p: ea seed 1 reaches 6 of them with cost 4 (p >= 3.15), 11 with
  // cost 2 (p >= 1), all 51 with cost 1; seed 2 reaches 8 with cost 3 (p >= 2), 14 with 1.5
  // (p >= 0.5); crs2 reaches 1 with 10 (p = 10) and 12 with 1.75 (p >= 0.8). Shares of 102 and
  // 51 pairs on the grid 1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20.
  EXPECT_EQ(data[0].first, "data/study_ecdf.csv");
  EXPECT_EQ(data[0].second,
            "evaluations,ea,crs2\n"
            "1,0.058823529411764705,0.0196078431372549\n"  // 6/102, 1/51
            "2,0.13725490196078433,0.0196078431372549\n"   // 14/102
            "3,0.13725490196078433,0.23529411764705882\n"  // 12/51
            "4,0.13725490196078433,0.23529411764705882\n"
            "5,0.18627450980392157,0.23529411764705882\n"  // 19/102
            "6,0.18627450980392157,0.23529411764705882\n"
            "8,0.18627450980392157,0.23529411764705882\n"
            "10,0.18627450980392157,0.23529411764705882\n"
            "12,0.5784313725490197,0.23529411764705882\n"  // 59/102
            "16,0.5784313725490197,0.23529411764705882\n"
            "20,0.6372549019607843,0.23529411764705882\n");  // 65/102
  // Regret quartiles: ea has only seed 1 at evaluation 1 (3), then {3, 2}, {1, 2}, {0, 2},
  // {0, 0.5}; crs2 9, then 0.75.
  EXPECT_EQ(data[1].first, "data/study_regret.csv");
  EXPECT_EQ(data[1].second,
            "evaluations,ea_q1,ea_median,ea_q3,crs2_q1,crs2_median,crs2_q3\n"
            "1,3,3,3,9,9,9\n"
            "2,2.25,2.5,2.75,9,9,9\n"
            "3,2.25,2.5,2.75,0.75,0.75,0.75\n"
            "4,2.25,2.5,2.75,0.75,0.75,0.75\n"
            "5,1.25,1.5,1.75,0.75,0.75,0.75\n"
            "6,1.25,1.5,1.75,0.75,0.75,0.75\n"
            "8,1.25,1.5,1.75,0.75,0.75,0.75\n"
            "10,1.25,1.5,1.75,0.75,0.75,0.75\n"
            "12,0.5,1,1.5,0.75,0.75,0.75\n"
            "16,0.5,1,1.5,0.75,0.75,0.75\n"
            "20,0.125,0.25,0.375,0.75,0.75,0.75\n");
  EXPECT_EQ(data[2].first, "data/study_win_rate.csv");
  EXPECT_EQ(data[2].second, ",ea,crs2\nea,0.5,1\ncrs2,0,0.5\n");
}

TEST(StudyFigures, RegretWithoutAValueIsNaN) {
  // A run whose first evaluation is logged after 1 (a history from elsewhere) has no value there.
  std::vector<StudyRun> runs = {run("ea", 1, {{3, 2.0}})};
  const auto data = study_figure_data(compute_study_statistics(runs));
  EXPECT_THAT(data[1].second, HasSubstr("\n1,NaN,NaN,NaN\n2,NaN,NaN,NaN\n3,0,0,0\n"));
}

TEST(StudyFigures, ScriptDrawsEachFigureInEachFormat) {
  PlotOptions options;
  const std::string script = study_figure_script(tiny_statistics(), options);
  for (const char* output :
       {"set output 'study_ecdf.png'", "set output 'study_regret.png'", "set output 'study_win_rate.png'",
        "set output 'study_ecdf.svg'", "set output 'study_regret.svg'", "set output 'study_win_rate.svg'"}) {
    EXPECT_THAT(script, HasSubstr(output));
  }
  // The regret axis is set from the positive quartiles (0.125 ... 9, widened by 1.5).
  EXPECT_THAT(script, HasSubstr("set yrange [0.08333333333333333:13.5]"));
  options.svg = false;
  EXPECT_THAT(study_figure_script(tiny_statistics(), options), ::testing::Not(HasSubstr(".svg'")));
}

TEST(StudyFigures, GnuplotDrawsThemAll) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const std::string out = dir.file("figs");
  const auto written = plot_study(tiny_statistics(), out);
  EXPECT_EQ(written, (std::vector<std::string>{"study_ecdf.png", "study_regret.png", "study_win_rate.png",
                                               "study_ecdf.svg", "study_regret.svg", "study_win_rate.svg"}));
  for (const std::string& file : written) {
    const std::string bytes = read_file(out + "/" + file);
    ASSERT_GT(bytes.size(), 1000u) << file;
    if (file.ends_with(".png")) {
      const std::string svg = read_file(out + "/" + file.substr(0, file.size() - 4) + ".svg");
      EXPECT_TRUE(testing_support::is_png_of_svg_size(bytes, svg)) << file;
    } else {
      EXPECT_THAT(bytes, HasSubstr("<svg")) << file;
    }
  }
  EXPECT_THAT(read_file(out + "/study_ecdf.svg"), HasSubstr("crs2"));
  EXPECT_THAT(read_file(out + "/study_win_rate.svg"), HasSubstr("1.00"));
  EXPECT_EQ(read_file(out + "/data/study_win_rate.csv"), ",ea,crs2\nea,0.5,1\ncrs2,0,0.5\n");
  EXPECT_FALSE(std::filesystem::exists(out + "/gnuplot.log"));  // removed after success
}

// Sixteen optimisers, one run each, whose regrets (cost − the given best known 1) are 10^(i/5):
// sixteen horizontal lines a fifth of a decade apart on the regret figure's log axis.
StudyStatistics sixteen_optimisers() {
  std::vector<StudyRun> runs;
  for (int i = 0; i < 16; ++i) {
    const std::string name = i == 0 ? "ea" : "opt" + std::to_string(i);
    runs.push_back(run(name, 1, {{1, 1.0 + std::pow(10.0, i / 5.0)}, {20, 1.0 + std::pow(10.0, i / 5.0)}}));
  }
  StudyOptions options;
  options.best_known = 1.0;
  return compute_study_statistics(runs, options);
}

TEST(StudyFigures, SixteenOptimisersEachHaveAColourAndADashOfTheirOwn) {
  PlotOptions options;
  options.svg = false;
  const std::string script = study_figure_script(sixteen_optimisers(), options);
  for (const char* figure : {"study_ecdf", "study_regret"}) {
    const std::size_t start = script.find(std::string("set output '") + figure + ".png'");
    ASSERT_NE(start, std::string::npos) << figure;
    const std::string body = script.substr(start, script.find("set output\n", start) - start);
    const std::regex clause(R"re(with (?:steps|lines) lw 2 lc rgb '(#[0-9A-F]{6})' dt (\S+) title "([^"]+)")re");
    std::set<std::string> colours, dashes, names;
    for (auto m = std::sregex_iterator(body.begin(), body.end(), clause); m != std::sregex_iterator(); ++m) {
      colours.insert((*m)[1]);
      dashes.insert((*m)[2]);
      names.insert((*m)[3]);
    }
    EXPECT_EQ(names.size(), 16u) << figure;
    EXPECT_EQ(colours.size(), 16u) << figure;
    EXPECT_EQ(dashes.size(), 16u) << figure;
  }
}

TEST(StudyFigures, SixteenOptimisersAreDrawnEachInItsColour) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  PlotOptions options;
  options.svg = false;
  plot_study(sixteen_optimisers(), dir.file("figs"), options);
  const std::string script = read_file(dir.file("figs/study.gp"));
  std::set<std::string> colours;
  const std::regex colour(R"(lc rgb '(#[0-9A-F]{6})' dt)");
  for (auto m = std::sregex_iterator(script.begin(), script.end(), colour); m != std::sregex_iterator(); ++m) {
    colours.insert((*m)[1]);
  }
  ASSERT_EQ(colours.size(), 16u);
  // Each regret line runs across the plot (some 600 pixels, dashed): more pixels than its key sample.
  EXPECT_TRUE(testing_support::is_figure(dir.file("figs/study_regret.png"), 800, 560,
                                         std::vector<std::string>(colours.begin(), colours.end()), 120));
  EXPECT_TRUE(testing_support::is_figure(dir.file("figs/study_ecdf.png"), 800, 560));
}

TEST(StudyFigures, AMissingGnuplotIsAnInputErrorBeforeAnyFile) {
  TempDir dir;
  PlotOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  EXPECT_THROW(plot_study(tiny_statistics(), dir.file("figs"), options), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("figs")));
}

TEST(StudyFigures, AFailingGnuplotIsAnInputErrorAndLeavesNothing) {
  TempDir dir;
  PlotOptions options;
  options.gnuplot = "/bin/false";
  try {
    plot_study(tiny_statistics(), dir.file("figs"), options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "PlotOptions::gnuplot = /bin/false: failed with status 1 on study.gp and printed nothing; no "
              "figure was "
              "written");
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("figs")));
}

TEST(StudyFigures, AStopRequestEndsGnuplotAndLeavesNothing) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  std::atomic<bool> stop{true};
  PlotOptions options;
  options.stop_flag = &stop;
  EXPECT_THROW(plot_study(tiny_statistics(), dir.file("figs"), options), PlotInterrupted);
  EXPECT_FALSE(std::filesystem::exists(dir.file("figs")));
}

TEST(StudyFigures, ShareAFolderWithOtherFiles) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  testing_support::write_file(dir.file("notes.txt"), "mine");
  PlotOptions options;
  options.svg = false;
  plot_study(tiny_statistics(), dir.path().string(), options);
  EXPECT_EQ(read_file(dir.file("notes.txt")), "mine");
  EXPECT_TRUE(is_png(read_file(dir.file("study_regret.png"))));
  // Drawn again as SVG only: the PNGs of the first drawing go (the manifest lists them).
  options.svg = true;
  options.png = false;
  plot_study(tiny_statistics(), dir.path().string(), options);
  EXPECT_FALSE(std::filesystem::exists(dir.file("study_regret.png")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("study_regret.svg")));
  EXPECT_EQ(read_file(dir.file("notes.txt")), "mine");
}

TEST(StudyReport, TablesWorkedOutByHand) {
  const std::string md = study_report_markdown(tiny_statistics());
  EXPECT_THAT(md, HasSubstr("## Optimiser study\n\nBest known cost 1 (the best final cost of the study), "
                            "budget 20 evaluations; runs: ea 2, crs2 1.\n"));
  EXPECT_THAT(md, HasSubstr("| optimiser | precision 0.1 | precision 0.01 | precision 0.001 | "
                            "precision 0.0001 |\n|---|---|---|---|---|\n"));
  EXPECT_THAT(md, HasSubstr("| ea | 32 [12, ∞] 1/2 | 32 [12, ∞] 1/2 | 32 [12, ∞] 1/2 | 32 [12, ∞] 1/2 |\n"));
  EXPECT_THAT(md, HasSubstr("| crs2 | — 0/1 | — 0/1 | — 0/1 | — 0/1 |\n"));
  EXPECT_THAT(md, HasSubstr("| evaluations | ea | crs2 |\n|---|---|---|\n"
                            "| 10 | 2.5 (2.25–2.75) | 1.75 (1.75–1.75) |\n"
                            "| 20 | 1.25 (1.125–1.375) | 1.75 (1.75–1.75) |\n"));
  EXPECT_THAT(md, HasSubstr("| **ea** | 0.50 | 1.00 |\n| **crs2** | 0.00 | 0.50 |\n"));
  EXPECT_THAT(md, HasSubstr("### Rank-sum test against ea\n"));
  EXPECT_THAT(md, HasSubstr("| crs2 | 1 vs 2 | 2 | 0.667 | exact | 1.75 |\n"));
}

TEST(StudyReport, WithoutTheReferenceItSaysSo) {
  StudyOptions options;
  options.reference = "isres";
  const std::string md = study_report_markdown(compute_study_statistics(tiny_study(), options));
  EXPECT_THAT(md, HasSubstr("No test: the study has no run of isres, or only its runs.\n"));
}

TEST(StudyReport, APipeInANameStaysInItsCell) {
  const std::string md =
      study_report_markdown(compute_study_statistics(std::vector<StudyRun>{run("a|b", 1, {{1, 2}})}));
  EXPECT_THAT(md, HasSubstr("| a\\|b | 1 [1, 1] 1/1 |"));
}

}  // namespace
}  // namespace fopid
