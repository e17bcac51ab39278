// The long-horizon probe (docs/model.md §10): the envelope fit on signals of known growth, and the
// lateral mode of the paper's law (σ = m d v / I, erratum E8) against the offset point's.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fopid/analysis/probe.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/reference_values.hpp"

namespace fopid {
namespace {

struct Signal {
  std::vector<double> t, e;
};

// A e^{σ t} sin(ω t) sampled at 0.1 s for `horizon` seconds.
Signal oscillation(double sigma, double horizon, double omega = 0.7) {
  Signal s;
  for (int k = 0; k < static_cast<int>(horizon * 10); ++k) {
    const double t = 0.1 * k;
    s.t.push_back(t);
    s.e.push_back(1e-3 * std::exp(sigma * t) * std::sin(omega * t + 0.3));
  }
  return s;
}

TEST(EnvelopeFit, RecoversTheGrowthRateOfAnOscillation) {
  for (const double sigma : {-3e-3, -1e-4, 0.0, 5e-4, 1.8e-3}) {
    const Signal s = oscillation(sigma, 3600);
    const EnvelopeFit fit = fit_envelope_growth(s.t, s.e, 3600);
    ASSERT_TRUE(fit.growth_rate_per_s);
    EXPECT_NEAR(*fit.growth_rate_per_s, sigma, 1e-6) << sigma;
    EXPECT_EQ(fit.windows, 27u);
  }
}

TEST(EnvelopeFit, AFewOutlyingWindowsDoNotMoveIt) {
  Signal s = oscillation(1e-3, 3600);
  // Three windows with a spike 1000 times the envelope (a turn, a disturbance).
  for (const double at : {1000.0, 2000.0, 3500.0}) s.e[static_cast<std::size_t>(at * 10)] *= 1e3 * 1e3;
  const EnvelopeFit fit = fit_envelope_growth(s.t, s.e, 3600);
  ASSERT_TRUE(fit.growth_rate_per_s);
  EXPECT_NEAR(*fit.growth_rate_per_s, 1e-3, 5e-5);
}

// A pure exponential, 1e-3 e^{σ t}: each window's envelope is its last sample, so ln envelope is
// exactly linear in the mid times, every window lies on the Theil–Sen line, and the line's value
// at t = 0 is 1e-3 e^{σ (half a window less one sample)}: the windows of 100 s end 0.1 s short.
TEST(EnvelopeFit, TheFittedWindowsAndTheInterceptOfAnExponential) {
  for (const double sigma : {-2e-3, 1.8e-3}) {
    Signal s;
    for (int k = 0; k < 36000; ++k) {
      s.t.push_back(k / 10.0);  // the window boundaries, multiples of 100 s, exactly
      s.e.push_back(1e-3 * std::exp(sigma * s.t.back()));
    }
    const EnvelopeFit fit = fit_envelope_growth(s.t, s.e, 3600);
    ASSERT_TRUE(fit.growth_rate_per_s && fit.log_envelope_at_zero);
    ASSERT_EQ(fit.fitted.size(), 27u);
    EXPECT_EQ(fit.fitted.front().envelope_m, fit.first_envelope_m);
    EXPECT_EQ(fit.fitted.back().envelope_m, fit.last_envelope_m);
    EXPECT_NEAR(fit.fitted.front().mid_time_s, 950.0, 1e-9);  // the transient is the first 900 s
    for (const EnvelopeWindow& w : fit.fitted) {
      EXPECT_NEAR(std::exp(*fit.log_envelope_at_zero + *fit.growth_rate_per_s * w.mid_time_s) / w.envelope_m, 1.0, 1e-9);
    }
    // Decaying, the envelope of a window is its first sample, half a window before the middle.
    const double offset_s = sigma > 0 ? 50.0 - 0.1 : -50.0;
    EXPECT_NEAR(*fit.log_envelope_at_zero, std::log(1e-3) + sigma * offset_s, 1e-9) << sigma;
  }
}

TEST(EnvelopeFit, ATraceThatEndsInTheTransientHasNoFit) {
  const Signal s = oscillation(1e-3, 500);  // a run that diverged at 500 s of 3600
  EXPECT_FALSE(fit_envelope_growth(s.t, s.e, 3600).growth_rate_per_s);
}

// Rounding noise of an exact controller: 2.7e-15 m growing to 4.6e-15 m (σ = 2e-4 /s, twice the
// tolerance): below the noise floor, so the error counts as zero and the loop holds still.
TEST(EnvelopeFit, RoundingNoiseBelowTheFloorHoldsStill) {
  Signal s = oscillation(std::log(4.6 / 2.7) / 2700, 3600);
  for (double& e : s.e) e *= 2.7e-15 / 1e-3 / std::exp(std::log(4.6 / 2.7) / 2700 * 900);
  const EnvelopeFit fit = fit_envelope_growth(s.t, s.e, 3600);
  ASSERT_TRUE(fit.growth_rate_per_s);
  EXPECT_EQ(*fit.growth_rate_per_s, 0.0);
  EXPECT_EQ(fit.windows, 0u);
}

// A mode that starts below the floor and grows through it is fitted on the windows above it.
TEST(EnvelopeFit, AnErrorThatRisesThroughTheFloorIsFittedAboveIt) {
  Signal s = oscillation(5e-3, 3600);
  for (double& e : s.e) e *= 1e-12 / 1e-3;  // 1e-9 m (the floor) at about 1380 s
  const EnvelopeFit fit = fit_envelope_growth(s.t, s.e, 3600);
  ASSERT_TRUE(fit.growth_rate_per_s);
  EXPECT_NEAR(*fit.growth_rate_per_s, 5e-3, 1e-5);
  EXPECT_LT(fit.windows, 27u);
  EXPECT_GT(fit.windows, 15u);
  EXPECT_GE(fit.first_envelope_m, kProbeNoiseFloor_m);
}

// No control (all gains 0) on the circle diverges at 485.5 s, in the transient: no window is
// fitted, and the envelope is shown as it went, from the start's lateral error (0.1 m) to the
// largest one before the divergence, not "0 → 0".
TEST(Probe, ADivergedProbeShowsItsEnvelopeAsItWent) {
  const ProbeResult p = probe_scenario(builtin_scenario("circle"), Gains{0, 0, 0, 0.5, 0.5}, {}, {});
  ASSERT_TRUE(p.diverged);
  ASSERT_TRUE(p.diverged_at_s);
  EXPECT_NEAR(*p.diverged_at_s, 485.5, 0.05);
  EXPECT_EQ(p.windows_fitted, 0u);
  EXPECT_FALSE(p.stable);
  EXPECT_NEAR(p.first_envelope_m, 0.1, 1e-12);  // the start is 0.1 m across the reference's heading
  EXPECT_GT(p.last_envelope_m, 1.0);
  EXPECT_LE(p.last_envelope_m, 10.0);  // |e_lat| <= |e| <= e_cap until the divergence
}

TEST(ProbeSettings, RefusesHorizonsOutOfRange) {
  const Scenario line = builtin_scenario("line");
  for (const double h : {0.0, -5.0, 99.0, 1e6, std::nan(""), 3600.05}) {
    EXPECT_THROW((ProbeSettings{h}.validate(line)), InputError) << h;
  }
  EXPECT_NO_THROW((ProbeSettings{3600}.validate(line)));
  EXPECT_NEAR((ProbeSettings{3600}.stable_tolerance_per_s()), std::numbers::ln2 / 7200, 1e-18);
}

TEST(Probe, ThePapersLineDriftsAtTheRateOfErratumE8) {
  // σ = m d v / I = 0.65 · 0.01 · 0.1 / 0.36 = 1.8056e-3 /s for the paper's gains, the nominal
  // optimum and a plain PID alike (issue 11: within 10 %; it is within 2 %).
  const Scenario line = builtin_scenario("line");
  const double predicted = 0.65 * 0.01 * 0.1 / 0.36;
  for (const Gains& g : {paper_optimal_gains(), Gains{20, 5, 9.51, 0, 0.672}, Gains{6, 0.2, 3, 1, 1}}) {
    const ProbeResult p = probe_scenario(line, g, {}, {});
    ASSERT_TRUE(p.growth_rate_per_s) << to_string(g);
    EXPECT_NEAR(*p.growth_rate_per_s, predicted, 0.02 * predicted) << to_string(g);
    EXPECT_FALSE(p.stable);
    ASSERT_TRUE(p.predicted_growth_rate_per_s);
    EXPECT_NEAR(*p.predicted_growth_rate_per_s, predicted, 1e-15);
    ASSERT_TRUE(p.doubling_time_s);
    EXPECT_NEAR(*p.doubling_time_s, std::numbers::ln2 / *p.growth_rate_per_s, 1e-9);
  }
}

TEST(Probe, TwiceTheSpeedDriftsTwiceAsFastAndNoOffsetHoldsStill) {
  Scenario fast = builtin_scenario("line");
  std::get<SegmentReference>(fast.reference).segments[0].v_m_s = 0.2;
  const ProbeResult p = probe_scenario(fast, paper_optimal_gains(), {}, {});
  ASSERT_TRUE(p.growth_rate_per_s);
  EXPECT_NEAR(*p.growth_rate_per_s, 2 * 0.65 * 0.01 * 0.1 / 0.36, 0.04 * 2 * 0.65 * 0.01 * 0.1 / 0.36);
  // d = 0: m d v ω vanishes and nothing grows; d < 0: the mode decays.
  Scenario centred = builtin_scenario("line");
  centred.robot.cg_offset_m = 0;
  const ProbeResult still = probe_scenario(centred, paper_optimal_gains(), {}, {});
  EXPECT_TRUE(still.stable);
  Scenario ahead = builtin_scenario("line");
  ahead.robot.cg_offset_m = -0.01;
  const ProbeResult decays = probe_scenario(ahead, paper_optimal_gains(), {}, {});
  ASSERT_TRUE(decays.growth_rate_per_s);
  EXPECT_LT(*decays.growth_rate_per_s, -1e-3);
  EXPECT_TRUE(decays.stable);
}

TEST(Probe, TheOffsetPointHoldsTheLineAndTheCircle) {
  SimOptions options;
  options.controller.structure = ControlStructure::offset_point;
  for (const std::string id : {"line", "circle"}) {
    const ProbeResult p = probe_scenario(builtin_scenario(id), Gains{4, 0.5, 4, 0.9, 0.8}, options, {});
    EXPECT_TRUE(p.stable) << id;
    EXPECT_FALSE(p.diverged) << id;
    EXPECT_FALSE(p.predicted_growth_rate_per_s) << id;  // the paper's structure only
    EXPECT_LT(p.last_envelope_m, 1e-6) << id;
  }
}

TEST(Stability, AnalysisRecordsTheIssuesFields) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  const StabilityAnalysis a = analyze_stability(scenarios, paper_optimal_gains(), {}, {}, true);
  const nlohmann::json j = stability_to_json(a);
  for (const char* domain : {"continuous", "discrete"}) {
    for (const char* key : {"crossover_rad_s", "phase_margin_deg", "gain_margin_upper_db", "gain_margin_lower_db",
                            "max_sensitivity", "phase_slope_deg_per_decade"}) {
      EXPECT_TRUE(j["margins"][domain].contains(key)) << domain << " " << key;
    }
  }
  ASSERT_EQ(j["probes"].size(), 1u);
  for (const char* key : {"scenario", "horizon_s", "growth_rate_per_s", "doubling_time_s", "stable",
                          "predicted_growth_rate_per_s"}) {
    EXPECT_TRUE(j["probes"][0].contains(key)) << key;
  }
  // docs/model.md §10's independent computation (testing_support's table).
  using testing_support::kPaperGainsMargins;
  testing_support::expect_reference_margins(*a.discrete.crossover_rad_s, *a.discrete.phase_margin_deg,
                                            a.discrete.max_sensitivity, kPaperGainsMargins.discrete, "discrete");
  testing_support::expect_reference_margins(*a.continuous.crossover_rad_s, *a.continuous.phase_margin_deg,
                                            a.continuous.max_sensitivity, kPaperGainsMargins.continuous,
                                            "continuous");
  // Scenarios with different sample times have no one discrete loop.
  Scenario other = builtin_scenario("circle");
  other.sample_time_s = 0.05;
  other.horizon_s = 63;
  EXPECT_THROW(common_sample_time({scenarios[0], other}, "x"), InputError);
}

}  // namespace
}  // namespace fopid
