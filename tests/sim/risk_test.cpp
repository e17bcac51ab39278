// Risk measures on known samples, the CVaR tail count's rounding, the quantile definition
// (NumPy's default), and the --risk parser.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Sorted: 1 1 2 3 3 4 5 5 6 9.
const std::vector<double> kCosts = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3};

TEST(Risk, MeanWorstAndCvarOnAKnownSample) {
  EXPECT_DOUBLE_EQ(mean_cost(kCosts), 3.9);
  EXPECT_EQ(worst_cost(kCosts), 9.0);
  EXPECT_EQ(cvar_cost(kCosts, 0.9), 9.0);              // worst ⌈1.0⌉ = 1
  EXPECT_EQ(cvar_cost(kCosts, 0.8), (9.0 + 6) / 2);    // worst 2
  EXPECT_EQ(cvar_cost(kCosts, 0.75), (9.0 + 6 + 5) / 3);  // ⌈2.5⌉ = 3
  EXPECT_EQ(cvar_cost(kCosts, 0.7), (9.0 + 6 + 5) / 3);   // (1 − 0.7)·10 is 3, not ⌈3.0000000000000004⌉ = 4
  EXPECT_EQ(cvar_cost(kCosts, 0.5), (9.0 + 6 + 5 + 5 + 4) / 5);
  EXPECT_EQ(cvar_cost(kCosts, 1e-9), 3.9);             // the whole sample: the mean
}

