// Fractional operators against identities and analytic results (docs/model.md §2).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "fopid/control/fractional.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {
namespace {

FractionalSettings settings_for(FractionalMethod method) {
  FractionalSettings s;
  s.method = method;
  return s;
}

// A signal that exercises every weight: not constant, not polynomial.
double signal(std::size_t k) { return std::sin(0.3 * static_cast<double>(k)) + 0.01 * static_cast<double>(k * k % 7); }

std::vector<double> apply(double alpha, double T0, const FractionalSettings& s, std::size_t n,
                          double (*f)(std::size_t)) {
  FractionalOperator op(alpha, T0, s, n);
  std::vector<double> out;
  for (std::size_t k = 0; k < n; ++k) out.push_back(op.step(f(k)));
  return out;
}

TEST(GrunwaldLetnikov, WeightsOfIntegerOrders) {
  EXPECT_EQ(grunwald_letnikov_weights(1.0, 5), (std::vector<double>{1, -1, 0, 0, 0}));
  EXPECT_EQ(grunwald_letnikov_weights(-1.0, 4), (std::vector<double>{1, 1, 1, 1}));
  EXPECT_EQ(grunwald_letnikov_weights(0.0, 3), (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(grunwald_letnikov_weights(2.0, 5), (std::vector<double>{1, -2, 1, 0, 0}));
  // w_j(α) = (−1)^j binom(α, j): for α = 0.5, w_2 = −1/8.
  EXPECT_DOUBLE_EQ(grunwald_letnikov_weights(0.5, 3)[2], -0.125);
}

TEST(GrunwaldLetnikov, OrderZeroIsTheIdentity) {
  const auto out = apply(0.0, 0.1, settings_for(FractionalMethod::gl), 200, signal);
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k], signal(k));
}

// T0 = 1/8 makes the scaling by T0^∓1 exact, so the identities hold bit for bit.
TEST(GrunwaldLetnikov, OrderOneIsExactlyTheBackwardDifference) {
  const double T0 = 0.125;
  const auto out = apply(1.0, T0, settings_for(FractionalMethod::gl), 200, signal);
  EXPECT_EQ(out[0], signal(0) / T0);  // zero history before t = 0
  for (std::size_t k = 1; k < out.size(); ++k) {
    EXPECT_EQ(out[k], (signal(k) - signal(k - 1)) / T0) << k;
  }
}

TEST(GrunwaldLetnikov, OrderMinusOneIsExactlyTheRectangleSum) {
  const double T0 = 0.125;
  const auto out = apply(-1.0, T0, settings_for(FractionalMethod::gl), 200, signal);
  for (std::size_t k = 0; k < out.size(); ++k) {
    double sum = 0.0;  // newest sample first, as the definition Σ_j e_{k−j} runs
    for (std::size_t j = 0; j <= k; ++j) sum += signal(k - j);
    EXPECT_EQ(out[k], T0 * sum) << k;
  }
}

// |GL − exact| at t = 1 for D^α t^p (Riemann–Liouville, zero history).
double power_law_error(double alpha, double p, double T0) {
  const std::size_t n = static_cast<std::size_t>(std::llround(1.0 / T0)) + 1;
  FractionalOperator op(alpha, T0, settings_for(FractionalMethod::gl), n);
  double last = 0.0;
  for (std::size_t k = 0; k < n; ++k) last = op.step(std::pow(static_cast<double>(k) * T0, p));
  const double exact = std::tgamma(p + 1.0) / std::tgamma(p + 1.0 - alpha);  // × t^(p−α), t = 1
  return std::abs(last - exact);
}

TEST(GrunwaldLetnikov, PowerLawConvergesAtFirstOrder) {
  for (const auto& [alpha, p] : {std::pair{0.5, 2.0}, std::pair{0.394, 1.0}, std::pair{-0.893, 1.5},
                                 std::pair{0.8, 3.0}}) {
    const double coarse = power_law_error(alpha, p, 0.01);
    const double fine = power_law_error(alpha, p, 0.005);
    const double finest = power_law_error(alpha, p, 0.0025);
    // GL is first order: each halving of T0 halves the error (ratio 2 within 15 %).
    EXPECT_NEAR(coarse / fine, 2.0, 0.3) << alpha << " " << p;
    EXPECT_NEAR(fine / finest, 2.0, 0.3) << alpha << " " << p;
    EXPECT_LT(finest, 0.01) << alpha << " " << p;
  }
}

TEST(GrunwaldLetnikov, IntegralOfOneIsTPowerAOverGamma) {
  for (double a : {0.3, 0.7, 0.893}) {
    std::vector<double> errors;
    for (double T0 : {0.01, 0.005, 0.0025}) {
      const std::size_t n = static_cast<std::size_t>(std::llround(2.0 / T0)) + 1;
      FractionalOperator op(-a, T0, settings_for(FractionalMethod::gl), n);
      double last = 0.0;
      for (std::size_t k = 0; k < n; ++k) last = op.step(1.0);
      errors.push_back(std::abs(last - std::pow(2.0, a) / std::tgamma(1.0 + a)));
    }
    EXPECT_LT(errors[1], 0.6 * errors[0]) << a;
    EXPECT_LT(errors[2], 0.6 * errors[1]) << a;
    EXPECT_LT(errors[2], 5e-3) << a;
  }
}

TEST(ShortMemory, EqualsFullMemoryWhileTheWindowHoldsTheHistory) {
  FractionalSettings s = settings_for(FractionalMethod::gl_short);
  s.memory_length = 300;
  const auto full = apply(0.6, 0.1, settings_for(FractionalMethod::gl), 300, signal);
  const auto cut = apply(0.6, 0.1, s, 300, signal);
  for (std::size_t k = 0; k < full.size(); ++k) EXPECT_EQ(full[k], cut[k]);
}

TEST(ShortMemory, ConvergesToFullMemoryAsTheWindowGrows) {
  const std::size_t n = 1130;  // the S-shape's horizon at T0 = 0.1 s
  for (double alpha : {0.394, -0.893}) {
    const auto full = apply(alpha, 0.1, settings_for(FractionalMethod::gl), n, signal);
    double previous = std::numeric_limits<double>::infinity();
    for (int window : {25, 100, 400, 1000}) {
      FractionalSettings s = settings_for(FractionalMethod::gl_short);
      s.memory_length = window;
      const auto cut = apply(alpha, 0.1, s, n, signal);
      double worst = 0.0;
      for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(cut[k] - full[k]));
      EXPECT_LT(worst, previous) << alpha << " window " << window;
      previous = worst;
    }
    // With 1000 of 1130 samples kept the derivative is within 1e-3 of the full sum.
    if (alpha > 0) {
      EXPECT_LT(previous, 1e-3);
    }
  }
}

