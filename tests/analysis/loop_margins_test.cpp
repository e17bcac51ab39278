// Loop margins of the idealised channel (docs/model.md §10) against closed forms, an independent
// computation, a second numeric method (the kernel's own frequency response) and the continuous
// limit of the discrete loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "analysis/loop_test_support.hpp"
#include "support/reference_values.hpp"
#include "fopid/analysis/loop_margins.hpp"
#include "fopid/control/controller.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid {
namespace {

using std::numbers::pi;
constexpr double kDeg = 180.0 / pi;

LoopMargins margins(const Gains& g, LoopDomain domain, double T0 = 0.1) { return loop_margins(OpenLoop(g, domain, T0)); }

// PD on a double integrator: L = (Kd s + Kp)/s². |L| = 1 at ω² = (Kd² + √(Kd⁴ + 4 Kp²))/2,
// ∠L = −180° + atan(Kd ω/Kp) never reaches −180°, and |S|² = x²/((Kp − x)² + Kd² x) with x = ω²
// peaks at x = 2 Kp²/(2 Kp − Kd²).
TEST(LoopMargins, IntegerPdMatchesItsClosedForms) {
  const double Kp = 4, Kd = 1;
  const LoopMargins m = margins({Kp, 0, Kd, 1, 1}, LoopDomain::continuous);
  const double wc = std::sqrt((Kd * Kd + std::sqrt(Kd * Kd * Kd * Kd + 4 * Kp * Kp)) / 2);
  ASSERT_TRUE(m.crossover_rad_s && m.phase_margin_deg && m.phase_slope_deg_per_decade);
  EXPECT_NEAR(*m.crossover_rad_s, wc, 1e-12 * wc);
  const double x = Kd * wc / Kp;
  EXPECT_NEAR(*m.phase_margin_deg, kDeg * std::atan(x), 1e-9);
  EXPECT_NEAR(*m.phase_slope_deg_per_decade, kDeg * std::log(10.0) * x / (1 + x * x), 1e-9);
  EXPECT_FALSE(m.gain_margin_upper_db);
  EXPECT_FALSE(m.gain_margin_lower_db);
  const double peak = 2 * Kp * Kp / (2 * Kp - Kd * Kd);
  const double ms = std::sqrt(peak * peak / ((Kp - peak) * (Kp - peak) + Kd * Kd * peak));
  EXPECT_NEAR(m.max_sensitivity, ms, 1e-10 * ms);
  EXPECT_NEAR(m.max_sensitivity_rad_s, std::sqrt(peak), 1e-5 * std::sqrt(peak));
  EXPECT_TRUE(m.nyquist.stable);
}

// PID: L = (Kd s² + Kp s + Ki)/s³ = j N/ω³ on s = jω, N = Ki − Kd ω² + j Kp ω. Crossover:
// |N| = ω³, a cubic in x = ω²; PM = 270° + arg N (wrapped); one phase crossover,
// at Ki = Kd ω², where |L| = Kp Kd/Ki; slope of the phase d arg N/d ln ω = Kp ω (Ki + Kd ω²)/|N|².
TEST(LoopMargins, IntegerPidMatchesItsClosedForms) {
  for (const Gains g : {Gains{6, 2, 3, 1, 1}, Gains{1, 2, 1, 1, 1}, Gains{20, 5, 10, 1, 1}}) {
    const LoopMargins m = margins(g, LoopDomain::continuous);
    // x³ − Kd² x² + (2 Kd Ki − Kp²) x − Ki² = 0: its one positive root.
    double x = 0;
    for (const auto& r : loop_test::polynomial_roots({1, -g.Kd * g.Kd, 2 * g.Kd * g.Ki - g.Kp * g.Kp, -g.Ki * g.Ki})) {
      if (std::fabs(r.imag()) < 1e-9 && r.real() > 0) x = r.real();
    }
    const double wc = std::sqrt(x);
    const std::complex<double> N{g.Ki - g.Kd * x, g.Kp * wc};
    ASSERT_TRUE(m.crossover_rad_s) << to_string(g);
    EXPECT_NEAR(*m.crossover_rad_s, wc, 1e-10 * wc) << to_string(g);
    EXPECT_NEAR(*m.phase_margin_deg, std::remainder(270.0 + kDeg * std::arg(N), 360.0), 1e-8) << to_string(g);
    EXPECT_NEAR(*m.phase_slope_deg_per_decade, kDeg * std::log(10.0) * g.Kp * wc * (g.Ki + g.Kd * x) / std::norm(N), 1e-8);
    // The phase crossover, below ωc when the loop is stable (a lower margin < 0 dB), above it when
    // not (then PM < 0).
    const double w_pc = std::sqrt(g.Ki / g.Kd), gm = -20 * std::log10(g.Kp * g.Kd / g.Ki);
    const bool below = w_pc < wc;
    const auto& margin = below ? m.gain_margin_lower_db : m.gain_margin_upper_db;
    const auto& at = below ? m.lower_phase_crossover_rad_s : m.upper_phase_crossover_rad_s;
    ASSERT_TRUE(margin && at) << to_string(g);
    EXPECT_NEAR(*at, w_pc, 1e-10 * w_pc) << to_string(g);
    EXPECT_NEAR(*margin, gm, 1e-9) << to_string(g);
    EXPECT_FALSE(below ? m.gain_margin_upper_db : m.gain_margin_lower_db) << to_string(g);
    // Routh: stable iff Kp Kd > Ki, i.e. iff the crossover is below ωc, iff PM > 0.
    EXPECT_EQ(m.nyquist.stable, g.Kp * g.Kd > g.Ki) << to_string(g);
    EXPECT_EQ(m.nyquist.stable, below) << to_string(g);
    EXPECT_EQ(m.nyquist.stable, *m.phase_margin_deg > 0) << to_string(g);
    // Ms against a dense brute-force scan of |s³ / (s³ + Kd s² + Kp s + Ki)| over the band
    // (10⁻⁶ … 10⁶ rad/s; with a large Kd, |S| only tends to 1 from below at its top).
    double brute = 0;
    const double ratio = std::pow(10.0, 6e-6);
    double w = 1e-6;
    for (int i = 0; i <= 2000000; ++i, w *= ratio) {
      const std::complex<double> s{0, w};
      brute = std::max(brute, std::abs(s * s * s / (s * s * s + g.Kd * s * s + g.Kp * s + g.Ki)));
    }
    EXPECT_NEAR(m.max_sensitivity, brute, 1e-8 * brute) << to_string(g);
    EXPECT_GE(m.max_sensitivity, brute * (1 - 1e-12));
  }
}

// The bar of issue 11: figures from an independent computation (docs/model.md §10,
// tests/independent/loop_margins.py), to four digits at 1e-3.
TEST(LoopMargins, PaperAndNominalOptimumMatchTheIndependentComputation) {
  using testing_support::expect_reference_margins;
  std::vector<LoopMargins> all;
  for (const testing_support::ReferenceMargins* r : {&testing_support::kPaperGainsMargins,
                                                     &testing_support::kOptimumMargins,
                                                     &testing_support::kOffsetPointUntunedMargins}) {
    const LoopMargins rc = margins(r->gains, LoopDomain::continuous), rd = margins(r->gains, LoopDomain::discrete);
    expect_reference_margins(*rc.crossover_rad_s, *rc.phase_margin_deg, rc.max_sensitivity, r->continuous,
                             to_string(r->gains) + " continuous");
    expect_reference_margins(*rd.crossover_rad_s, *rd.phase_margin_deg, rd.max_sensitivity, r->discrete,
                             to_string(r->gains) + " discrete");
    all.push_back(rc);
    all.push_back(rd);
  }
  for (const LoopMargins& m : all) EXPECT_TRUE(m.nyquist.stable);
  const LoopMargins& c = all[0];
  const LoopMargins& d = all[1];
  // The paper's integral order 0.893 makes the loop conditionally stable: a phase crossover below
  // ωc (lower margin < 0 dB) and, in discrete time, the hold's delay adds one above it.
  EXPECT_LT(*c.gain_margin_lower_db, 0);
  EXPECT_LT(*d.gain_margin_lower_db, 0);
  EXPECT_GT(*d.gain_margin_upper_db, 0);
  EXPECT_GT(*d.upper_phase_crossover_rad_s, *d.crossover_rad_s);
}

// The discrete margins by a second numeric method (loop_test::kernel_loop_response: L(z) from the
// impulse responses of the controller's actual GL kernel and of the held double integrator, not
// from the closed forms (1 − z⁻¹)^α and T0²(z + 1)/(2(z − 1)²) that loop_margins evaluates):
// the crossover by bisection of |L| = 1, PM = 180° + ∠L there, Ms = max |1/(1 + L)| by a grid and
// golden-section refinement. Issue 11's bar is PM ±0.5°, crossover ±1 %, Ms ±3 %; the two methods
// agree far closer (measured: crossover within 3·10⁻⁵ relative, PM 4·10⁻⁴°, Ms 7·10⁻⁵ relative).
TEST(LoopMargins, DiscreteMarginsAgreeWithTheKernelsOwnFrequencyResponse) {
  const double T0 = 0.1, epsilon = 1e-3;
  for (const Gains& g : {paper_optimal_gains(), Gains{20, 5, 9.50682, 0, 0.67235}, Gains{4, 0.5, 4, 0.9, 0.8}}) {
    const std::vector<double> kernel = fused_gl_kernel(g, T0, 45000);
    const auto L = [&](double w) { return loop_test::kernel_loop_response(kernel, T0, w, epsilon); };
    const auto sensitivity = [&](double w) { return 1.0 / std::abs(1.0 + L(w)); };
    // A log grid over [0.1, 0.999 π/T0]: the last fall of |L| through 1 and the largest |S|.
    std::vector<double> grid;
    for (double w = 0.1; w < 0.999 * pi / T0; w *= 1.04) grid.push_back(w);
    std::vector<double> magnitude, s;
    for (const double w : grid) {
      const std::complex<double> l = L(w);
      magnitude.push_back(std::abs(l));
      s.push_back(1.0 / std::abs(1.0 + l));
    }
    std::size_t fall = 0;
    for (std::size_t i = 1; i < grid.size(); ++i) {
      if (magnitude[i - 1] >= 1.0 && magnitude[i] < 1.0) fall = i;
    }
    ASSERT_GT(fall, 0u) << to_string(g);
    double low = grid[fall - 1], high = grid[fall];
    for (int i = 0; i < 60; ++i) {
      const double mid = std::sqrt(low * high);
      (std::abs(L(mid)) >= 1.0 ? low : high) = mid;
    }
    const double crossover = std::sqrt(low * high);
    const double pm = std::remainder(180.0 + kDeg * std::arg(L(crossover)), 360.0);
    const std::size_t peak = static_cast<std::size_t>(std::max_element(s.begin(), s.end()) - s.begin());
    double a = grid[peak > 0 ? peak - 1 : 0], b = grid[std::min(peak + 1, grid.size() - 1)];
    const double golden = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 60; ++i) {
      const double c = b - golden * (b - a), d = a + golden * (b - a);
      if (sensitivity(c) > sensitivity(d)) {
        b = d;
      } else {
        a = c;
      }
    }
    const double ms = std::max(s[peak], sensitivity(0.5 * (a + b)));

    const LoopMargins m = margins(g, LoopDomain::discrete, T0);
    ASSERT_TRUE(m.crossover_rad_s && m.phase_margin_deg) << to_string(g);
    EXPECT_NEAR(*m.crossover_rad_s, crossover, 1e-4 * crossover) << to_string(g);
    EXPECT_NEAR(*m.phase_margin_deg, pm, 0.01) << to_string(g);
    EXPECT_NEAR(m.max_sensitivity, ms, 1e-3 * ms) << to_string(g);
  }
}

