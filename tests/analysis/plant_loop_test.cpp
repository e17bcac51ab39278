// The plant loop's analysis (analyze_plant_loop) where the answer is known in closed form, and the
// prepared frequency responses it sweeps (TransferFunctionOnAxis, SisoControllerOnAxis) against
// the complex powers computed here another way, and against the polar form they replace bit for
// bit (the tuning results of a constrained run must not move).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "fopid/analysis/plant_loop.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/model/transfer_function.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {
namespace {

using Complex = std::complex<double>;
using std::numbers::pi;

// The fluid tank 66.16 e^{-1.93 s} / (12.72 s^0.5 + 1).
TransferFunction tank() { return {{{66.16, 0.0}}, {{12.72, 0.5}, {1.0, 0.0}}, 1.93}; }

SisoController fopid(double Kp, double Ki, double Kd, double a, double b) {
  return {SisoControllerSpec{}, ParameterVector{Kp, Ki, Kd, a, b}};
}

// (jω)^p as the principal power e^{p log(jω)}: another computation than the polar form's.
Complex principal_power(double omega, double p) { return std::exp(p * std::log(Complex(0.0, omega))); }

TEST(PlantLoop, AxisResponsesEqualThePrincipalPowers) {
  const TransferFunctionOnAxis g(tank());
  const SisoControllerOnAxis c(fopid(-0.002934, 0.01030, 0.05335, 0.9, 0.5));
  for (double omega : {1e-6, 3.7e-3, 0.1, 1.0, 42.0, 9.9e3}) {
    const Complex expected_g = 66.16 * std::exp(Complex(0.0, -1.93 * omega)) / (12.72 * principal_power(omega, 0.5) + 1.0);
    EXPECT_LT(std::abs(g(omega) / expected_g - 1.0), 1e-13) << omega;
    const Complex expected_c = -0.002934 + 0.01030 * principal_power(omega, -0.9) + 0.05335 * principal_power(omega, 0.5);
    EXPECT_LT(std::abs(c(omega) / expected_c - 1.0), 1e-12) << omega;
  }
}

// The polar form the sweep used before the factors e^{jpπ/2} were computed once: the same bits
// (what keeps constrained tuning results bit for bit).
TEST(PlantLoop, AxisResponsesKeepThePolarFormsBits) {
  const TransferFunction plant = tank();
  const TransferFunctionOnAxis g(plant);
  const SisoController controller = fopid(0.02, 0.01, 0.1, 1.2, 0.4);
  const SisoControllerOnAxis c(controller);
  const auto polar_power = [](double omega, double p) { return std::polar(std::pow(omega, p), p * pi / 2); };
  for (double omega : {2e-5, 0.3, 7.0, 123.0}) {
    Complex numerator = 0.0, denominator = 0.0;
    numerator += 66.16 * Complex(1.0);
    denominator += 12.72 * polar_power(omega, 0.5);
    denominator += 1.0 * Complex(1.0);
    const Complex expected_g = numerator / denominator * std::polar(1.0, -omega * 1.93);
    EXPECT_EQ(g(omega), expected_g) << omega;
    EXPECT_EQ(g(omega), plant.frequency_response(omega)) << omega;
    const Complex expected_c = 0.02 + 0.01 * polar_power(omega, -1.2) + 0.1 * polar_power(omega, 0.4) / Complex(1.0);
    EXPECT_EQ(c(omega), expected_c) << omega;
    EXPECT_EQ(c(omega), controller.frequency_response(omega)) << omega;
  }
}

// L(s) = K e^{-s} / s: |L(jω)| = K/ω, so ωc = K; the phase −π/2 − ω crosses −π (mod 2π) at
// ω = π/2 + 2πk; the closed loop is stable for K < π/2. The band reaches 1000 rad/s, past some
// 160 phase crossovers: the gain margins are the two nearest ωc.
TEST(PlantLoop, IntegratorWithDeadTimeHasItsClosedFormMargins) {
  const TransferFunction plant{{{1.0, 0.0}}, {{1.0, 1.0}}, 1.0};
  for (bool constraint_settings : {false, true}) {
    const auto analyse = [&](double K) {
      return constraint_settings ? analyze_plant_loop(fopid(K, 0, 0, 1, 1), plant, 0.01, false, 25, false)
                                 : analyze_plant_loop(fopid(K, 0, 0, 1, 1), plant, 0.01, false);
    };
    const PlantLoopAnalysis stable = analyse(1.0);
    const LoopMargins& m = stable.continuous;
    ASSERT_TRUE(m.crossover_rad_s.has_value());
    EXPECT_NEAR(*m.crossover_rad_s, 1.0, 1e-9);
    EXPECT_NEAR(*m.phase_margin_deg, 90.0 - 180.0 / pi, 1e-7);
    ASSERT_TRUE(m.upper_phase_crossover_rad_s.has_value());
    EXPECT_NEAR(*m.upper_phase_crossover_rad_s, pi / 2, 1e-9);
    EXPECT_NEAR(*m.gain_margin_upper_db, 20.0 * std::log10(pi / 2), 1e-8);
    EXPECT_FALSE(m.lower_phase_crossover_rad_s.has_value());
    EXPECT_TRUE(m.nyquist.stable);
    EXPECT_TRUE(stable.stability_decided);
    // Ms = max 1/|1 + e^{-jω}/(jω)| by a fine grid here (0.5 %).
    double ms = 0.0;
    for (int i = 0; i <= 200000; ++i) {
      const double omega = 0.05 * std::pow(400.0, i / 200000.0);
      ms = std::max(ms, 1.0 / std::abs(1.0 + std::exp(Complex(0.0, -omega)) / Complex(0.0, omega)));
    }
    EXPECT_NEAR(m.max_sensitivity, ms, 1e-6 * ms);

    const LoopMargins unstable = analyse(5.0).continuous;
    EXPECT_NEAR(*unstable.crossover_rad_s, 5.0, 1e-9);
    EXPECT_NEAR(*unstable.phase_margin_deg, 180.0 - 90.0 - 5.0 * 180.0 / pi + 360.0, 1e-7);
    EXPECT_NEAR(*unstable.lower_phase_crossover_rad_s, pi / 2, 1e-9);
    EXPECT_NEAR(*unstable.gain_margin_lower_db, -20.0 * std::log10(5.0 / (pi / 2)), 1e-8);
    EXPECT_NEAR(*unstable.upper_phase_crossover_rad_s, pi / 2 + 2 * pi, 1e-9);
    EXPECT_NEAR(*unstable.gain_margin_upper_db, 20.0 * std::log10((pi / 2 + 2 * pi) / 5.0), 1e-8);
    EXPECT_FALSE(unstable.nyquist.stable);
    EXPECT_GT(unstable.nyquist.unstable_closed_loop_poles, 0);
  }
}

// 1/(s^2 + 1) has its poles at ±j: refused in one line that names the rule.
TEST(PlantLoop, PolesOnTheImaginaryAxisAwayFromTheOriginAreRefused) {
  const TransferFunction plant{{{1.0, 0.0}}, {{1.0, 2.0}, {1.0, 0.0}}, 0.0};
  try {
    analyze_plant_loop(fopid(1, 0.5, 0.1, 1, 1), plant, 0.01);
    FAIL() << "no refusal";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("a pole on the stability boundary other than s = 0"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // check_plant_analysable, which a tuning calls before its search, says the same without a loop.
  EXPECT_THROW(check_plant_analysable(plant, 0.01), InputError);
  EXPECT_NO_THROW(check_plant_analysable(tank(), 0.01));
}

// e^{-s}/(s + 1) under Kp + Ki/s + Kd s^0.9: at high frequency |L(jω)| → Kd ω^{-0.1}. With Kd = 1
// it is 10^{-0.3} = 0.501 > 1/2 at ω = 1e3, the top of the last decade the band may take (three
// decades above 1/L = 1): the stability is not decided, and the margins are those of the band up
// to 1e3/L. With Kd = 0.3 the gain is about 1 at ω = 1 (the first decade fails) and below 1/2 from
// ω = 10 on: decided, on the band up to 100 × 10.
TEST(PlantLoop, AGainFallingBelowOneHalfOnlyFarBeyondTheDelayLeavesStabilityUndecided) {
  const TransferFunction plant{{{1.0, 0.0}}, {{1.0, 1.0}, {1.0, 0.0}}, 1.0};
  const PlantLoopAnalysis slow = analyze_plant_loop(fopid(1, 1, 1, 1, 0.9), plant, 0.01, false);
  EXPECT_FALSE(slow.stability_decided);
  EXPECT_FALSE(slow.continuous.nyquist.stable);
  EXPECT_EQ(slow.band_high_rad_s, 1e3);
  EXPECT_GT(std::pow(1e3, -0.1), 0.5);  // the premise: the gain above 1/2 at the last allowed top
  const PlantLoopAnalysis fast = analyze_plant_loop(fopid(1, 1, 0.3, 1, 0.9), plant, 0.01, false);
  EXPECT_TRUE(fast.stability_decided);
  EXPECT_TRUE(fast.continuous.nyquist.stable);
  EXPECT_EQ(fast.band_high_rad_s, 1e3);
}

}  // namespace
}  // namespace fopid
