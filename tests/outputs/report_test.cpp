// The Markdown report (report.hpp, `fopid_tune report`): its numbers come from the result
// files, its image links point at the figures, a missing figure is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/report.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"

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

TEST(Report, TableOneAndFindingsComeFromTheResultFile) {
  TempDir dir;
  const std::string path = source_path("results/table1.json");
  const ResultFile result = read_result_file(path);
  fake_figures(result, dir.path() / "figures" / "table1");
  ReportOptions options;
  options.figures_dir = dir.file("figures");
  options.out_file = dir.file("README.md");
  const std::string report = results_report({{path, result}}, options);

  const auto j = nlohmann::json::parse(read_file(path));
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
  const std::string path = source_path("results/table1_tau_max_0.5.json");
  const ResultFile result = read_result_file(path);
  fake_figures(result, dir.path() / "figures" / "table1_tau_max_0.5");
  ReportOptions options;
  options.figures_dir = dir.file("figures");
  options.out_file = dir.file("README.md");
  const std::string report = results_report({{path, result}}, options);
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

TEST(CliReport, WritesTheReportWithLinksRelativeToIt) {
  TempDir dir;
  const std::string path = source_path("results/table1.json");
  fake_figures(read_result_file(path), dir.path() / "figs" / "table1");
  const auto r = run_cli("report " + path + " --figures " + dir.file("figs") + " --out " + dir.file("doc/report.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string report = read_file(dir.file("doc/report.md"));
  EXPECT_THAT(report, HasSubstr("](../figs/table1/circle_errors.png)"));
  const auto missing = run_cli("report " + path + " --figures " + dir.file("none") + " --out " + dir.file("x.md"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.md")));
}

}  // namespace
}  // namespace fopid