// The draws each measure averages (kCosts: 3 1 4 1 5 9 2 6 5 3 at indices 0 … 9), by hand.
TEST(Risk, WeighedDrawsAreTheDrawsEachMeasureAverages) {
  const RiskMeasure mean{RiskMeasure::Kind::mean, 0.0};
  const RiskMeasure worst{RiskMeasure::Kind::worst, 0.0};
  EXPECT_EQ(mean.weighed_draws(kCosts), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(worst.weighed_draws(kCosts), (std::vector<std::size_t>{5}));
  // CVaR_0.75: the worst 3, 9 (5), 6 (7) and one of the two 5s: the lower index, 4.
  EXPECT_EQ((RiskMeasure{RiskMeasure::Kind::cvar, 0.75}).weighed_draws(kCosts), (std::vector<std::size_t>{4, 5, 7}));
  EXPECT_EQ((RiskMeasure{RiskMeasure::Kind::cvar, 0.5}).weighed_draws(kCosts), (std::vector<std::size_t>{2, 4, 5, 7, 8}));
  // Ties at the worst: the first.
  EXPECT_EQ(worst.weighed_draws(std::vector<double>{2, 7, 7}), (std::vector<std::size_t>{1}));
  // Their mean is the measure.
  for (const RiskMeasure& m : {mean, worst, RiskMeasure{RiskMeasure::Kind::cvar, 0.75}}) {
    double sum = 0.0;
    const std::vector<std::size_t> draws = m.weighed_draws(kCosts);
    for (const std::size_t d : draws) sum += kCosts[d];
    EXPECT_DOUBLE_EQ(sum / static_cast<double>(draws.size()), m.of(kCosts)) << m.to_string();
  }
}

TEST(Risk, CvarTailCountRoundsUpAsADecimalWould) {
  EXPECT_EQ(cvar_tail_count(10, 0.9), 1u);
  EXPECT_EQ(cvar_tail_count(10, 0.7), 3u);
  EXPECT_EQ(cvar_tail_count(10, 0.3), 7u);
  EXPECT_EQ(cvar_tail_count(48, 0.9), 5u);   // ⌈4.8⌉, the 48 draws
  EXPECT_EQ(cvar_tail_count(16, 0.9), 2u);   // ⌈1.6⌉
  EXPECT_EQ(cvar_tail_count(1000, 0.9), 100u);
  EXPECT_EQ(cvar_tail_count(1000, 0.95), 50u);
  EXPECT_EQ(cvar_tail_count(1, 0.9), 1u);
  EXPECT_EQ(cvar_tail_count(7, 0.999999), 1u);
  EXPECT_EQ(cvar_tail_count(7, 1e-12), 7u);
  for (std::size_t m = 1; m <= 200; ++m) {
    for (int percent = 1; percent < 100; ++percent) {
      // Exact integer arithmetic: ⌈(100 − p) m / 100⌉.
      const std::size_t exact = ((100 - percent) * m + 99) / 100;
      ASSERT_EQ(cvar_tail_count(m, percent / 100.0), std::max<std::size_t>(exact, 1)) << m << " " << percent;
    }
  }
}

TEST(Risk, QuantilesInterpolateBetweenOrderStatistics) {
  // NumPy: np.percentile([3,1,4,1,5,9,2,6,5,3], [50, 90]) = [3.5, 6.3].
  EXPECT_DOUBLE_EQ(quantile_cost(kCosts, 0.5), 3.5);
  EXPECT_DOUBLE_EQ(quantile_cost(kCosts, 0.9), 6.3);
  EXPECT_EQ(quantile_cost(kCosts, 0.0), 1.0);
  EXPECT_EQ(quantile_cost(kCosts, 1.0), 9.0);
  const std::vector<double> ten = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(quantile_cost(ten, 0.9), 9.1);
  EXPECT_DOUBLE_EQ(quantile_cost(std::vector<double>{1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_EQ(quantile_cost(std::vector<double>{4.25}, 0.9), 4.25);
}

TEST(Risk, SummaryAndOrder) {
  const CostSummary s = summarize_costs(kCosts);
  EXPECT_DOUBLE_EQ(s.mean, 3.9);
  EXPECT_DOUBLE_EQ(s.p50, 3.5);
  EXPECT_DOUBLE_EQ(s.p90, 6.3);
  EXPECT_EQ(s.cvar90, 9.0);
  EXPECT_EQ(s.worst, 9.0);
  // Order statistics do not depend on the order of the draws, bit for bit.
  std::vector<double> shuffled = {0.1 + 0.2, 0.7, 1e-3, 0.3, 12.5, 3.25, 0.45};
  const CostSummary a = summarize_costs(shuffled);
  std::reverse(shuffled.begin(), shuffled.end());
  const CostSummary b = summarize_costs(shuffled);
  EXPECT_EQ(a.p50, b.p50);
  EXPECT_EQ(a.p90, b.p90);
  EXPECT_EQ(a.cvar90, b.cvar90);
  EXPECT_EQ(a.worst, b.worst);
  // mean <= CVaR_q <= worst, and CVaR grows with q.
  EXPECT_LE(a.mean, cvar_cost(shuffled, 0.5));
  EXPECT_LE(cvar_cost(shuffled, 0.5), cvar_cost(shuffled, 0.8));
  EXPECT_LE(cvar_cost(shuffled, 0.8), a.worst);
}

TEST(Risk, BrokenInvariantsAreLogicErrors) {
  EXPECT_THROW(mean_cost(std::vector<double>{}), std::logic_error);
  EXPECT_THROW(cvar_cost(std::vector<double>{1, std::numeric_limits<double>::quiet_NaN()}, 0.9), std::logic_error);
  EXPECT_THROW(worst_cost(std::vector<double>{1, std::numeric_limits<double>::infinity()}), std::logic_error);
  EXPECT_THROW(cvar_cost(kCosts, 1.0), std::logic_error);
  EXPECT_THROW(quantile_cost(kCosts, 1.5), std::logic_error);
  EXPECT_THROW(cvar_tail_count(0, 0.9), std::logic_error);
}

TEST(Risk, ParsedMeasuresApplyAndWriteBack) {
  EXPECT_EQ(parse_risk("mean", "--risk"), (RiskMeasure{RiskMeasure::Kind::mean, 0.0}));
  EXPECT_EQ(parse_risk("worst", "--risk"), (RiskMeasure{RiskMeasure::Kind::worst, 0.0}));
  const RiskMeasure cvar = parse_risk("cvar:0.8", "--risk");
  EXPECT_EQ(cvar, (RiskMeasure{RiskMeasure::Kind::cvar, 0.8}));
  EXPECT_EQ(cvar.of(kCosts), 7.5);
  EXPECT_DOUBLE_EQ(parse_risk("mean", "--risk").of(kCosts), 3.9);
  EXPECT_EQ(parse_risk("worst", "--risk").of(kCosts), 9.0);
  for (const char* text : {"mean", "worst", "cvar:0.9", "cvar:0.95", "cvar:0.123456789"}) {
    EXPECT_EQ(parse_risk(text, "--risk").to_string(), text);
  }
}

struct BadRisk {
  std::string text;
  std::string message;
};
void PrintTo(const BadRisk& p, std::ostream* os) { *os << p.text; }

class RiskText : public ::testing::TestWithParam<BadRisk> {};

TEST_P(RiskText, RefusedNamingTheValueAndTheRule) {
  EXPECT_THAT([] { parse_risk(GetParam().text, "--risk"); }, ThrowsMessage<InputError>(HasSubstr(GetParam().message)));
}

const char* const kBadRiskCases[][2] = {
    {"", "--risk = \"\": unknown risk measure (expected one of: mean, cvar:Q with Q in (0, 1), worst)"},
    {"median", "--risk = \"median\": unknown risk measure (expected one of: mean, cvar:Q with Q in (0, 1), worst)"},
    {"Mean", "--risk = \"Mean\": unknown risk measure (expected one of: mean, cvar:Q with Q in (0, 1), worst)"},
    {"mean:0.5", "--risk = \"mean:0.5\": unknown risk measure (expected one of: mean, cvar:Q with Q in (0, 1), worst)"},
    {"cvar", "--risk = \"cvar\": expected cvar:Q with Q in (0, 1), e.g. cvar:0.9"},
    {"cvar:", "--risk = \"cvar:\": expected cvar:Q with Q in (0, 1), e.g. cvar:0.9"},
    {"cvar0.9", "--risk = \"cvar0.9\": expected cvar:Q with Q in (0, 1), e.g. cvar:0.9"},
    {"cvar:x", "--risk = \"cvar:x\": Q = \"x\" must be a finite number in (0, 1)"},
    {"cvar:0.9:1", "--risk = \"cvar:0.9:1\": Q = \"0.9:1\" must be a finite number in (0, 1)"},
    {"cvar:nan", "--risk = \"cvar:nan\": Q = \"nan\" must be a finite number in (0, 1)"},
    {"cvar:1e999", "--risk = \"cvar:1e999\": Q = \"1e999\" must be a finite number in (0, 1)"},
    {"cvar:1", "--risk = \"cvar:1\": Q = 1 must be in (0, 1) (CVaR_Q is the mean of the worst ceil((1 - Q) M) of the M draw costs)"},
    {"cvar:0", "--risk = \"cvar:0\": Q = 0 must be in (0, 1)"},
    {"cvar:-0.1", "--risk = \"cvar:-0.1\": Q = -0.1 must be in (0, 1)"},
    {"cvar:1.5", "--risk = \"cvar:1.5\": Q = 1.5 must be in (0, 1)"},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, RiskText,
                         ::testing::ValuesIn(testing_support::rows<BadRisk>(kBadRiskCases)));

}  // namespace
}  // namespace fopid
