// The Nyquist count against the closed loop's characteristic roots, found independently.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

#include "analysis/loop_test_support.hpp"
#include "fopid/analysis/loop_margins.hpp"
#include "fopid/analysis/nyquist.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid {
namespace {

using loop_test::polynomial_roots;
using std::numbers::pi;

int count_roots(const std::vector<std::complex<double>>& roots, bool (*unstable)(std::complex<double>)) {
  int n = 0;
  for (const auto& r : roots) n += unstable(r) ? 1 : 0;
  return n;
}

// Integer PID, continuous: s³ + Kd s² + Kp s + Ki = 0; Routh: stable iff Kp Kd > Ki.
TEST(Nyquist, ContinuousIntegerPidAgreesWithTheCharacteristicRoots) {
  const std::vector<Gains> cases{{6, 2, 3, 1, 1}, {1, 2, 1, 1, 1}, {0.5, 4, 0.3, 1, 1}, {20, 5, 10, 1, 1},
                                 {4, 0, 1, 1, 1}, {1, 10, 0.01, 1, 1}};
  int stable = 0;
  for (const Gains& g : cases) {
    const int rhp = count_roots(polynomial_roots({1.0, g.Kd, g.Kp, g.Ki}), [](std::complex<double> s) { return s.real() > 0; });
    const NyquistResult n = nyquist_stability(OpenLoop(g, LoopDomain::continuous, 0.1));
    EXPECT_EQ(n.unstable_closed_loop_poles, rhp) << to_string(g);
    EXPECT_EQ(n.stable, rhp == 0) << to_string(g);
    EXPECT_EQ(rhp == 0, g.Kp * g.Kd > g.Ki) << to_string(g);  // Routh, as a check of the check
    EXPECT_FALSE(n.marginal);
    stable += n.stable ? 1 : 0;
  }
  EXPECT_EQ(stable, 3);
}

TEST(Nyquist, AKnownUnstablePidIsFlaggedUnstable) {
  // Kp Kd = 1 < Ki = 2: two closed-loop poles in the right half-plane.
  const Gains g{1, 2, 1, 1, 1};
  const NyquistResult n = nyquist_stability(OpenLoop(g, LoopDomain::continuous, 0.1));
  EXPECT_FALSE(n.stable);
  EXPECT_EQ(n.unstable_closed_loop_poles, 2);
  const auto roots = polynomial_roots({1.0, g.Kd, g.Kp, g.Ki});
  EXPECT_EQ(count_roots(roots, [](std::complex<double> s) { return s.real() > 0; }), 2);
}

TEST(Nyquist, PolesOnTheImaginaryAxisAreMarginal) {
  // Kp Kd = Ki: s³ + s² + 2 s + 2 = (s + 1)(s² + 2), poles ±j√2.
  const NyquistResult n = nyquist_stability(OpenLoop({2, 2, 1, 1, 1}, LoopDomain::continuous, 0.1));
  EXPECT_TRUE(n.marginal);
  EXPECT_FALSE(n.stable);
  // Proportional action alone on a double integrator: s² + Kp, poles ±j√Kp.
  EXPECT_TRUE(nyquist_stability(OpenLoop({3, 0, 0, 1, 1}, LoopDomain::continuous, 0.1)).marginal);
}

TEST(Nyquist, NoGainAtZeroFrequencyLeavesTheOriginUncontrolled) {
  const NyquistResult n = nyquist_stability(OpenLoop({0, 0, 3, 1, 0.7}, LoopDomain::continuous, 0.1));
  EXPECT_TRUE(n.uncontrolled_origin);
  EXPECT_FALSE(n.stable);
}

// Commensurate orders: with a = b = 1/2 and λ = s^{1/2}, s^{5/2} (1 + L) = λ⁵ + Kd λ² + Kp λ + Ki.
// The principal sheet is |arg λ| < π/2 and its right half-plane |arg λ| ≤ π/4; with a = 3/4,
// b = 1/4 and λ = s^{1/4}: λ¹¹ + Kd λ⁴ + Kp λ³ + Ki, right half-plane |arg λ| ≤ π/8.
TEST(Nyquist, FractionalContinuousAgreesWithTheCommensurateRoots) {
  const std::vector<Gains> gain_sets{{5.7632, 0.005596, 3.296, 0, 0}, {1, 5, 0.1, 0, 0},  {20, 5, 10, 0, 0},
                                     {0.2, 3, 0.5, 0, 0},               {3, 0.5, 6, 0, 0}, {0.05, 0.01, 4, 0, 0}};
  int stable = 0, unstable = 0;
  for (Gains g : gain_sets) {
    for (const auto& [a, b, power, polynomial] :
         {std::tuple{0.5, 0.5, 2.0, std::vector<double>{1, 0, 0, g.Kd, g.Kp, g.Ki}},
          std::tuple{0.75, 0.25, 4.0, std::vector<double>{1, 0, 0, 0, 0, 0, 0, g.Kd, g.Kp, 0, 0, g.Ki}}}) {
      g.a = a;
      g.b = b;
      int rhp = 0;
      for (const auto& lambda : polynomial_roots(polynomial)) {
        const double angle = std::fabs(std::arg(lambda));
        ASSERT_GT(std::fabs(angle - pi / (2 * power)), 1e-3) << "a root on the boundary: pick other gains";
        rhp += angle < pi / (2 * power) ? 1 : 0;
      }
      const NyquistResult n = nyquist_stability(OpenLoop(g, LoopDomain::continuous, 0.1));
      EXPECT_EQ(n.unstable_closed_loop_poles, rhp) << to_string(g);
      (rhp == 0 ? stable : unstable) += 1;
    }
  }
  EXPECT_GT(stable, 0);
  EXPECT_GT(unstable, 0);
}

TEST(Nyquist, DiscreteIntegerPidAgreesWithTheCharacteristicRoots) {
  const std::vector<std::pair<Gains, double>> cases{
      {{6, 0.2, 3, 1, 1}, 0.1},  {{6, 2, 3, 1, 1}, 0.1},  {{20, 5, 10, 1, 1}, 0.1}, {{20, 5, 10, 1, 1}, 0.05},
      {{1, 2, 1, 1, 1}, 0.1},    {{5, 1, 25, 1, 1}, 0.1}, {{100, 1, 1, 1, 1}, 0.1}, {{5.7, 0.05, 3.3, 1, 1}, 0.5}};
  int stable = 0;
  for (const auto& [g, T0] : cases) {
    const auto roots = polynomial_roots(loop_test::discrete_pid_polynomial(g, T0));
    const int outside = count_roots(roots, [](std::complex<double> z) { return std::abs(z) > 1; });
    const NyquistResult n = nyquist_stability(OpenLoop(g, LoopDomain::discrete, T0));
    EXPECT_EQ(n.unstable_closed_loop_poles, outside) << to_string(g) << ", T0 " << T0;
    EXPECT_EQ(n.stable, outside == 0) << to_string(g) << ", T0 " << T0;
    stable += n.stable ? 1 : 0;
  }
  EXPECT_GE(stable, 2);
  EXPECT_LE(stable, 6);
}

// The gain margins are where the Nyquist verdict flips, and the time domain agrees: the
// idealised discrete loop (fractional, full-memory GL) decays just inside the margin and grows
// just outside it.
TEST(Nyquist, DiscreteGainMarginsBoundStabilityInTheTimeDomainToo) {
  const Gains paper = paper_optimal_gains();
  const double T0 = 0.1;
  const LoopMargins m = loop_margins(OpenLoop(paper, LoopDomain::discrete, T0));
  ASSERT_TRUE(m.nyquist.stable);
  ASSERT_TRUE(m.gain_margin_upper_db && m.gain_margin_lower_db);
  const double upper = std::pow(10.0, *m.gain_margin_upper_db / 20);
  const double lower = std::pow(10.0, *m.gain_margin_lower_db / 20);
  EXPECT_GT(upper, 1.0);
  EXPECT_LT(lower, 1.0);
  for (const auto& [factor, stable] : {std::pair{0.97 * upper, true}, std::pair{1.03 * upper, false},
                                       std::pair{1.03 * lower, true}, std::pair{0.97 * lower, false}}) {
    const Gains g = loop_test::scaled(paper, factor);
    EXPECT_EQ(nyquist_stability(OpenLoop(g, LoopDomain::discrete, T0)).stable, stable) << factor;
  }
  // The upper crossover's mode is fast (a few rad/s): 200 s show it.
  EXPECT_LT(loop_test::envelope_growth(loop_test::scaled(paper, 0.9 * upper), T0, 2000), 1.0);
  EXPECT_GT(loop_test::envelope_growth(loop_test::scaled(paper, 1.1 * upper), T0, 2000), 1.0);
}

// Random fractional gains over the paper's box: the Nyquist verdict on the discrete loop is the
// time domain's (decay or growth of the idealised loop over 400 s).
TEST(Nyquist, DiscreteFractionalVerdictMatchesTheTimeDomainForRandomGains) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int stable = 0, unstable = 0;
  for (int i = 0; i < 60; ++i) {
    const Gains g{20 * unit(rng), 5 * unit(rng), 10 * unit(rng), unit(rng), unit(rng)};
    const NyquistResult n = nyquist_stability(OpenLoop(g, LoopDomain::discrete, 0.1));
    const double growth = loop_test::envelope_growth(g, 0.1, 4000);
    EXPECT_EQ(n.stable, growth < 1.0) << to_string(g) << ": growth " << growth;
    (n.stable ? stable : unstable) += 1;
  }
  EXPECT_GT(stable, 10);
  EXPECT_GT(unstable, 10);
}

