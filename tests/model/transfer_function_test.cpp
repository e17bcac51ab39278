// Transfer functions as data: the rules, the exact frequency response, its logarithmic slope, the
// origin's order, and the text form (docs/plants.md).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "fopid/model/plant_expression.hpp"
#include "fopid/model/transfer_function.hpp"
#include "fopid/support/errors.hpp"
#include "support/term_lists.hpp"

namespace fopid {
namespace {

using testing_support::transfer;

using Complex = std::complex<double>;
using std::numbers::pi;

TransferFunction tank() { return transfer({66.16, 0.0}, {12.72, 0.5, 1.0, 0.0}, 1.93); }
TransferFunction servo() { return transfer({1.0263, 0.0}, {0.71, 2.0, 1.0, 1.0}, 0.0); }

TEST(TransferFunction, FrequencyResponseOfTheFluidTankByHand) {
  for (double omega : {1e-4, 0.01, 0.1, 1.0, 10.0, 1e3}) {
    // 66.16 e^{−1.93 jω} / (12.72 √ω e^{jπ/4} + 1)
    const Complex expected = 66.16 * std::polar(1.0, -1.93 * omega) /
                             (12.72 * std::sqrt(omega) * Complex(std::cos(pi / 4), std::sin(pi / 4)) + 1.0);
    const Complex g = tank().frequency_response(omega);
    EXPECT_NEAR(std::abs(g - expected), 0.0, 1e-13 * std::abs(expected)) << omega;
    EXPECT_NEAR(std::abs(tank().at(Complex(0.0, omega)) - expected), 0.0, 1e-12 * std::abs(expected)) << omega;
  }
}

TEST(TransferFunction, FrequencyResponseOfTheServoAndAThirdOrderLag) {
  const TransferFunction lag = transfer({1.0, 0.0}, {1.0, 3.0, 3.0, 2.0, 3.0, 1.0, 1.0, 0.0}, 0.0);
  for (double omega : {0.01, 0.52, 1.0, 7.0}) {
    const Complex s(0.0, omega);
    EXPECT_NEAR(std::abs(servo().frequency_response(omega) - 1.0263 / (s * (0.71 * s + 1.0))), 0.0, 1e-14 * 1.0263 / omega);
    const Complex expected = 1.0 / ((s + 1.0) * (s + 1.0) * (s + 1.0));
    EXPECT_NEAR(std::abs(lag.frequency_response(omega) - expected), 0.0, 1e-14 * std::abs(expected));
  }
}

// d ln G / d ln ω against a central difference of ln G along ln ω (the phase unwrapped locally).
TEST(TransferFunction, LogSlopeIsTheDerivativeOfLnGAlongLnOmega) {
  const TransferFunction podlubny = transfer({1.0, 0.0}, {0.8, 2.2, 0.5, 0.9, 1.0, 0.0}, 0.0);
  const TransferFunction lead = transfer({2.0, 0.7, 1.0, 0.0}, {1.0, 1.3, 4.0, 0.0}, 0.3);
  for (const TransferFunction& g : {tank(), servo(), podlubny, lead}) {
    for (double omega : {0.03, 0.5, 2.0, 40.0}) {
      const double d = 1e-5;
      const Complex up = g.frequency_response(omega * std::exp(d)), down = g.frequency_response(omega * std::exp(-d));
      const Complex numeric((std::log(std::abs(up)) - std::log(std::abs(down))) / (2 * d), std::arg(up / down) / (2 * d));
      const Complex slope = g.log_slope(omega);
      EXPECT_NEAR(slope.real(), numeric.real(), 1e-7 * (1 + std::abs(slope))) << omega;
      EXPECT_NEAR(slope.imag(), numeric.imag(), 1e-7 * (1 + std::abs(slope))) << omega;
    }
  }
  // Closed forms: −3jω/(jω + 1) for 1/(s+1)^3; the dead time adds −jωL.
  const TransferFunction lag = transfer({1.0, 0.0}, {1.0, 3.0, 3.0, 2.0, 3.0, 1.0, 1.0, 0.0}, 0.5);
  const Complex s(0.0, 0.7);
  EXPECT_NEAR(std::abs(lag.log_slope(0.7) - (-3.0 * s / (s + 1.0) - 0.5 * s)), 0.0, 1e-14);
}

TEST(TransferFunction, OrdersAtTheOriginAndAtHighFrequency) {
  EXPECT_EQ(servo().origin_pole_order(), 1.0);
  EXPECT_EQ(servo().low_frequency_coefficient(), 1.0263);
  EXPECT_EQ(servo().relative_order(), 2.0);
  EXPECT_EQ(tank().origin_pole_order(), 0.0);
  EXPECT_EQ(tank().low_frequency_coefficient(), 66.16);
  EXPECT_EQ(tank().relative_order(), 0.5);
  const TransferFunction half_integrator = transfer({3.0, 0.0}, {2.0, 1.5, 1.0, 0.5}, 0.0);
  EXPECT_EQ(half_integrator.origin_pole_order(), 0.5);  // G ≈ 3 s^−1/2 near 0
  EXPECT_EQ(half_integrator.low_frequency_coefficient(), 3.0);
  const TransferFunction derivative = transfer({1.0, 1.0}, {1.0, 1.0, 1.0, 0.0}, 0.0);
  EXPECT_EQ(derivative.origin_pole_order(), -1.0);
  // Near 0 the response approaches low_frequency_coefficient · (jω)^−order.
  const Complex near_zero = half_integrator.frequency_response(1e-10);
  EXPECT_NEAR(std::abs(near_zero * std::polar(std::sqrt(1e-10), pi / 4) / 3.0 - 1.0), 0.0, 1e-4);
  EXPECT_TRUE(servo().integer_order());
  EXPECT_FALSE(tank().integer_order());
}

void expect_refused(const TransferFunction& g, const std::string& message) {
  try {
    g.validate("plant.json");
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(TransferFunction, RulesAreRefusedInOneLineNamingFieldValueAndRule) {
  expect_refused(transfer({}, {1.0, 1.0}, 0.0), "plant.json: numerator = []: must have at least one term (G would be 0)");
  expect_refused(transfer({1.0, 0.0}, {}, 0.0), "plant.json: denominator = []: must have at least one term");
  expect_refused(transfer({1.0, 0.0}, {1.0, 1.0, 0.0, 0.0}, 0.0),
                 "plant.json: denominator[1] coefficient = 0: must be a finite nonzero number");
  expect_refused(transfer({NAN, 0.0}, {1.0, 1.0}, 0.0), "plant.json: numerator[0] coefficient = nan: must be a finite nonzero number");
  expect_refused(transfer({1.0, 0.0}, {1.0, -0.5, 1.0, 0.0}, 0.0),
                 "plant.json: denominator[0] exponent = -0.5: must be in [0, 10]");
  expect_refused(transfer({1.0, 0.0}, {1.0, 11.0, 1.0, 0.0}, 0.0), "plant.json: denominator[0] exponent = 11: must be in [0, 10]");
  expect_refused(transfer({1.0, 0.0}, {1.0, 4.5, 1.0, 0.0}, 0.0),
                 "plant.json: denominator[0] exponent = 4.5: must be <= 4 in a polynomial with a non-integer exponent "
                 "(simulated as one fractional difference equation, whose rounding grows with its order)");
  expect_refused(transfer({1.0, 0.0}, {1.0, 1.0, 2.0, 0.0, 3.0, 1.0}, 0.0),
                 "plant.json: denominator[2] exponent = 1: also the exponent of denominator[0] (give each exponent once: "
                 "add the coefficients)");
  expect_refused(transfer({1.0, 0.0}, {1.0, 1.0}, -0.1), "plant.json: delay_s = -0.1: must be a finite number >= 0");
  expect_refused(transfer({1.0, 0.0}, {1.0, 1.0}, INFINITY), "plant.json: delay_s = inf: must be a finite number >= 0");
  expect_refused(transfer({1.0, 2.0}, {1.0, 1.0, 1.0, 0.0}, 0.0),
                 "plant.json: numerator exponent 2 > highest denominator exponent 1: the plant must be proper (|G| "
                 "bounded at high frequency)");
  // Whole exponents may reach 10 (they are simulated factored), biproper plants are proper.
  EXPECT_NO_THROW((transfer({1.0, 0.0}, {1.0, 10.0, 1.0, 0.0}, 0.0).validate("x")));
  EXPECT_NO_THROW((transfer({1.0, 1.0, 2.0, 0.0}, {1.0, 1.0, 3.0, 0.0}, 0.0).validate("x")));
}

TEST(TransferFunction, TheExpressionReadsBackExactly) {
  EXPECT_EQ(tank().to_expression(), "66.16*exp(-1.93*s)/(12.72*s^0.5+1)");
  EXPECT_EQ(servo().to_expression(), "1.0263/(0.71*s^2+s)");
  const TransferFunction odd = transfer({-2.0, 0.63, 4.0, 0.0}, {2.0, 3.501, -3.8, 2.42, 1.0 / 3.0, 0.0}, 0.1);
  EXPECT_EQ(odd.to_expression(), "(-2*s^0.63+4)*exp(-0.1*s)/(2*s^3.501-3.8*s^2.42+0.3333333333333333)");
  for (const TransferFunction& g : {tank(), servo(), odd}) {
    EXPECT_EQ(parse_transfer_function(g.to_expression(), "again"), g) << g.to_expression();
  }
  const TransferFunction gain = transfer({-1.0, 0.0}, {1.0, 0.0}, 2.0);
  EXPECT_EQ(gain.to_expression(), "-1*exp(-2*s)");
  EXPECT_EQ(parse_transfer_function(gain.to_expression(), "again"), gain);
}

}  // namespace
}  // namespace fopid
