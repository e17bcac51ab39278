// `fopid_tune analyze`: the fields, the margins of docs/model.md §10's independent
// computation, the line probe at m d v / I, the offset point holding the line, and the analysis
// file through `plot` (Bode and Nyquist figures) and `report` (the stability section).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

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
