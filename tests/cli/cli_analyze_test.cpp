// `fopid_tune analyze`: the fields, the margins of docs/model.md §10's independent
// computation, the line probe at m d v / I, the offset point holding the line, and the analysis
// file through `plot` (Bode and Nyquist figures) and `report` (the stability section).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/figure_checks.hpp"
#include "support/reference_values.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;

TEST(CliAnalyze, PaperGainsLineProbeIsUnstableAtTheRateOfE8AndMarginsMatch) {
  TempDir dir;
  const auto r = run_cli("analyze --gains paper --scenario line,circle --out " + dir.file("a.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| line |"));
  const nlohmann::json j = nlohmann::json::parse(read_file(dir.file("a.json")));
  EXPECT_EQ(j["schema"], "fopid-tune/analysis/1");
  EXPECT_EQ(j["controller"]["type"], "paper");
  const nlohmann::json& line = j["probes"][0];
  EXPECT_EQ(line["scenario"], "line");
  EXPECT_EQ(line["horizon_s"], 3600.0);
  EXPECT_EQ(line["stable"], false);
  const double predicted = testing_support::kLineDriftRatePerS;
  EXPECT_TRUE(testing_support::near_reference(line["growth_rate_per_s"].get<double>(), predicted));
  EXPECT_NEAR(line["predicted_growth_rate_per_s"].get<double>(), predicted, 1e-12);
  EXPECT_TRUE(testing_support::near_reference(line["doubling_time_s"].get<double>(), std::log(2.0) / predicted));
  for (const char* domain : {"continuous", "discrete"}) {
    const nlohmann::json& m = j["margins"][domain];
    testing_support::expect_reference_margins(
        m["crossover_rad_s"].get<double>(), m["phase_margin_deg"].get<double>(), m["max_sensitivity"].get<double>(),
        std::string(domain) == "continuous" ? testing_support::kPaperGainsMargins.continuous
                                            : testing_support::kPaperGainsMargins.discrete,
        domain);
  }
  // The same bytes whatever the thread count (the command line aside).
  const auto again = run_cli("analyze --gains paper --scenario line,circle --threads 1 --out " + dir.file("b.json"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  nlohmann::json b = nlohmann::json::parse(read_file(dir.file("b.json")));
  b["command"] = j["command"];
  EXPECT_EQ(b.dump(), j.dump());
}

TEST(CliAnalyze, OffsetPointHoldsTheLineAndPlotAndReportTakeTheFile) {
  TempDir dir;
  const auto r = run_cli("analyze --gains 4,0.5,4,0.9,0.8 --controller offset_point --scenario line --probe-horizon 1000 "
                         "--out " + dir.file("op.json") + " --markdown " + dir.file("op.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir.file("op.json")));
  EXPECT_EQ(j["controller"], (nlohmann::json{{"type", "offset_point"}, {"lookahead_m", 0.2}}));
  EXPECT_EQ(j["probes"][0]["stable"], true);
  EXPECT_TRUE(j["probes"][0]["predicted_growth_rate_per_s"].is_null());
  EXPECT_LT(j["probes"][0]["growth_rate_per_s"].get<double>(), -1e-4);
  EXPECT_THAT(read_file(dir.file("op.md")), HasSubstr("offset-point controller"));

  const auto plot = run_cli("plot " + dir.file("op.json") + " --out " + dir.file("figs") + " --format png");
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  for (const char* name : {"bode_continuous", "bode_discrete", "nyquist_continuous", "nyquist_discrete"}) {
    const auto png = std::filesystem::path(dir.file("figs")) / (std::string(name) + ".png");
    EXPECT_TRUE(testing_support::is_png(read_file(png.string()))) << name;
  }

  // The report's stability section: the paper's law drifts at m d v / I, the offset point holds.
  ASSERT_EQ(run_cli("analyze --gains paper --scenario line --out " + dir.file("paper.json")).exit_code, 0);
  ASSERT_EQ(run_cli("--scenario line --budget 40 --quiet --out " + dir.file("t.json")).exit_code, 0);
  ASSERT_EQ(run_cli("plot " + dir.file("t.json") + " --out " + dir.file("report_figs/t") + " --format png").exit_code, 0);
  const auto report = run_cli("report " + dir.file("t.json") + " " + dir.file("paper.json") + " " + dir.file("op.json") +
                              " --figures " + dir.file("report_figs") + " --out " + dir.file("README.md"));
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string text = read_file(dir.file("README.md"));
  EXPECT_THAT(text, HasSubstr("## Stability: loop margins and long-horizon probes"));
  EXPECT_THAT(text, HasSubstr("**What the paper's controller cannot do.**"));
  EXPECT_THAT(text, HasSubstr("controller type `offset_point`"));
}

// The windows of a probe figure's data, "mid_time_s,envelope_m" per line after the header.
std::vector<std::pair<double, double>> windows_of(const std::string& csv) {
  std::vector<std::pair<double, double>> out;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    const std::size_t comma = line.find(',');
    out.push_back({std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1))});
  }
  return out;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST(CliAnalyze, PlotDrawsTheLoopAndProbeFiguresDirectly) {
  testing_support::TempDir dir;
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) FOPID_SKIP_FOR_MISSING("gnuplot (Debian: gnuplot-nox)");
  const auto r = run_cli("analyze --gains paper --scenario line,circle --probe-horizon 1000 --out " + dir.file("a.json") +
                         " --plot " + dir.file("figs"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("wrote 12 figures to " + dir.file("figs")));
  for (const char* name : {"bode_continuous", "bode_discrete", "nyquist_continuous", "nyquist_discrete"}) {
    EXPECT_TRUE(testing_support::is_figure(dir.file(std::string("figs/") + name + ".png"), 900, 650, {"#0072B2"}, 300))
        << name;
  }
  // Each probe figure: the lateral error (blue) and the windows the fit used (vermilion points).
  const nlohmann::json j = nlohmann::json::parse(read_file(dir.file("a.json")));
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& probe = j["probes"][i];
    const std::string id = probe["scenario"];
    EXPECT_TRUE(testing_support::is_figure(dir.file("figs/probe_" + id + ".png"), 900, 650, {"#0072B2", "#D55E00"}, 100))
        << id;
    // The windows drawn are the ones the analysis fitted: as many, and their Theil–Sen slope (the
    // median of the pairwise slopes of ln envelope, worked out here) is the analysis's σ.
    const auto windows = windows_of(read_file(dir.file("figs/data/probe_" + id + "_windows.csv")));
    ASSERT_EQ(windows.size(), probe["windows_fitted"].get<std::size_t>()) << id;
    std::vector<double> slopes;
    for (std::size_t a = 0; a < windows.size(); ++a) {
      for (std::size_t b = a + 1; b < windows.size(); ++b) {
        slopes.push_back((std::log(windows[b].second) - std::log(windows[a].second)) /
                         (windows[b].first - windows[a].first));
      }
    }
    EXPECT_NEAR(median_of(slopes), probe["growth_rate_per_s"].get<double>(), 1e-12) << id;
    EXPECT_EQ(windows.front().second, probe["first_envelope_m"].get<double>()) << id;
    EXPECT_EQ(windows.back().second, probe["last_envelope_m"].get<double>()) << id;
  }
  // The verdict is in the title: the paper's law drifts off the line at m d v / I.
  char sigma[32];
  std::snprintf(sigma, sizeof sigma, "%.3g", j["probes"][0]["growth_rate_per_s"].get<double>());
  const std::string svg = read_file(dir.file("figs/probe_line.svg"));
  EXPECT_THAT(svg, HasSubstr(std::string("unstable: σ = ") + sigma + " /s, doubling every"));
  EXPECT_THAT(read_file(dir.file("figs/probe_circle.svg")), HasSubstr("stable: σ = "));
  EXPECT_THAT(read_file(dir.file("figs/probe_circle.svg")), ::testing::Not(HasSubstr("unstable")));

  // plot of the analysis file draws the same figures from the same runs.
  const auto plot = run_cli("plot " + dir.file("a.json") + " --out " + dir.file("again"));
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_EQ(testing_support::names_in(dir.file("again")), testing_support::names_in(dir.file("figs")));
  for (const char* data : {"data/probe_line.csv", "data/probe_circle_windows.csv", "data/loop_discrete.csv"}) {
    EXPECT_EQ(read_file(dir.file(std::string("again/") + data)), read_file(dir.file(std::string("figs/") + data))) << data;
  }
  // --gnuplot without --plot is refused before the probes run.
  const auto lonely = run_cli("analyze --gains paper --scenario line --gnuplot gnuplot --out " + dir.file("b.json"));
  EXPECT_TRUE(testing_support::refused_in_one_line(lonely, "--gnuplot = gnuplot: only used with --plot"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("b.json")));
}

TEST(CliAnalyze, ATunedOffsetPointHoldsA1000sLine) {
  // Issue 11's bar: an offset-point tuning run's gains hold a 1000 s line, the lateral error
  // decaying (the paper's law grows it at m d v / I whatever the gains).
  TempDir dir;
  ASSERT_EQ(run_cli("--scenario all --controller offset_point --budget 100 --quiet --out " + dir.file("op.json")).exit_code, 0);
  const nlohmann::json tuned = nlohmann::json::parse(read_file(dir.file("op.json")));
  ASSERT_EQ(tuned["settings"]["controller"]["type"], "offset_point");
  for (const char* law : {"offset_point", "paper"}) {
    const auto r = run_cli("analyze --gains " + dir.file("op.json") + " --controller " + law +
                           " --scenario line --probe-horizon 1000 --out " + dir.file(std::string(law) + ".json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const nlohmann::json held = nlohmann::json::parse(read_file(dir.file("offset_point.json")))["probes"][0];
  EXPECT_EQ(held["stable"], true);
  EXPECT_LT(held["growth_rate_per_s"].get<double>(), -1e-4);
  const nlohmann::json drifted = nlohmann::json::parse(read_file(dir.file("paper.json")))["probes"][0];
  EXPECT_EQ(drifted["stable"], false);
}

}  // namespace
}  // namespace fopid