FractionalSettings blocked(int memory_length, int block_length) {
  FractionalSettings s = settings_for(FractionalMethod::gl_blocked);
  s.memory_length = memory_length;
  s.block_length = block_length;
  return s;
}

TEST(Blocked, EqualsFullMemoryWhileTheExactWindowHoldsTheHistory) {
  const auto full = apply(0.6, 0.1, settings_for(FractionalMethod::gl), 100, signal);
  const auto cut = apply(0.6, 0.1, blocked(100, 10), 100, signal);
  for (std::size_t k = 0; k < full.size(); ++k) EXPECT_EQ(full[k], cut[k]);
}

TEST(Blocked, IsExactForAConstantSignalAndForBlocksOfOneLag) {
  const std::size_t n = 1130;
  const auto one = [](std::size_t) { return 1.0; };
  for (double alpha : {-0.893, 0.394}) {
    const auto full = apply(alpha, 0.1, settings_for(FractionalMethod::gl), n, one);
    const auto cut = apply(alpha, 0.1, blocked(50, 25), n, one);
    // A block's mean weight times the sum of equal samples is the block's exact sum, once the
    // oldest block is full: at k with (k + 1 − 50) a multiple of 25.
    for (std::size_t k = 74; k < n; k += 25) EXPECT_NEAR(cut[k], full[k], 1e-12 * std::abs(full[k])) << k;
    const auto full_signal = apply(alpha, 0.1, settings_for(FractionalMethod::gl), n, signal);
    const auto single_lags = apply(alpha, 0.1, blocked(50, 1), n, signal);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(single_lags[k], full_signal[k], 1e-11 * (1.0 + std::abs(full_signal[k]))) << k;
    }
  }
}

