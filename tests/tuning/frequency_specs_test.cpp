// Frequency-domain specifications (tuning/frequency_specs.hpp): residuals on loops whose answer is
// known in closed form, the published designs that meet them, and what is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fopid/model/plant_expression.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/frequency_specs.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using std::numbers::pi;

SisoController fopid(double kp, double ki, double kd, double a, double b) {
  return {{SisoControllerForm::fopid, std::nullopt}, {kp, ki, kd, a, b}};
}

TEST(FrequencySpecs, AProportionalIntegratorLoopHasItsClosedFormResiduals) {
  // L = Kp/s: |L(jω)| = Kp/ω, ∠L = −90° at every ω (a flat phase), T = Kp/(s + Kp), S = s/(s + Kp).
  const TransferFunction plant = parse_transfer_function("1/s", "test");
  FrequencySpecs specs{.crossover_rad_s = 2.0, .phase_margin_deg = 60.0, .flat_phase = true};
  specs.noise_rejection = FrequencyBound{10.0, -20.0};
  specs.disturbance_rejection = FrequencyBound{0.1, -30.0};
  const FrequencySpecResiduals r = frequency_spec_residuals(fopid(3.0, 0, 0, 1, 1), plant, specs);
  EXPECT_NEAR(r.magnitude, std::log(1.5), 1e-14);
  EXPECT_NEAR(r.phase_rad, pi / 6, 1e-14);  // −90° + 180° − 60°
  EXPECT_NEAR(r.slope_rad, 0.0, 1e-14);
  EXPECT_NEAR(r.noise_excess_db, 20 * std::log10(3.0 / std::hypot(10.0, 3.0)) + 20.0, 1e-12);
  EXPECT_NEAR(r.disturbance_excess_db, 20 * std::log10(0.1 / std::hypot(0.1, 3.0)) + 30.0, 1e-12);
  EXPECT_GT(frequency_spec_cost(r), kSpecInfeasible);  // both bounds broken
  EXPECT_NEAR(frequency_spec_cost(r), kSpecInfeasible + r.noise_excess_db + r.disturbance_excess_db, 1e-12);
  // Met at Kp = ωc with φm = 90°: every residual zero, the cost zero.
  specs.phase_margin_deg = 90.0;
  specs.noise_rejection.reset();
  specs.disturbance_rejection.reset();
  EXPECT_NEAR(frequency_spec_cost(frequency_spec_residuals(fopid(2.0, 0, 0, 1, 1), plant, specs)), 0.0, 1e-14);
}

TEST(FrequencySpecs, TheSlopeIsTheDerivativeOfThePhaseInLnOmega) {
  const TransferFunction plant = parse_transfer_function("exp(-0.3*s)/(s*(0.71*s+1))", "test");
  const SisoController c = fopid(2.0, 0.5, 0.8, 1.1, 0.7);
  const FrequencySpecs specs{.crossover_rad_s = 1.7, .phase_margin_deg = 50.0, .flat_phase = true};
  const auto phase = [&](double w) { return std::arg(c.frequency_response(w) * plant.frequency_response(w)); };
  const double d = 1e-5, w = specs.crossover_rad_s;
  const double numeric = (phase(w * std::exp(d)) - phase(w * std::exp(-d))) / (2 * d);
  EXPECT_NEAR(frequency_spec_residuals(c, plant, specs).slope_rad, numeric, 1e-7);
}

TEST(FrequencySpecs, ThePublishedDesignsMeetTheirSpecifications) {
  // The fluid tank's FOPID (ωc 0.1, φm 60°, flat) and the servo's FOPD (Shang et al. 2016: ωc 2.51,
  // φm 83.9°, flat), within the rounding of their printed gains.
  const FrequencySpecResiduals tank = frequency_spec_residuals(
      fopid(-0.002934, 0.01030, 0.05335, 0.9, 0.5), parse_transfer_function("66.16*exp(-1.93*s)/(12.72*s^0.5+1)", "t"),
      {.crossover_rad_s = 0.1, .phase_margin_deg = 60.0, .flat_phase = true});
  EXPECT_LT(std::abs(tank.magnitude), 2e-3);
  EXPECT_LT(std::abs(tank.phase_rad), 2e-3);
  EXPECT_LT(std::abs(tank.slope_rad), 2e-3);
  const FrequencySpecResiduals servo =
      frequency_spec_residuals(fopid(2.6992, 0, 2.6992 * 0.6192, 1, 0.9694), parse_transfer_function("1.0263/(s*(0.71*s+1))", "t"),
                               {.crossover_rad_s = 2.51, .phase_margin_deg = 83.9, .flat_phase = true});
  EXPECT_LT(std::abs(servo.magnitude), 1e-3);
  EXPECT_LT(std::abs(servo.phase_rad), 1e-3);
  EXPECT_LT(std::abs(servo.slope_rad), 1e-3);
  // The misprint of that paper's eq. (34), 0.6192 s^0.9694 + 2.6992, misses them badly.
  const FrequencySpecResiduals misprint =
      frequency_spec_residuals(fopid(2.6992, 0, 0.6192, 1, 0.9694), parse_transfer_function("1.0263/(s*(0.71*s+1))", "t"),
                               {.crossover_rad_s = 2.51, .phase_margin_deg = 83.9, .flat_phase = true});
  EXPECT_GT(std::abs(misprint.magnitude), 0.1);
}

TEST(FrequencySpecs, BadSpecificationsAreRefusedNamingTheFlag) {
  FrequencySpecs no_crossover;
  no_crossover.phase_margin_deg = 60;
  EXPECT_THAT([&] { no_crossover.validate(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("FrequencySpecs::crossover_rad_s = 0: must be a finite number > 0 rad/s")));
  FrequencySpecs too_much_margin;
  too_much_margin.crossover_rad_s = 1;
  too_much_margin.phase_margin_deg = 190;
  EXPECT_THAT([&] { too_much_margin.validate(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("FrequencySpecs::phase_margin_deg = 190: must lie in (0, 180) degrees")));
  EXPECT_THAT([] { parse_frequency_bound("10", "--noise-rejection"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--noise-rejection = \"10\": expected W:A_dB")));
  const FrequencyBound b = parse_frequency_bound(" 10 : -20 ", "--noise-rejection");
  EXPECT_EQ(b.omega_rad_s, 10.0);
  EXPECT_EQ(b.limit_db, -20.0);
}

}  // namespace
}  // namespace fopid
