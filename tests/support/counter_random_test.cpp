// The counter-based generator: the published SplitMix64 values, uniforms on (0, 1) with the
// right moments and no correlation between neighbouring keys, and the normal quantile against
// reference values and its own distribution function.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include "fopid/support/counter_random.hpp"

namespace fopid {
namespace {

TEST(CounterRandom, Mix64IsSplitMix64sOutputFunction) {
  // SplitMix64 seeded with 0: its state goes 0x9e3779b97f4a7c15, 2·that, …; the published
  // first outputs are 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4, 0x06c45d188009454f.
  constexpr std::uint64_t gamma = 0x9e3779b97f4a7c15ULL;
  static_assert(mix64(gamma) == 0xe220a8397b1dcdafULL);
  EXPECT_EQ(mix64(2 * gamma), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(mix64(3 * gamma), 0x06c45d188009454fULL);
}

TEST(CounterRandom, AKeyIsAPureFunctionOfItsWordsInOrder) {
  const CounterKey k = CounterKey(7).then(1).then(42);
  EXPECT_EQ(k.bits(), CounterKey(7).then(1).then(42).bits());
  EXPECT_NE(k.bits(), CounterKey(7).then(42).then(1).bits());  // order matters
  EXPECT_NE(k.bits(), CounterKey(8).then(1).then(42).bits());
  EXPECT_NE(k.bits(), CounterKey(7).then(1).then(42).then(0).bits());
  EXPECT_NE(CounterKey(7).bits(), CounterKey(7).then(0).bits());
  // A key's own bits are not the chain that a longer key is built from.
  EXPECT_NE(CounterKey(7).then(1).bits(), CounterKey(7).then(1).then(0).bits());
  // Distinct last words give distinct values (no collision among 100 000 neighbours).
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 100000; ++i) seen.insert(k.then(i).bits());
  EXPECT_EQ(seen.size(), 100000u);
}

TEST(CounterRandom, TextWordsSeparateScenarioIds) {
  EXPECT_EQ(text_word("line"), text_word(std::string("line")));
  EXPECT_NE(text_word("line"), text_word("line_disturbed"));
  EXPECT_NE(text_word("ab"), text_word("ba"));
  EXPECT_NE(text_word(""), text_word("a"));
}

TEST(CounterRandom, UniformsLieInTheOpenIntervalWithTheRightMoments) {
  constexpr std::size_t n = 400000;
  const CounterKey key = CounterKey(2024).then(3);
  double sum = 0.0, sum2 = 0.0, lag = 0.0, previous = 0.5;
  std::vector<int> bins(20, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = key.then(i).uniform();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    lag += (u - 0.5) * (previous - 0.5);
    previous = u;
    ++bins[static_cast<std::size_t>(u * 20)];
  }
  const double mean = sum / n;
  const double variance = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));          // 5 standard errors
  EXPECT_NEAR(variance, 1.0 / 12, 5 * std::sqrt(1.0 / 180 / n));  // μ4 − σ⁴ of U(0, 1): 1/180
  EXPECT_NEAR(lag / n, 0.0, 5 * (1.0 / 12) / std::sqrt(n));      // neighbours uncorrelated
  // Each of 20 bins holds n/20 ± 5 binomial standard deviations.
  for (const int count : bins) EXPECT_NEAR(count, n / 20.0, 5 * std::sqrt(n * 0.05 * 0.95));
}

TEST(CounterRandom, UniformExtremesAreSymmetricAndExact) {
  // The extremes are (0 + 1/2) 2^-52 and (2^52 − 1/2) 2^-52 = 1 − 2^-53, both exact.
  const double smallest = 0.5 * 0x1p-52;
  const double largest = 1.0 - 0x1p-53;
  EXPECT_EQ(1.0 - largest, smallest);
  EXPECT_LT(largest, 1.0);
}

TEST(CounterRandom, NormalQuantileMatchesReferenceValues) {
  // Reference values: Python's statistics.NormalDist().inv_cdf (Wichura's AS241, itself good to
  // a few 1e-16). Acklam's approximation alone is 1e-9 off: the tolerances test the refinement.
  EXPECT_EQ(standard_normal_quantile(0.5), 0.0);
  EXPECT_NEAR(standard_normal_quantile(0.975), 1.9599639845400536, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(0.025), -1.9599639845400538, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(0.9), 1.2815515655446008, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(0.3), -0.5244005127080407, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(0.02425), -1.9729610513118845, 1e-15);
  EXPECT_NEAR(standard_normal_quantile(1e-10), -6.361340902404056, 1e-14);
  EXPECT_NEAR(standard_normal_quantile(1e-300), -37.0470962993612, 1e-12);
  EXPECT_TRUE(std::isnan(standard_normal_quantile(0.0)));
  EXPECT_TRUE(std::isnan(standard_normal_quantile(1.0)));
  EXPECT_TRUE(std::isnan(standard_normal_quantile(std::numeric_limits<double>::quiet_NaN())));
}

TEST(CounterRandom, NormalQuantileInvertsTheDistributionFunction) {
  // Φ(Φ⁻¹(p)) = p over the normal doubles, to what the conditioning allows: a rounding of x
  // by ε|x| moves Φ by a factor (φ(x)/Φ(x)) ε|x| ≈ x² ε in the tail (3e-13 at p = 1e-300).
  for (double p = std::numeric_limits<double>::min(); p < 0.5; p *= 1.7) {
    const double x = standard_normal_quantile(p);
    const double epsilon = std::numeric_limits<double>::epsilon();
    EXPECT_NEAR(standard_normal_cdf(x) / p, 1.0, 16 * epsilon + 2 * x * x * epsilon) << p;
    if (p >= 0x1p-53) {
      const double upper = 1.0 - p;  // Φ⁻¹(upper) = −Φ⁻¹(1 − upper), and 1 − upper is exact
      EXPECT_EQ(standard_normal_quantile(upper), -standard_normal_quantile(1.0 - upper)) << p;
    }
  }
  // Denormal p (they carry few digits themselves): still finite and in order.
  double previous = -INFINITY;
  for (double p = std::numeric_limits<double>::denorm_min(); p < std::numeric_limits<double>::min(); p *= 3) {
    const double x = standard_normal_quantile(p);
    ASSERT_TRUE(std::isfinite(x)) << p;
    EXPECT_GT(x, previous) << p;
    previous = x;
  }
  EXPECT_NEAR(standard_normal_cdf(1.0), 0.8413447460685429, 1e-16);
  EXPECT_NEAR(standard_normal_cdf(-8.0), 6.22096057427178e-16, 1e-29);
}

TEST(CounterRandom, NormalsHaveTheMomentsOfTheStandardNormal) {
  constexpr std::size_t n = 400000;
  const CounterKey key = CounterKey(99).then(5);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  std::size_t beyond_two = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = key.then(i).normal();
    m1 += z;
    m2 += z * z;
    m3 += z * z * z;
    m4 += z * z * z * z;
    beyond_two += std::abs(z) > 2.0;
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(m2, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3, 0.0, 5 * std::sqrt(15.0 / n));
  EXPECT_NEAR(m4, 3.0, 5 * std::sqrt(96.0 / n));  // a uniform or a logistic would miss this
  const double p_beyond_two = 0.04550026389635842;  // 2 Φ(−2)
  EXPECT_NEAR(static_cast<double>(beyond_two) / n, p_beyond_two,
              5 * std::sqrt(p_beyond_two * (1 - p_beyond_two) / n));
}

}  // namespace
}  // namespace fopid