TEST(Blocked, ConvergesToFullMemoryAsBlocksShrink) {
  const std::size_t n = 1130;
  const auto slow = [](std::size_t k) { return std::sin(0.02 * static_cast<double>(k)) + 0.3; };
  for (double alpha : {-0.893, 0.394}) {
    const auto full = apply(alpha, 0.1, settings_for(FractionalMethod::gl), n, slow);
    double previous = std::numeric_limits<double>::infinity();
    for (int block : {50, 20, 5}) {
      const auto cut = apply(alpha, 0.1, blocked(100, block), n, slow);
      double worst = 0.0;
      for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(cut[k] - full[k]));
      EXPECT_LT(worst, previous) << alpha << " block " << block;
      previous = worst;
    }
    EXPECT_LT(previous, 1e-3) << alpha;  // 100 exact samples + blocks of 5
  }
}

TEST(Oustaloup, FrequencyResponseMatchesInsideTheBand) {
  for (double alpha : {0.394, -0.893, 0.5}) {
    const OustaloupFilter f = OustaloupFilter::design(alpha, 5, 1e-3, 1e3);
    for (double w : {1e-1, 1.0, 10.0}) {  // two decades inside each band edge
      const std::complex<double> exact = std::pow(std::complex<double>(0.0, w), alpha);
      const std::complex<double> approx = f.frequency_response(w);
      EXPECT_NEAR(std::abs(approx) / std::abs(exact), 1.0, 0.02) << alpha << " at " << w;
      EXPECT_NEAR(std::arg(approx), std::arg(exact), 0.02) << alpha << " at " << w;
    }
  }
}

TEST(Oustaloup, DiscreteOperatorTracksFullMemoryGL) {
  // A slow signal (0.2 rad/s) well inside the default band [1e-3, 10] rad/s.
  const std::size_t n = 600;
  const auto slow = [](std::size_t k) { return std::sin(0.02 * static_cast<double>(k)); };
  FractionalOperator gl(0.394, 0.1, settings_for(FractionalMethod::gl), n);
  FractionalOperator ou(0.394, 0.1, settings_for(FractionalMethod::oustaloup), n);
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = gl.step(slow(k));
    const double b = ou.step(slow(k));
    if (k > 300) worst = std::max(worst, std::abs(a - b));  // after the start-up transient
  }
  EXPECT_LT(worst, 0.05);
}

TEST(FractionalSettings, RejectsBadValuesWithTheirNames) {
  using ::testing::HasSubstr;
  using ::testing::ThrowsMessage;
  FractionalSettings s;
  s.memory_length = 0;
  EXPECT_THAT([&] { s.validate(0.1); },
              ThrowsMessage<InputError>(HasSubstr("FractionalSettings::memory_length = 0: must be >= 1")));
  s = {};
  s.block_length = 0;
  EXPECT_THAT([&] { s.validate(0.1); },
              ThrowsMessage<InputError>(HasSubstr("FractionalSettings::block_length = 0: must be >= 1")));
  s = {};
  s.band_high_rad_s = 40.0;  // above π / 0.1 ≈ 31.4
  EXPECT_THAT([&] { s.validate(0.1); }, ThrowsMessage<InputError>(HasSubstr(
                                            "FractionalSettings::band_high_rad_s = 40: must be > "
                                            "FractionalSettings::band_low_rad_s (0.001)")));
  EXPECT_THAT([] { fractional_method_from_string("gll", "--fractional"); },
              ThrowsMessage<InputError>(HasSubstr("expected one of: gl, gl_short, gl_blocked, gl_fft, oustaloup")));
  for (const std::string& name : fractional_method_names()) {
    EXPECT_EQ(to_string(fractional_method_from_string(name, "x")), name);
  }
}

}  // namespace
}  // namespace fopid
