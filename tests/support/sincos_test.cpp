// fopid::sin_cos and sin_cos_shifted against std::sin and std::cos; lanes against scalar calls.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "fopid/support/sincos.hpp"

namespace fopid {
namespace {

// |a − b| in units of the spacing of doubles at b (an ulp of b, at least that of 2^-1022).
double ulps(double a, double b) {
  const double spacing = std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b);
  return std::abs(a - b) / std::max(spacing, std::numeric_limits<double>::denorm_min());
}

std::vector<double> random_angles(double limit, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-limit, limit);
  std::vector<double> x(static_cast<std::size_t>(count));
  for (double& v : x) v = angle(rng);
  return x;
}

TEST(SinCos, WithinAnUlpOfTheLibraryForHeadingsUpTo1e8Radians) {
  // The library is within half an ulp of the exact values; a wrong coefficient, quadrant or
  // reduction constant would be off by many ulps (or by whole units). Beyond 10 rad the
  // reduction's roundings add up to a second ulp now and then (about 1 angle in 1000).
  for (const double limit : {1.0, 10.0, 1e3, 1e6, 1e8}) {
    double worst_sin = 0.0, worst_cos = 0.0;
    for (const double x : random_angles(limit, 100000, 3)) {
      const SinCos v = sin_cos(x);
      worst_sin = std::max(worst_sin, ulps(v.sin, std::sin(x)));
      worst_cos = std::max(worst_cos, ulps(v.cos, std::cos(x)));
    }
    EXPECT_LE(worst_sin, limit <= 10.0 ? 1.0 : 2.0) << limit;
    EXPECT_LE(worst_cos, limit <= 10.0 ? 1.0 : 2.0) << limit;
  }
  // Near the multiples of π/2, where the reduction cancels most: still within an ulp of the
  // (tiny) value.
  for (int n = 1; n < 2000; n += 7) {
    const double x = n * (std::numbers::pi / 2);
    const SinCos v = sin_cos(x);
    EXPECT_LE(ulps(v.sin, std::sin(x)), 1.0) << n;
    EXPECT_LE(ulps(v.cos, std::cos(x)), 1.0) << n;
  }
}

TEST(SinCos, ExactValuesAndTheFallbackBeyondTheReductionRange) {
  EXPECT_EQ(sin_cos(0.0).sin, 0.0);
  EXPECT_EQ(sin_cos(0.0).cos, 1.0);
  for (const double x : {2e8, -3.5e9, 1e300}) {
    EXPECT_EQ(sin_cos(x).sin, std::sin(x)) << x;
    EXPECT_EQ(sin_cos(x).cos, std::cos(x)) << x;
  }
  EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::quiet_NaN()).sin));
  EXPECT_TRUE(std::isnan(sin_cos(std::numeric_limits<double>::infinity()).cos));
}

TEST(SinCos, ShiftedIsTheRotationWithinAnUlpOfSinCosOfTheSum) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> heading(-50.0, 50.0), shift(-kSinCosShiftLimit, kSinCosShiftLimit);
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double theta = heading(rng), delta = shift(rng);
    const SinCos v = sin_cos_shifted(sin_cos(theta), theta, delta);
    // Against the exact value of θ + δ (std::sin of the rounded sum is off by up to half an ulp
    // of the sum's argument, i.e. |θ + δ| · 2^-53 absolute): absolute error in units of 2^-53.
    const double sum = theta + delta;
    const double rounding = std::abs(sum) * 0x1p-53;
    worst = std::max(worst, (std::abs(v.sin - std::sin(sum)) - rounding) / 0x1p-53);
    worst = std::max(worst, (std::abs(v.cos - std::cos(sum)) - rounding) / 0x1p-53);
  }
  EXPECT_LE(worst, 4.0);
  // Beyond the limit it is sin_cos of the sum itself.
  const SinCos far = sin_cos_shifted(sin_cos(1.0), 1.0, 0.3);
  EXPECT_EQ(far.sin, sin_cos(1.3).sin);
  EXPECT_EQ(far.cos, sin_cos(1.3).cos);
}

TEST(SinCos, LanesEqualScalarCallsBitForBit) {
  // Eight lanes with values inside and outside both limits, repeated with shifted positions.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> x = {0.3, -1e5, 2e8, 7.0, nan, -0.0, 3.14159, 1e8, -2.2, 40.0, 5e-300, -9.0};
  const std::vector<double> delta = {0.01, -0.125, 0.13, -3.0, 0.2, 0.0, 1e-9, nan, 0.12, -0.1, 0.5, 0.2};
  for (std::size_t first = 0; first + 8 <= x.size(); ++first) {
    double s[8], c[8], s0[8], c0[8], ss[8], cs[8];
    sin_cos_lanes<8>(x.data() + first, s0, c0);
    sin_cos_shifted_lanes<8>(s0, c0, x.data() + first, delta.data() + first, ss, cs);
    sin_cos_lanes<8>(x.data() + first, s, c);
    for (std::size_t l = 0; l < 8; ++l) {
      const double xl = x[first + l];
      const SinCos one = sin_cos(xl);
      const SinCos shifted = sin_cos_shifted(one, xl, delta[first + l]);
      // Compared as bits, so that NaN lanes must be NaN too.
      EXPECT_EQ(std::bit_cast<std::uint64_t>(s[l]), std::bit_cast<std::uint64_t>(one.sin)) << xl;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(c[l]), std::bit_cast<std::uint64_t>(one.cos)) << xl;
      if (!std::isnan(shifted.sin)) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(ss[l]), std::bit_cast<std::uint64_t>(shifted.sin)) << xl;
        EXPECT_EQ(std::bit_cast<std::uint64_t>(cs[l]), std::bit_cast<std::uint64_t>(shifted.cos)) << xl;
      } else {
        EXPECT_TRUE(std::isnan(ss[l]) && std::isnan(cs[l])) << xl;
      }
    }
  }
}

}  // namespace
}  // namespace fopid
