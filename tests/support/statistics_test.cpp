// Quantiles (R type 7) and the Wilcoxon rank-sum / Mann-Whitney test against published R results
// and a brute-force count (statistics.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "fopid/support/statistics.hpp"

namespace fopid {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Quantile, Type7OnKnownSamples) {
  // R: quantile(1:4) gives 1.75, 2.5, 3.25; quantile(c(1, 2, 3, 10), 0.9) gives 7.9.
  const std::vector<double> four = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(quantile_type7(four, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile_type7(four, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile_type7(four, 0.75), 3.25);
  EXPECT_EQ(quantile_type7(four, 0.0), 1.0);
  EXPECT_EQ(quantile_type7(four, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile_type7(std::vector<double>{1, 2, 3, 10}, 0.9), 7.9);
  // Odd n: the quartiles of 1..5 are sample points (h = 1, 2, 3).
  const Quartiles q = quartiles({5, 3, 1, 4, 2});
  EXPECT_EQ(q.q1, 2.0);
  EXPECT_EQ(q.median, 3.0);
  EXPECT_EQ(q.q3, 4.0);
  const Quartiles one = quartiles({7.5});
  EXPECT_EQ(one.q1, 7.5);
  EXPECT_EQ(one.q3, 7.5);
}

TEST(Quantile, InfinityIsNeverAndInterpolatesToInfinity) {
  const std::vector<double> values = {1, 2, kInf};
  EXPECT_EQ(quantile_type7(values, 0.5), 2.0);
  EXPECT_EQ(quantile_type7(values, 0.975), kInf);  // h = 1.95: between 2 and +infinity
  EXPECT_EQ(quantile_type7(std::vector<double>{kInf, kInf}, 0.5), kInf);
  EXPECT_EQ(quantile_type7(std::vector<double>{3, kInf}, 0.0), 3.0);
}

TEST(Quantile, RefusesWhatHasNoQuantile) {
  EXPECT_THROW(quantile_type7(std::vector<double>{}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile_type7(std::vector<double>{2, 1}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile_type7(std::vector<double>{1, std::nan("")}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile_type7(std::vector<double>{-kInf, 1}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile_type7(std::vector<double>{1, 2}, 1.5), std::invalid_argument);
  EXPECT_THROW(quantile_type7(std::vector<double>{1, 2}, std::nan("")), std::invalid_argument);
}

// R's ?wilcox.test example (Hollander & Wolfe 1973, p. 69: permeability constants at term (x)
// and at 12-26 weeks (y)): wilcox.test(x, y, alternative = "greater") gives "Wilcoxon rank sum
// exact test, W = 35, p-value = 0.1272". P(W >= 35) = 382 / C(15, 5) = 382 / 3003 is the one
// count that rounds to 0.1272; the two-sided p-value is twice it.
TEST(RankSum, ExactMatchesHollanderWolfe) {
  const std::vector<double> x = {0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
  const std::vector<double> y = {1.15, 0.88, 0.90, 0.74, 1.21};
  const RankSumTest t = rank_sum_test(x, y);
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.u, 35.0);
  EXPECT_NEAR(t.p_value, 2 * 0.1272, 1e-4);
  EXPECT_NEAR(t.p_value, 764.0 / 3003.0, 1e-14);
  // The other way round: U' = nx ny - U, the same two-sided p-value.
  const RankSumTest swapped = rank_sum_test(y, x);
  EXPECT_EQ(swapped.u, 15.0);
  EXPECT_NEAR(swapped.p_value, t.p_value, 1e-14);
}

TEST(RankSum, ExactCompleteSeparationByHand) {
  // 3 values all below 4 others: U = 0; only 1 of the C(7, 3) = 35 rank sets is as extreme on
  // each side, so p = 2/35.
  const RankSumTest t =
      rank_sum_test(std::vector<double>{1.1, 2.2, 3.3}, std::vector<double>{4.4, 5.5, 6.6, 7.7});
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.u, 0.0);
  EXPECT_NEAR(t.p_value, 2.0 / 35.0, 1e-15);
  // One value each: U is 0 or 1 with probability 1/2 each, p = min(1, 2 * 1/2) = 1.
  EXPECT_EQ(rank_sum_test(std::vector<double>{1}, std::vector<double>{2}).p_value, 1.0);
}

// Every C(m + n, m) rank set counted directly (bit masks), against the subset-sum count.
TEST(RankSum, ExactEqualsABruteForceCount) {
  const std::vector<double> x = {3.1, 9.4, 0.7, 5.5, 8.8};
  const std::vector<double> y = {1.2, 4.4, 2.9, 6.1, 7.3, 0.2};
  const RankSumTest t = rank_sum_test(x, y);
  ASSERT_TRUE(t.exact);
  // Ranks in the pooled sample: 0.2 1, 0.7 2, 1.2 3, 2.9 4, 3.1 5, 4.4 6, 5.5 7, 6.1 8, 7.3 9,
  // 8.8 10, 9.4 11; x has 2 + 5 + 7 + 10 + 11 = 35, U = 35 - 15 = 20.
  EXPECT_EQ(t.u, 20.0);
  int at_most = 0;
  int at_least = 0;
  int all = 0;
  for (unsigned mask = 0; mask < (1u << 11); ++mask) {
    if (__builtin_popcount(mask) != 5) continue;
    int rank_sum = 0;
    for (int r = 0; r < 11; ++r) {
      if ((mask >> r) & 1u) rank_sum += r + 1;
    }
    const int u = rank_sum - 15;
    ++all;
    at_most += u <= 20 ? 1 : 0;
    at_least += u >= 20 ? 1 : 0;
  }
  ASSERT_EQ(all, 462);
  const double expected = std::min(1.0, 2.0 * std::min(at_most, at_least) / all);
  EXPECT_NEAR(t.p_value, expected, 1e-15);
}

// Published R output with ties: the normal approximation with the tie and continuity
// corrections ("Wilcoxon rank sum test with continuity correction").
TEST(RankSum, NormalWithTiesMatchesPublishedROutput) {
  // endmemo.com/r/wilcoxon.php: W = 51.5, p-value = 0.5966.
  const std::vector<double> x = {1, 5, 9, 24, 56, 21, 3, 7, 21, 4};
  const std::vector<double> y = {12, 15, 5, 9, 9, 14, 56, 22, 3, 7, 32, 5};
  const RankSumTest a = rank_sum_test(x, y);
  EXPECT_FALSE(a.exact);
  EXPECT_EQ(a.u, 51.5);
  EXPECT_NEAR(a.p_value, 0.5966, 5e-5);
  // The same page, y = c(1233, 4356, 987, 39999, 1111, 200000): W = 0, p-value = 0.001364
  // (the only tie, 21 twice, lies within x).
  const RankSumTest b = rank_sum_test(x, std::vector<double>{1233, 4356, 987, 39999, 1111, 200000});
  EXPECT_FALSE(b.exact);
  EXPECT_EQ(b.u, 0.0);
  EXPECT_NEAR(b.p_value, 0.001364, 5e-7);
  // R's sleep data, wilcox.test(extra ~ group, data = sleep): W = 25.5, p-value = 0.06933.
  const std::vector<double> drug1 = {0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
  const std::vector<double> drug2 = {1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};
  const RankSumTest c = rank_sum_test(drug1, drug2);
  EXPECT_EQ(c.u, 25.5);
  EXPECT_NEAR(c.p_value, 0.06933, 5e-6);
  // R-help, 2 October 2013 ("Interpreting the result of a Wilcoxon (Mann-Whitney U) test"),
  // many ties: W = 145, two-sided p-value = 0.08969.
  const std::vector<double> a28 = {1, 1, 1, 1, 1, 1, 1, 1, 3, 1, 1, 1, 2, 1,
                                   5, 1, 1, 1, 3, 1, 1, 1, 1, 1, 1, 3, 1, 1};
  const std::vector<double> b14 = {1, 2, 1, 1, 2, 3, 2, 2, 1, 2, 1, 1, 1, 2};
  const RankSumTest d = rank_sum_test(a28, b14);
  EXPECT_EQ(d.u, 145.0);
  EXPECT_NEAR(d.p_value, 0.08969, 5e-6);
}

TEST(RankSum, LargeSamplesWithoutTiesUseTheNormalApproximation) {
  // 50 against 50, completely separated: U = 0, sigma^2 = 50 * 50 / 12 * 101 (no ties),
  // z = (0 - 1250 + 0.5) / sigma.
  std::vector<double> low;
  std::vector<double> high;
  for (int i = 0; i < 50; ++i) {
    low.push_back(i);
    high.push_back(100 + i);
  }
  const RankSumTest t = rank_sum_test(low, high);
  EXPECT_FALSE(t.exact);
  EXPECT_EQ(t.u, 0.0);
  const double z = (0.0 - 1250.0 + 0.5) / std::sqrt(50.0 * 50.0 / 12.0 * 101.0);
  EXPECT_DOUBLE_EQ(t.p_value, std::erfc(std::fabs(z) / std::sqrt(2.0)));
  EXPECT_LT(t.p_value, 1e-15);
  // 49 against 49 is still exact: the extreme p-value 2 / C(98, 49).
  low.pop_back();
  high.pop_back();
  const RankSumTest exact = rank_sum_test(low, high);
  EXPECT_TRUE(exact.exact);
  EXPECT_NEAR(exact.p_value / (2.0 / 2.547761225898086e28), 1.0, 1e-9);
}

TEST(RankSum, AllValuesTiedGivesOne) {
  const RankSumTest t = rank_sum_test(std::vector<double>{2, 2, 2}, std::vector<double>{2, 2});
  EXPECT_FALSE(t.exact);
  EXPECT_EQ(t.u, 3.0);
  EXPECT_EQ(t.p_value, 1.0);
}

TEST(RankSum, RefusesEmptyOrNonFiniteSamples) {
  EXPECT_THROW(rank_sum_test(std::vector<double>{}, std::vector<double>{1}), std::invalid_argument);
  EXPECT_THROW(rank_sum_test(std::vector<double>{1, kInf}, std::vector<double>{1}), std::invalid_argument);
}

}  // namespace
}  // namespace fopid