// The hold's delay (ωT0/2) and the GL operators' phase errors (α ωT0/2) vanish with T0: the
// discrete margins tend to the continuous ones, at first order.
TEST(LoopMargins, DiscreteTendsToContinuousAsTheSampleTimeShrinks) {
  for (const Gains& g : {paper_optimal_gains(), Gains{20, 5, 9.50682, 0, 0.67235}, Gains{6, 0.2, 3, 1, 1}}) {
    const LoopMargins c = margins(g, LoopDomain::continuous);
    std::vector<double> pm_gap, wc_gap, ms_gap;
    for (const double T0 : {1e-2, 1e-3, 1e-4}) {
      const LoopMargins d = margins(g, LoopDomain::discrete, T0);
      pm_gap.push_back(std::fabs(*d.phase_margin_deg - *c.phase_margin_deg));
      wc_gap.push_back(std::fabs(*d.crossover_rad_s / *c.crossover_rad_s - 1));
      ms_gap.push_back(std::fabs(d.max_sensitivity / c.max_sensitivity - 1));
      EXPECT_TRUE(d.nyquist.stable);
    }
    for (const auto* gap : {&pm_gap, &wc_gap, &ms_gap}) {
      EXPECT_LT((*gap)[1], (*gap)[0] / 5) << to_string(g);
      EXPECT_LT((*gap)[2], (*gap)[1] / 5) << to_string(g);
    }
    EXPECT_LT(pm_gap[2], 0.05) << to_string(g);
    EXPECT_LT(wc_gap[2], 1e-3) << to_string(g);
  }
}

