// The figures README.md and docs/ quote from results/ (marked as quoted_figures.hpp says) agree
// with what results/ holds; and the check itself catches a wrong figure.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "docs/guide_pages.hpp"
#include "docs/quoted_figures.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::check_quoted_figure;
using testing_support::quoted_figures;
using testing_support::read_file;
using testing_support::source_path;

TEST(QuotedFigures, EveryMarkedFigureOfTheDocsIsWhatResultsHolds) {
  std::map<std::string, nlohmann::json> results;
  std::size_t checked = 0;
  std::map<std::string, std::size_t> per_page;
  for (const std::string& page : testing_support::documentation_files()) {
    for (const auto& q : quoted_figures(page, read_file(source_path(page)))) {
      if (!results.contains(q.file)) results[q.file] = nlohmann::json::parse(read_file(source_path(q.file)));
      EXPECT_EQ(check_quoted_figure(q, results[q.file]), "");
      ++checked;
      ++per_page[page];
    }
  }
  // The figures a newcomer reads first, and the ones that once disagreed (issue 21, item 6).
  EXPECT_GE(per_page["README.md"], 10u);
  EXPECT_GE(per_page["docs/results.md"], 20u);
  EXPECT_GE(per_page["docs/model.md"], 1u);
  EXPECT_GE(per_page["docs/stability.md"], 10u);
  EXPECT_GE(checked, 100u);
}

const nlohmann::json kResult = nlohmann::json::parse(R"({
  "table1": {"optimal_cost": 12.324668047609949,
             "optimal": {"Kp": 20.0, "Ki": 5.0, "Kd": 9.506775053407093, "a": 0.0, "b": 0.6723525951398737}},
  "runs": [{"optimizer": "ea", "best_cost": 10.413188817060231}, {"optimizer": "crs2", "best_cost": 10.41317061130746}],
  "pareto": [1, 2, 3], "tiny": 6.129096690726635e-13, "negative": -0.000914})");

std::string check(const std::string& line) {
  const auto figures = quoted_figures("page.md", line);
  if (figures.size() != 1) return "found " + std::to_string(figures.size()) + " figures";
  return check_quoted_figure(figures[0], kResult);
}

TEST(QuotedFigures, AFigureAgreesAtItsPrintedPrecisionOnly) {
  EXPECT_EQ(check("costs **12.3247**<!-- = r.json /table1/optimal_cost --> here"), "");
  EXPECT_EQ(check("costs 12.32467<!-- = r.json /table1/optimal_cost -->"), "");
  EXPECT_EQ(check("costs 12<!-- = r.json /table1/optimal_cost -->"), "");
  EXPECT_THAT(check("costs 12.3246<!-- = r.json /table1/optimal_cost -->"),
              HasSubstr("page.md:1: 12.3246 quoted, r.json /table1/optimal_cost holds 12.324668047609949"));
  EXPECT_EQ(check("costs 12.32<!-- = r.json /table1/optimal_cost -->"), "");  // 12.3247 to two decimals
  EXPECT_THAT(check("costs 12.33<!-- = r.json /table1/optimal_cost -->"), HasSubstr("12.33 quoted"));
  EXPECT_EQ(check("a tiny order, 6.1291e-13<!-- = r.json /tiny -->"), "");
  EXPECT_THAT(check("a tiny order, 6.1292e-13<!-- = r.json /tiny -->"), HasSubstr("quoted"));
  EXPECT_EQ(check("σ = −0.000914<!-- = r.json /negative --> /s"), "");
  EXPECT_THAT(check("σ = 0.000914<!-- = r.json /negative --> /s"), HasSubstr("quoted"));
}

TEST(QuotedFigures, TuplesSelectorsAndSizes) {
  EXPECT_EQ(check("`(20, 5, 9.50678, 0, 0.672353)`<!-- = r.json /table1/optimal -->"), "");
  // The stale Kd of issue 21 is caught.
  EXPECT_THAT(check("`(20, 5, 9.50682, 0, 0.67235)`<!-- = r.json /table1/optimal -->"), HasSubstr("9.50682 quoted"));
  EXPECT_EQ(check("the EA's 10.4131888<!-- = r.json /runs/[optimizer=ea]/best_cost -->"), "");
  EXPECT_THAT(check("the EA's 10.4131664<!-- = r.json /runs/[optimizer=ea]/best_cost -->"), HasSubstr("quoted"));
  EXPECT_EQ(check("CRS2's 10.4131706<!-- = r.json /runs/1/best_cost -->"), "");
  EXPECT_EQ(check("10.4131706<!-- = r.json /runs/[optimizer=crs2,best_cost=10.41317061130746]/best_cost -->"), "");
  EXPECT_THAT(check("10.4131706<!-- = r.json /runs/[optimizer=ea,best_cost=10.41317061130746]/best_cost -->"),
              HasSubstr("no element with optimizer=ea,best_cost=10.41317061130746"));
  EXPECT_EQ(check("3<!-- = r.json /pareto/[size] --> points"), "");
  EXPECT_EQ(check("ends at 3<!-- = r.json /pareto/[last] -->"), "");
  EXPECT_THAT(check("ends at 2<!-- = r.json /pareto/[last] -->"), HasSubstr("2 quoted"));
  EXPECT_THAT(check("4<!-- = r.json /pareto/[size] --> points"), HasSubstr("4 quoted"));
}

TEST(QuotedFigures, ABrokenMarkerIsAnError) {
  EXPECT_THAT(check("12.3<!-- = r.json /table1/nowhere -->"), HasSubstr("no \"nowhere\" at /table1"));
  EXPECT_THAT(check("12.3<!-- = r.json /runs/[optimizer=pso]/best_cost -->"), HasSubstr("no element with optimizer=pso"));
  EXPECT_THAT(check("no number here<!-- = r.json /table1/optimal_cost -->"), HasSubstr("no number or tuple"));
  EXPECT_THAT(check("(1, 2)<!-- = r.json /table1/optimal -->"), HasSubstr("quoted, r.json /table1/optimal is"));
  EXPECT_EQ(quoted_figures("p.md", "a <!-- comment --> b").size(), 0u);
  // In a code span the syntax is an example.
  EXPECT_EQ(quoted_figures("p.md", "marked `12.3<!-- = r.json /table1/optimal_cost -->` so").size(), 0u);
}

}  // namespace
}  // namespace fopid