TEST(Nyquist, RefusesBadSettings) {
  const OpenLoop loop(paper_optimal_gains(), LoopDomain::discrete, 0.1);
  LoopAnalysisSettings s;
  s.band_low_rad_s = 0;
  EXPECT_THROW(nyquist_stability(loop, s), InputError);
  s.band_low_rad_s = 40;  // above π/T0
  EXPECT_THROW(nyquist_stability(loop, s), InputError);
  s = {};
  s.points_per_decade = 5;
  EXPECT_THROW(nyquist_stability(loop, s), InputError);
  s = {};
  s.band_high_rad_s = 1e-7;
  EXPECT_THROW(nyquist_stability(OpenLoop(paper_optimal_gains(), LoopDomain::continuous, 0.1), s), InputError);
  EXPECT_THROW(OpenLoop({1, 1, 1, 2.5, 1}, LoopDomain::continuous, 0.1), InputError);
  EXPECT_THROW(OpenLoop({1, 1, 1, 1, 1}, LoopDomain::discrete, 0), InputError);
}

// All gains 0: L = 0 on the whole contour, where its argument is undefined. The sweep must not
// halve every step to its limit (2^40 samples each, which ran out of memory before): the loop is
// the uncorrected double integrator, marginal and not stable, with no crossover.
TEST(Nyquist, ZeroGainsAreMarginalAndAnalysedAtOnce) {
  for (const LoopDomain domain : {LoopDomain::continuous, LoopDomain::discrete}) {
    const OpenLoop zero({0, 0, 0, 0.5, 0.5}, domain, 0.1);
    const NyquistResult n = nyquist_stability(zero);
    EXPECT_TRUE(n.marginal);
    EXPECT_FALSE(n.stable);
    EXPECT_TRUE(n.uncontrolled_origin);
    const LoopMargins m = loop_margins(zero);
    EXPECT_FALSE(m.crossover_rad_s.has_value());
    EXPECT_FALSE(m.phase_margin_deg.has_value());
    EXPECT_FALSE(m.nyquist.stable);
  }
}

}  // namespace
}  // namespace fopid