TEST(LoopMargins, PhaseSlopeIsTheDerivativeOfTheContinuousPhase) {
  for (const LoopDomain domain : {LoopDomain::continuous, LoopDomain::discrete}) {
    for (const Gains& g : {paper_optimal_gains(), Gains{20, 5, 9.50682, 0, 0.67235}, Gains{1, 2, 0.5, 1.7, 1.4}}) {
      const OpenLoop loop(g, domain, 0.1);
      for (const double w : {0.01, 0.3, 3.0, 20.0}) {
        const double h = 1e-5;
        const auto pts = frequency_response(loop, w * std::exp(-h), w * std::exp(h), 2);
        const double dphase = (pts[1].phase_deg - pts[0].phase_deg) / (2 * h) * pi / 180;
        const double dmag = (std::log(pts[1].magnitude) - std::log(pts[0].magnitude)) / (2 * h);
        const std::complex<double> slope = loop.log_slope(w);
        EXPECT_NEAR(slope.imag(), dphase, 1e-6 * (1 + std::fabs(dphase))) << to_string(g) << " at " << w;
        EXPECT_NEAR(slope.real(), dmag, 1e-6 * (1 + std::fabs(dmag))) << to_string(g) << " at " << w;
      }
    }
  }
}

TEST(LoopMargins, FrequencyResponseIsConsistentWithTheMargins) {
  for (const LoopDomain domain : {LoopDomain::continuous, LoopDomain::discrete}) {
    const OpenLoop loop(paper_optimal_gains(), domain, 0.1);
    const LoopMargins m = loop_margins(loop);
    const double top = domain == LoopDomain::discrete ? pi / 0.1 : 1e3;
    const auto pts = frequency_response(loop, 1e-3, top, 2000);
    ASSERT_EQ(pts.size(), 2000u);
    EXPECT_DOUBLE_EQ(pts.front().omega_rad_s, 1e-3);
    EXPECT_DOUBLE_EQ(pts.back().omega_rad_s, top);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto& p = pts[i];
      const std::complex<double> L = loop.at_frequency(p.omega_rad_s);
      EXPECT_NEAR(p.real, L.real(), 1e-12 * std::abs(L));
      EXPECT_NEAR(p.imag, L.imag(), 1e-12 * std::abs(L));
      EXPECT_NEAR(p.magnitude, std::abs(L), 1e-12 * std::abs(L));
      EXPECT_NEAR(p.magnitude * std::cos(p.phase_deg / kDeg), p.real, 1e-9 * p.magnitude);
      EXPECT_NEAR(p.magnitude * std::sin(p.phase_deg / kDeg), p.imag, 1e-9 * p.magnitude);
      if (i > 0) {
        EXPECT_LT(std::fabs(p.phase_deg - pts[i - 1].phase_deg), 5.0) << "phase jumps at " << p.omega_rad_s;
      }
    }
    // At the band's bottom the integral term dominates C: the phase is −(2 + a) 90°.
    EXPECT_NEAR(frequency_response(loop, 1e-6, 1e-5, 2)[0].phase_deg, -(2 + 0.893) * 90, 1.0);
    // The phase at ωc is PM − 180° on the same branch.
    const auto at_crossover = frequency_response(loop, *m.crossover_rad_s, 2 * *m.crossover_rad_s, 2);
    EXPECT_NEAR(at_crossover[0].magnitude, 1.0, 1e-9);
    EXPECT_NEAR(at_crossover[0].phase_deg, *m.phase_margin_deg - 180, 1e-7);
    EXPECT_THROW(frequency_response(loop, 1e-9, 1, 10), InputError);
    EXPECT_THROW(frequency_response(loop, 1, 0.5, 10), InputError);
    EXPECT_THROW(frequency_response(loop, 0.1, 1, 1), InputError);
  }
  EXPECT_THROW(frequency_response(OpenLoop(paper_optimal_gains(), LoopDomain::discrete, 0.1), 1, 40, 10), InputError);
}

