// The second-order convolution quadrature against closed forms, the Grünwald–Letnikov factors it
// is the product of, its algebra, and its order on fractional integrals (docs/plants.md).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "fopid/control/convolution_quadrature.hpp"
#include "fopid/control/fractional.hpp"

namespace fopid {
namespace {

TEST(Bdf2Weights, WholeOrdersAreTheBdf2Stencils) {
  EXPECT_EQ(bdf2_weights(0.0, 4), (std::vector<double>{1, 0, 0, 0}));
  EXPECT_EQ(bdf2_weights(1.0, 5), (std::vector<double>{1.5, -2, 0.5, 0, 0}));
  // δ² = (3/2 − 2ζ + ζ²/2)²
  EXPECT_EQ(bdf2_weights(2.0, 6), (std::vector<double>{2.25, -6, 5.5, -2, 0.25, 0}));
  EXPECT_EQ(bdf2_stencil_length(2.0, 100), 5u);
  EXPECT_EQ(bdf2_stencil_length(2.0, 3), 3u);
  EXPECT_EQ(bdf2_stencil_length(0.5, 100), 100u);
  EXPECT_EQ(bdf2_stencil_length(-1.0, 100), 100u);
}

TEST(Bdf2Weights, TheIntegratorIsOneMinusAPowerOfAThird) {
  // 1/δ = 2 / ((1 − ζ)(3 − ζ)) = Σ_j (1 − 3^−(j+1)) ζ^j.
  const std::vector<double> c = bdf2_weights(-1.0, 40);
  for (std::size_t j = 0; j < c.size(); ++j) {
    EXPECT_NEAR(c[j], 1.0 - std::pow(3.0, -static_cast<double>(j + 1)), 1e-15) << j;
  }
}

// δ(ζ)^α = (3/2)^α (1 − ζ)^α (1 − ζ/3)^α: the convolution of two Grünwald–Letnikov sequences.
TEST(Bdf2Weights, AgreeWithTheProductOfTheTwoGrunwaldLetnikovFactors) {
  const std::size_t n = 3000;
  for (double alpha : {-2.0, -0.9, -0.3, 0.2, 0.5, 1.15, 2.2, 3.7}) {
    const std::vector<double> c = bdf2_weights(alpha, n);
    const std::vector<double> w = grunwald_letnikov_weights(alpha, n);
    std::vector<double> third(n);
    for (std::size_t j = 0; j < n; ++j) third[j] = w[j] * std::pow(3.0, -static_cast<double>(j));
    for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{100}, n - 1}) {
      double product = 0.0;
      for (std::size_t j = 0; j <= k; ++j) product += w[j] * third[k - j];
      product *= std::pow(1.5, alpha);
      EXPECT_NEAR(c[k], product, 1e-11 * std::fabs(product)) << alpha << " " << k;
    }
  }
}

// Symbols multiply: the weights of s^α s^β are the convolution of those of s^α and s^β.
TEST(Bdf2Weights, PowersAddUnderConvolution) {
  const std::size_t n = 500;
  const std::vector<double> a = bdf2_weights(0.7, n), b = bdf2_weights(-1.6, n), ab = bdf2_weights(-0.9, n);
  for (std::size_t k = 0; k < n; k += 37) {
    double sum = 0.0;
    for (std::size_t j = 0; j <= k; ++j) sum += a[j] * b[k - j];
    EXPECT_NEAR(sum, ab[k], 1e-12 * std::fabs(ab[k])) << k;
  }
}

TEST(Bdf2Symbol, IsTheGeneratingFunctionOnTheUnitCircleAndTendsToJOmega) {
  const double h = 0.05;
  for (double omega : {0.1, 3.0, 20.0, 60.0}) {
    const std::complex<double> zeta = std::polar(1.0, -omega * h);
    const std::complex<double> direct = (1.5 - 2.0 * zeta + 0.5 * zeta * zeta) / h;
    EXPECT_NEAR(std::abs(bdf2_symbol(omega, h) - direct), 0.0, 1e-12 * std::abs(direct)) << omega;
  }
  // δ(e^{−z}) = z − z³/3 + …: the relative error falls like (ωh)².
  const double e1 = std::abs(bdf2_symbol(1.0, 0.02) / std::complex<double>(0.0, 1.0) - 1.0);
  const double e2 = std::abs(bdf2_symbol(1.0, 0.01) / std::complex<double>(0.0, 1.0) - 1.0);
  EXPECT_NEAR(e1 / e2, 4.0, 0.01);
  EXPECT_NEAR(e1, 0.02 * 0.02 / 3.0, 1e-6);
}

// I^α of a unit step is t^α / Γ(1 + α). Sampled plainly (1 at t = 0) the quadrature is first
// order; with the jump's mean (1/2 at t = 0) second order (docs/plants.md).
double step_integral_error(double alpha, double h, bool jump_mean) {
  const auto n = static_cast<std::size_t>(std::lround(1.0 / h)) + 1;
  const std::vector<double> w = bdf2_operator_weights(-alpha, h, n);
  double value = 0.0;
  for (std::size_t j = 0; j < n; ++j) value += w[j] * (j == n - 1 && jump_mean ? 0.5 : 1.0);
  return std::fabs(value - 1.0 / std::tgamma(1.0 + alpha));
}

TEST(Bdf2Quadrature, TheJumpsMeanMakesTheStepResponseSecondOrder) {
  // For α = 1 the error is h 3^−N / 3 (1/δ of the steps): exact but for a vanishing transient.
  EXPECT_LT(step_integral_error(1.0, 0.01, true), 1e-14);
  EXPECT_NEAR(std::log2(step_integral_error(1.0, 0.01, false) / step_integral_error(1.0, 0.005, false)), 1.0, 0.05);
  for (double alpha : {0.3, 0.5, 1.7}) {
    const double plain = std::log2(step_integral_error(alpha, 0.01, false) / step_integral_error(alpha, 0.005, false));
    const double mean = std::log2(step_integral_error(alpha, 0.01, true) / step_integral_error(alpha, 0.005, true));
    EXPECT_NEAR(plain, 1.0, 0.05) << alpha;
    EXPECT_NEAR(mean, 2.0, 0.05) << alpha;
  }
}

// I^α t = t^(1+α)/Γ(2+α): a signal that starts continuously converges at second order as it is.
TEST(Bdf2Quadrature, IsSecondOrderOnASmoothStart) {
  const auto error = [](double alpha, double h) {
    const auto n = static_cast<std::size_t>(std::lround(1.0 / h)) + 1;
    const std::vector<double> w = bdf2_operator_weights(-alpha, h, n);
    double value = 0.0;
    for (std::size_t j = 0; j < n; ++j) value += w[j] * static_cast<double>(n - 1 - j) * h;
    return std::fabs(value - 1.0 / std::tgamma(2.0 + alpha));
  };
  for (double alpha : {0.4, 0.9, 1.5}) EXPECT_NEAR(std::log2(error(alpha, 0.01) / error(alpha, 0.005)), 2.0, 0.05) << alpha;
}

}  // namespace
}  // namespace fopid
