// The Markdown report (report.hpp, `fopid_tune report`): its numbers come from the result
// files, its image links point at the figures, a missing figure is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/report.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/support/errors.hpp"
#include "support/output_fixtures.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::source_path;
using testing_support::TempDir;

std::string g6(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// Empty stand-ins for the figures of `result` in `dir` (the report only links them).
void fake_figures(const ResultFile& result, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const std::string& name : figure_names(result)) testing_support::write_file((dir / (name + ".png")).string(), "");
}

nlohmann::json committed(const std::string& name) { return testing_support::committed_result(name); }

// The report of result JSONs, each saved as `dir/<name>.json`, with empty figures.
std::string report_of(const TempDir& dir, const std::vector<std::pair<std::string, nlohmann::json>>& results,
                      const std::string& command = "") {
  std::vector<ReportInput> inputs;
  for (const auto& [name, j] : results) {
    const std::string path = dir.file(name + ".json");
    testing_support::write_file(path, j.dump());
    inputs.push_back({path, read_result_file(path)});
    fake_figures(inputs.back().result, dir.path() / "figures" / name);
  }
  ReportOptions options;
  options.figures_dir = dir.file("figures");
  options.out_file = dir.file("README.md");
  options.command = command;
  return results_report(inputs, options);
}

TEST(Report, TableOneAndFindingsComeFromTheResultFile) {
  TempDir dir;
  const nlohmann::json j = committed("table1");
  const std::string report = report_of(dir, {{"table1", j}});

  for (const auto& run : j["runs"]) {
    const auto& g = run["best_gains"];
    const std::string row = "| Optimal value (" + run["optimizer"].get<std::string>() + ") | " +
                            g6(g["Kp"].get<double>()) + " | " + g6(g["Ki"].get<double>()) + " | " +
                            g6(g["Kd"].get<double>()) + " | " + g6(g["a"].get<double>()) + " | " +
                            g6(g["b"].get<double>()) + " | ";
    EXPECT_THAT(report, HasSubstr(row));
  }
  EXPECT_THAT(report, HasSubstr("**" + g6(j["table1"]["optimal_cost"].get<double>()) + "**"));
  EXPECT_THAT(report, HasSubstr("| Paper's optimum | 5.7632 | 0.005596 | 3.296 | 0.893 | 0.394 | " +
                                g6(j["paper"]["cost"].get<double>()) + " |"));
  EXPECT_THAT(report, HasSubstr("| Initial value | 1 | 1 | 1 | 0.7 | 0.1 | " +
                                g6(j["table1"]["initial_cost"].get<double>()) + " (diverges) |"));
  // Per-scenario costs of the paper's gains as the tune run recorded them.
  for (const auto& [id, metrics] : j["paper"]["scenarios"].items()) {
    EXPECT_THAT(report, HasSubstr("| " + id + " | " + g6(metrics["cost"].get<double>()) + " | ")) << id;
  }
  EXPECT_THAT(report, HasSubstr("Kp = 20 (upper bound 20)"));
  EXPECT_THAT(report, HasSubstr("![circle: path](figures/table1/circle_path.png)"));
  EXPECT_THAT(report, HasSubstr("convergence_parameters_esch.png"));
  EXPECT_THAT(report, HasSubstr("position bound not met"));
}

TEST(Report, WithTheTorqueLimitTheOptimumIsInsideTheBox) {
  TempDir dir;
  const std::string report = report_of(dir, {{"table1_tau_max_0.5", committed("table1_tau_max_0.5")}});
  EXPECT_THAT(report, HasSubstr("with a torque limit of 0.5 N·m per wheel"));
  EXPECT_THAT(report, Not(HasSubstr("On an edge of the box")));
  EXPECT_THAT(report, Not(HasSubstr("pushes the optimum to the box")));  // no unlimited result given
}