TEST(LoopMargins, DenserGridsChangeNothingThatMatters) {
  for (const LoopDomain domain : {LoopDomain::continuous, LoopDomain::discrete}) {
    const OpenLoop loop(paper_optimal_gains(), domain, 0.1);
    LoopAnalysisSettings coarse, fine;
    coarse.points_per_decade = 20;
    fine.points_per_decade = 2000;
    const LoopMargins a = loop_margins(loop, coarse), b = loop_margins(loop, fine);
    EXPECT_NEAR(*a.crossover_rad_s, *b.crossover_rad_s, 1e-12 * *b.crossover_rad_s);
    EXPECT_NEAR(*a.phase_margin_deg, *b.phase_margin_deg, 1e-9);
    EXPECT_NEAR(*a.gain_margin_lower_db, *b.gain_margin_lower_db, 1e-9);
    EXPECT_NEAR(a.max_sensitivity, b.max_sensitivity, 1e-9 * b.max_sensitivity);
    EXPECT_EQ(a.nyquist.stable, b.nyquist.stable);
  }
}

TEST(LoopMargins, JsonRecordHasTheIssuesFieldsWithNullForMissingMargins) {
  const nlohmann::json pd = margins_to_json(margins({4, 0, 1, 1, 1}, LoopDomain::continuous));
  for (const char* key : {"crossover_rad_s", "phase_margin_deg", "gain_margin_upper_db", "gain_margin_lower_db",
                          "max_sensitivity", "phase_slope_deg_per_decade"}) {
    EXPECT_TRUE(pd.contains(key)) << key;
  }
  EXPECT_TRUE(pd["gain_margin_upper_db"].is_null());
  EXPECT_TRUE(pd["gain_margin_lower_db"].is_null());
  EXPECT_TRUE(pd["stable"].get<bool>());
  EXPECT_EQ(pd["domain"], "continuous");
  const nlohmann::json d = margins_to_json(margins(paper_optimal_gains(), LoopDomain::discrete));
  EXPECT_TRUE(testing_support::near_reference(d["phase_margin_deg"].get<double>(),
                                              testing_support::kPaperGainsMargins.discrete.phase_margin_deg));
  EXPECT_TRUE(d["gain_margin_upper_db"].is_number());
  // A marginal loop: Ms is infinite, written as null.
  const LoopMargins marginal = margins({3, 0, 0, 1, 1}, LoopDomain::continuous);
  EXPECT_TRUE(std::isinf(marginal.max_sensitivity));
  EXPECT_TRUE(margins_to_json(marginal)["max_sensitivity"].is_null());
}

}  // namespace
}  // namespace fopid