TEST(Report, AMissingFigureIsAnInputErrorNamingThePlotCommand) {
  TempDir dir;
  const std::string path = source_path("results/table1.json");
  ReportOptions options;
  options.figures_dir = dir.file("figures");
  options.out_file = dir.file("README.md");
  EXPECT_THAT([&] { results_report({{path, read_result_file(path)}}, options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("fopid_tune plot")));
  options.settle_time_s = -1;
  EXPECT_THAT([&] { results_report({{path, read_result_file(path)}}, options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("ReportOptions::settle_time_s = -1: must be >= 0")));
}

TEST(ReportWording, GainsThatPassEveryCheckAreTheGainsToDeploy) {
  TempDir dir;
  const std::string report =
      report_of(dir, {{"deployable", committed("deployable")}, {"table1", committed("table1")}});
  EXPECT_THAT(report, HasSubstr("# Results: gains to deploy, and the paper's Table 1 and figures reproduced"));
  EXPECT_THAT(report, HasSubstr("\n## Gains to deploy: every deployability check passed (tuned for an uncertainty "
                                "set, cvar:0.9 over 16 draws, with a torque limit of 0.5 N·m per wheel)\n"));
  EXPECT_THAT(report, Not(HasSubstr("Robust Table 1")));  // the offset point tuned robustly is no Table 1
  EXPECT_THAT(report, HasSubstr("\n## Table 1 without a torque limit\n"));
  EXPECT_THAT(report, HasSubstr("**Deployability of the optimum (ea): DEPLOYABLE, every one of 20 checks passes.**"));
}

// `report --settle S` on the command line: the steady errors of each scenario are the largest |e|
// per channel from t = S on, of the paper's gains and of the tuned ones, as the library's traces
// give them.
TEST(Report, SettleSetsTheTimeFromWhichTheSteadyErrorsAreTaken) {
  TempDir dir;
  const std::string result = source_path("results/table1.json");
  const ResultFile r = read_result_file(result);
  fake_figures(r, dir.path() / "figures" / "table1");
  const auto report = run_cli("report " + result + " --settle 45 --figures " + dir.file("figures") + " --out " +
                              dir.file("README.md"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string text = read_file(dir.file("README.md"));
  EXPECT_THAT(text, HasSubstr("largest e_x, e_y, e_θ after t = 45 s"));
  const auto steady = [](const SimResult& sim) {
    std::array<double, 3> largest{};
    for (const TraceRow& row : sim.trace) {
      if (row.t < 45) continue;
      largest[0] = std::max(largest[0], std::abs(row.e_x));
      largest[1] = std::max(largest[1], std::abs(row.e_y));
      largest[2] = std::max(largest[2], std::abs(row.e_theta));
    }
    char cell[96];
    std::snprintf(cell, sizeof cell, "%.4f, %.4f, %.4f", largest[0], largest[1], largest[2]);
    return std::string(cell);
  };
  SimOptions options = r.options;
  options.record_trace = true;
  for (const Scenario& s : r.scenarios) {
    const CompiledScenario compiled(s);
    const std::string cells = " | " + steady(simulate(compiled, r.paper, options)) + " | " +
                              steady(simulate(compiled, r.optimal, options)) + " |";
    EXPECT_THAT(text, HasSubstr(cells)) << s.id;
  }
}

TEST(ReportWording, SaysWhatMadeItNotAProjectScriptAndNamesTheFiguresColours) {
  TempDir dir;
  const std::string report = report_of(dir, {{"table1", committed("table1")}}, "fopid_tune report t.json");
  EXPECT_THAT(report, HasSubstr("This file is generated by `fopid_tune report t.json`; do not edit it."));
  EXPECT_THAT(report, Not(HasSubstr("scripts/")));
  EXPECT_THAT(report, HasSubstr(std::string("Tuned gains (") + kGainsColourName + ") beside the paper's gains (" +
                                kPaperColourName + ")"));
  EXPECT_EQ(std::string(kPaperColourName), "orange");
  EXPECT_THAT(report, Not(HasSubstr("(red)")));
  EXPECT_THAT(report, HasSubstr("# Results: the paper's Table 1 and figures, reproduced"));
  EXPECT_THAT(report, HasSubstr("## Table 1 without a torque limit"));
  EXPECT_THAT(report, HasSubstr(": 5 scenarios (circle, s_shape, lemniscate, line, line_disturbed)"));
  EXPECT_THAT(report, HasSubstr("its Fig. 6 (the optimiser's record: Fig. 6a, b the parameters, Fig. 6c the objective"));
  EXPECT_THAT(report, HasSubstr("| Initial value | 1 | 1 | 1 | 0.7 | 0.1 | 6770.72 (diverges) |"));
}

TEST(ReportWording, TheEdgesCountedInTheComparisonAreThoseOfTheFindings) {
  TempDir dir;
  const std::string report =
      report_of(dir, {{"table1", committed("table1")}, {"table1_tau_max_0.5", committed("table1_tau_max_0.5")}});
  // With the torque limit no parameter is on an edge, and Kd lies within 1 % of one.
  EXPECT_THAT(report, HasSubstr("Within 1 % of an edge: Kd = 9.92924 (upper bound 10). Inside: Kp = 2.62825"));
  EXPECT_THAT(report, HasSubstr("moves the optimum inwards (0 parameters on an edge, 1 within 1 % of one)."));
  // Without it Kp, Ki and a are on their bounds.
  EXPECT_THAT(report, HasSubstr("On an edge of the box: Kp = 20 (upper bound 20), Ki = 5 (upper bound 5), a = "));
  EXPECT_THAT(report, HasSubstr("runs into the edges of the box (3 parameters on an edge, of five; see the findings)"));
  // One anchor per section.
  EXPECT_THAT(report, HasSubstr("<a id=\"table1\"></a>"));
  EXPECT_THAT(report, HasSubstr("<a id=\"table1_tau_max_0.5\"></a>"));
  EXPECT_THAT(report, HasSubstr("](#table1_tau_max_0.5)"));
}

// The committed result with its optimum moved to `optimal` (the paper's box: Kp ≤ 20, Ki ≤ 5,
// Kd ≤ 10, a, b ≤ 1, every lower bound 0).
nlohmann::json with_optimum(const nlohmann::json& optimal) {
  nlohmann::json j = committed("table1");
  j["table1"]["optimal"] = optimal;
  return j;
}

// "Within 1 %" is a distance to the nearer bound of at most 1 % of the parameter's range, on
// either side: Ki 0.04 below its upper bound 5 (0.8 % of 5), Kd exactly 1 % of 10 above its
// lower bound 0; Kp on its bound is "on an edge", not near one.
TEST(ReportWording, AnOptimumWithin1PercentOfAnEdgeIsSaidToBeAndCounted) {
  TempDir dir;
  const std::string report =
      report_of(dir, {{"near", with_optimum({{"Kp", 20.0}, {"Ki", 4.96}, {"Kd", 0.1}, {"a", 0.5}, {"b", 0.5}})}});
  EXPECT_THAT(report, HasSubstr("*Where the optimum lies.* On an edge of the box: Kp = 20 (upper bound 20). "
                                "Within 1 % of an edge: Ki = 4.96 (upper bound 5), Kd = 0.1 (lower bound 0). "
                                "Inside: a = 0.5, b = 0.5.\n"));
  EXPECT_THAT(report, HasSubstr("runs into the edges of the box (1 parameter on an edge, 2 within 1 % of one, of "
                                "five; see the findings)"));
}

// Just beyond 1 % of the range (Kd 0.1001 above 0, Ki 0.051 below 5) is inside, and nothing is on an
// edge: no edge sentence, no count.
TEST(ReportWording, AnOptimumBeyond1PercentOfEveryEdgeIsInside) {
  TempDir dir;
  const std::string report = report_of(
      dir, {{"inside", with_optimum({{"Kp", 10.0}, {"Ki", 4.949}, {"Kd", 0.1001}, {"a", 0.5}, {"b", 0.5}})}});
  EXPECT_THAT(report, HasSubstr("*Where the optimum lies.* Every parameter inside the box: Kp = 10, Ki = 4.949, "
                                "Kd = 0.1001, a = 0.5, b = 0.5.\n"));
  EXPECT_THAT(report, Not(HasSubstr("Within 1 %")));
  EXPECT_THAT(report, Not(HasSubstr("within 1 % of one")));
  EXPECT_THAT(report, Not(HasSubstr("runs into the edges of the box")));
}

TEST(ReportWording, OneScenarioIsSingularAndAScenarioNotThePapersIsNotCalledItsReproduction) {
  TempDir dir;
  nlohmann::json j = committed("table1");
  j["scenarios"] = {"circle", "lemniscate"};
  j["scenario_definitions"]["circle"]["horizon_s"] = 30.0;
  const std::string report = report_of(dir, {{"custom", j}});
  EXPECT_THAT(report, HasSubstr("# Tuning results: gains, costs and figures"));
  EXPECT_THAT(report, Not(HasSubstr("reproduced")));
  EXPECT_THAT(report, HasSubstr("## Tuned gains without a torque limit"));
  EXPECT_THAT(report, Not(HasSubstr("Table 1 without")));
  EXPECT_THAT(report, Not(HasSubstr("What the paper's figures show")));
  // The lemniscate is still the paper's: its claim is checked.
  EXPECT_THAT(report, HasSubstr("The paper's lemniscate claim"));

  nlohmann::json one = committed("table1");
  one["scenarios"] = {"line"};
  EXPECT_THAT(report_of(dir, {{"one", one}}), HasSubstr(": 1 scenario (line), cost IAE"));
}

// Only the paper's law on the nominal robot with one objective makes the paper's Table 1 again: a
// robust, an offset-point or a multi-objective job answers another question, and is headed so.
TEST(ReportWording, RobustOffsetPointAndParetoResultsAreNotCalledThePapersReproduction) {
  TempDir dir;
  const std::string others = report_of(dir, {{"table1_robust", committed("table1_robust")},
                                             {"offset_point", committed("offset_point")},
                                             {"pareto", committed("pareto")}});
  EXPECT_THAT(others, HasSubstr("# Tuning results: gains, costs and figures\n"));
  EXPECT_THAT(others, Not(HasSubstr("reproduced")));
  EXPECT_THAT(others, Not(HasSubstr("## Table 1")));
  EXPECT_THAT(others, Not(HasSubstr("Robust Table 1")));
  EXPECT_THAT(others, HasSubstr("## Robust tuning: for the robot as it will be (an uncertainty set, cvar:0.9 over 16 draws)"));
  EXPECT_THAT(others, HasSubstr("## The offset-point controller: tuned gains without a torque limit\n"));
  EXPECT_THAT(others, HasSubstr("## The tracking–effort Pareto front without a torque limit\n"));
  EXPECT_THAT(others, Not(HasSubstr("What the paper's figures show")));
  // The robust result's figures are of its nominal robot: the draws' limit is named beside.
  EXPECT_THAT(others, HasSubstr("### Figures of the nominal robot, no torque limit (the robust tuning's draws: τmax "
                                "0.5 N·m)"));

  const std::string mixed = report_of(dir, {{"table1", committed("table1")}, {"offset_point", committed("offset_point")}});
  EXPECT_THAT(mixed, HasSubstr("# Results: the paper's Table 1 and figures reproduced, and tunings beyond it\n"));
  EXPECT_THAT(mixed, HasSubstr("## Table 1 without a torque limit\n"));
  EXPECT_THAT(mixed, HasSubstr("## The offset-point controller: tuned gains without a torque limit\n"));
  EXPECT_THAT(mixed, HasSubstr("What the paper's figures show"));
}

TEST(Report, WithoutAFiguresFolderTheReportHasNoFigures) {
  TempDir dir;
  std::vector<ReportInput> inputs;
  for (const char* name : {"table1", "table1_robust", "pareto"}) {
    const std::string path = source_path(std::string("results/") + name + ".json");
    inputs.push_back({path, read_result_file(path)});
  }
  ReportOptions options;
  options.out_file = dir.file("README.md");
  ASSERT_TRUE(options.figures_dir.empty());  // the default
  const std::string report = results_report(inputs, options);
  EXPECT_THAT(report, Not(HasSubstr("![")));
  EXPECT_THAT(report, Not(HasSubstr("### Figures")));
  EXPECT_THAT(report, HasSubstr("Figures are not included (STEM below is a file's name without `.json`): draw them with "
                                "`fopid_tune plot FILE --out DIR/STEM` and give `--figures DIR`."));
  // The tables are all there.
  EXPECT_THAT(report, HasSubstr("| Optimal value (ea) | 20 | 5 | 9.50678 |"));
  EXPECT_THAT(report, HasSubstr("| gain set | Kp, Ki, Kd, a, b | mean | p50 | p90 | CVaR90 | worst | diverged |"));
  EXPECT_THAT(report, HasSubstr("Other gains on the same problem, against the front"));
}

TEST(Report, TheTorqueFiguresAreLinkedBesidePathsAndErrors) {
  TempDir dir;
  const std::string report = report_of(dir, {{"table1", committed("table1")}});
  EXPECT_THAT(report, HasSubstr("| path of the robot | posture errors | wheel torques |"));
  EXPECT_THAT(report, HasSubstr("| ![circle: path](figures/table1/circle_path.png) | ![circle: errors]("
                                "figures/table1/circle_errors.png) | ![circle: torques](figures/table1/circle_torques.png) |"));
}

TEST(ReportWording, AnInterruptedJobIsMarkedInTheHeadingTheTextAndTheTable) {
  TempDir dir;
  const std::string report = report_of(dir, {{"all", testing_support::interrupted_table1()}});
  EXPECT_THAT(report, HasSubstr("## Table 1 without a torque limit (interrupted)"));
  EXPECT_THAT(report, HasSubstr("](#all) — `" + dir.file("all.json") + "` (interrupted)"));
  EXPECT_THAT(report, HasSubstr("budget 4000 evaluations per optimiser, seed 1.\n\n**Interrupted: crs2 stopped after "
                                "1421 of 4000 evaluations; isres and esch did not run.** The rows of the runs it "
                                "stopped are the best points found before the stop"));
  EXPECT_THAT(report, HasSubstr("| Best so far (crs2), interrupted after 1421 of 4000 evaluations |"));
  EXPECT_THAT(report, Not(HasSubstr("convergence_parameters_isres")));
}

TEST(ReportInputs, TheSameFileTwiceOrTwoFilesOfOneNameAreRefused) {
  TempDir dir;
  const std::string path = source_path("results/table1.json");
  std::filesystem::create_directories(dir.file("copy"));
  std::filesystem::copy_file(path, dir.file("copy/table1.json"));
  const ResultFile r = read_result_file(path);
  ReportOptions options;
  options.figures_dir = dir.file("figures");
  options.out_file = dir.file("README.md");
  EXPECT_THAT([&] { results_report({{path, r}, {path, r}}, options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("report: " + path + " is given twice")));
  EXPECT_THAT([&] { results_report({{path, r}, {dir.file("copy/table1.json"), r}}, options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("have the same name, so their figures would share one "
                                                             "folder (table1/ under ReportOptions::figures_dir): rename one")));
  const auto cli = run_cli("report " + path + " " + path + " --figures " + dir.file("figures") + " --out " +
                           dir.file("x.md"));
  EXPECT_EQ(cli.exit_code, 2);
  EXPECT_THAT(cli.err, HasSubstr("is given twice"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.md")));
}

TEST(CliReport, WritesTheReportWithLinksRelativeToIt) {
  TempDir dir;
  const std::string path = source_path("results/table1.json");
  fake_figures(read_result_file(path), dir.path() / "figs" / "table1");
  const auto r = run_cli("report " + path + " --figures " + dir.file("figs") + " --out " + dir.file("doc/report.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string report = read_file(dir.file("doc/report.md"));
  EXPECT_THAT(report, HasSubstr("](../figs/table1/circle_errors.png)"));
  EXPECT_THAT(report, HasSubstr("This file is generated by `" + std::string(FOPID_TUNE_BINARY) + " report " + path));
  const auto missing = run_cli("report " + path + " --figures " + dir.file("none") + " --out " + dir.file("x.md"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.md")));
}

}  // namespace
}  // namespace fopid
