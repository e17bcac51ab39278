// The transfer-function loop (docs/plants.md) against closed forms — first-order and eighth-order
// lags, the Mittag-Leffler response of 1/(s^1/2 + 1), a load step under PI, a saturated
// integrator, a second-order loop's overshoot and settling — with the method's order measured;
// the dead time as an exact delay; lock-step batches equal to single runs bit for bit; the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "fopid/control/siso_controller.hpp"
#include "fopid/model/plant_expression.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {
namespace {

SisoPlant plant_of(const std::string& expression, std::optional<double> low = std::nullopt,
                   std::optional<double> high = std::nullopt) {
  SisoPlant p;
  p.transfer = parse_transfer_function(expression, "test plant");
  p.limits = {low, high};
  return p;
}

CompiledSisoScenario compiled(const SisoPlant& plant, SisoTask task, double horizon_s, std::size_t steps) {
  return CompiledSisoScenario(make_siso_scenario(plant, task, horizon_s, horizon_s / static_cast<double>(steps)));
}

SisoOptions options_of(SisoControllerForm form = SisoControllerForm::fopid, std::optional<double> filter = std::nullopt) {
  SisoOptions o;
  o.controller = {form, filter};
  return o;
}

// log2 of the error ratio from `steps` to 2·`steps`, and the error at 2·`steps`.
struct Convergence {
  double order, finest_error;
};
Convergence convergence(const std::function<double(std::size_t)>& error, std::size_t steps) {
  const double coarse = std::fabs(error(steps)), fine = std::fabs(error(2 * steps));
  return {std::log2(coarse / fine), fine};
}

// ∫_0^H f(√t) dt = ∫_0^√H 2u f(u) du by Simpson's rule on 20 000 intervals (f smooth in u).
double integral_in_root_time(const std::function<double(double)>& f, double horizon) {
  const int n = 20000;
  const double top = std::sqrt(horizon), du = top / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double u = i * du;
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * 2.0 * u * f(u);
  }
  return sum * du / 3.0;
}

TEST(SisoSimulate, ProportionalControlOfAFirstOrderLagConvergesAtSecondOrder) {
  // e = a + b e^{−ct}: a = 1/(1+K), b = K/(1+K), c = 1 + K.
  const double K = 3.0, H = 5.0, a = 1 / (1 + K), b = K / (1 + K), c = 1 + K;
  const double iae = a * H + b * (1 - std::exp(-c * H)) / c;
  const double ise = a * a * H + 2 * a * b * (1 - std::exp(-c * H)) / c + b * b * (1 - std::exp(-2 * c * H)) / (2 * c);
  const SisoPlant plant = plant_of("1/(s+1)");
  const auto run = [&](std::size_t steps) {
    return simulate_siso(compiled(plant, SisoTask::setpoint, H, steps), {K, 0, 0, 1, 1}, options_of()).metrics;
  };
  const Convergence c_iae = convergence([&](std::size_t n) { return run(n).iae - iae; }, 400);
  EXPECT_NEAR(c_iae.order, 2.0, 0.05);
  const Convergence c_ise = convergence([&](std::size_t n) { return run(n).ise - ise; }, 400);
  EXPECT_NEAR(c_ise.order, 2.0, 0.1);
  const SisoMetrics m = run(4000);
  EXPECT_NEAR(m.iae / iae, 1.0, 1e-6);
  EXPECT_NEAR(m.effort / (K * K * ise), 1.0, 1e-5);  // u = K e
  EXPECT_EQ(m.overshoot_percent, 0.0);
  EXPECT_FALSE(m.settling_time_s);  // the steady error 1/4 stays outside the 2 % band
  EXPECT_NEAR(m.final_error, a, 1e-6);
}

TEST(SisoSimulate, HalfOrderLagMatchesTheMittagLefflerClosedForm) {
  // P control of 1/(s^1/2 + 1): e = 1/3 + (2/3) E_1/2(−3√t), E_1/2(−x) = e^{x²} erfc(x).
  const double Kp = 2.0, H = 10.0;
  const double iae = H / 3 + 2.0 / 3.0 * integral_in_root_time([](double u) { return std::exp(9 * u * u) * std::erfc(3 * u); }, H);
  const SisoPlant plant = plant_of("1/(s^0.5+1)");
  const auto error = [&](std::size_t steps) {
    return simulate_siso(compiled(plant, SisoTask::setpoint, H, steps), {Kp, 0, 0, 1, 1}, options_of()).metrics.iae - iae;
  };
  const Convergence c = convergence(error, 500);
  EXPECT_NEAR(c.order, 2.0, 0.1);
  EXPECT_LT(std::fabs(error(4000)) / iae, 1e-9);
}

TEST(SisoSimulate, AnEighthOrderLagIsFactoredAndItsStepResponseExact) {
  // No controller (all gains 0), a load step: y is the plant's step response 1 − e^{−t} Σ_{k<8} t^k/k!.
  const SisoPlant plant = plant_of("1/(s+1)^8");
  const double H = 160.0;
  const CompiledSisoScenario scenario = compiled(plant, SisoTask::load, H, 4000);
  EXPECT_EQ(scenario.sections().size(), 4u);
  SisoOptions options = options_of();
  options.record_trace = true;
  const SisoResult r = simulate_siso(scenario, {0, 0, 0, 1, 1}, options);
  const auto exact = [](double t) {
    double term = 1.0, sum = 0.0;
    for (int k = 0; k < 8; ++k) {
      sum += term;
      term *= t / (k + 1);
    }
    return 1.0 - std::exp(-t) * sum;
  };
  double iae = H;  // ∫ y = H − Σ_k (1 − e^{−H} Σ_{j≤k} H^j/j!)
  for (int k = 0; k < 8; ++k) {
    double term = 1.0, sum = 0.0;
    for (int j = 0; j <= k; ++j, term *= H / j) sum += term;
    iae -= 1.0 - std::exp(-H) * sum;
  }
  EXPECT_NEAR(r.metrics.iae / iae, 1.0, 1e-7);
  for (std::size_t n : {100u, 200u, 400u, 1000u}) EXPECT_NEAR(-r.trace[n].e, exact(r.trace[n].t), 1e-4) << n;
}

TEST(SisoSimulate, TheDeadTimeIsAnExactDelayOfTheSamples) {
  SisoOptions options = options_of();
  options.record_trace = true;
  // Direct sums: the online FFT convolution's blocks are aligned to the sample index, so a shifted
  // signal rounds differently there (by ~1e-15).
  options.fast_convolution = false;
  for (const std::string g : {"1/(s+1)", "1/(2*s^0.5+1)", "1/(s+1)^3"}) {
    const SisoResult free = simulate_siso(compiled(plant_of(g), SisoTask::load, 20.0, 2000), {0, 0, 0, 1, 1}, options);
    const SisoResult delayed =
        simulate_siso(compiled(plant_of(g + "*exp(-0.5*s)"), SisoTask::load, 20.0, 2000), {0, 0, 0, 1, 1}, options);
    const std::size_t m = 50;  // 0.5 s of 0.01 s
    for (std::size_t n = 0; n < m; ++n) EXPECT_EQ(delayed.trace[n].y, 0.0) << g << " " << n;
    for (std::size_t n = m + 1; n < delayed.trace.size(); ++n) ASSERT_EQ(delayed.trace[n].y, free.trace[n - m].y) << g << " " << n;
    // At n = m the plant sees the step's mean (1/2), so its output is half the right limit.
    EXPECT_EQ(2.0 * delayed.trace[m].y, free.trace[0].y) << g;
  }
}

TEST(SisoSimulate, ALoadStepUnderPIMatchesTheClosedForm) {
  // Y = 1/(s² + 3s + 1) for G = 1/(s+1), C = 2 + 1/s: y = (e^{r1 t} − e^{r2 t})/(r1 − r2) >= 0.
  const double H = 30.0, r1 = (-3 + std::sqrt(5.0)) / 2, r2 = (-3 - std::sqrt(5.0)) / 2;
  const double iae = ((std::exp(r1 * H) - 1) / r1 - (std::exp(r2 * H) - 1) / r2) / (r1 - r2);
  const SisoPlant plant = plant_of("1/(s+1)");
  const auto error = [&](std::size_t steps) {
    return simulate_siso(compiled(plant, SisoTask::load, H, steps), {2, 1, 0, 1, 1}, options_of()).metrics.iae - iae;
  };
  EXPECT_NEAR(convergence(error, 500).order, 2.0, 0.05);
  EXPECT_LT(std::fabs(error(4000)) / iae, 1e-6);
}

TEST(SisoSimulate, ASaturatedIntegratorFollowsItsPiecewiseClosedForm) {
  // G = 1/s, u = sat(4 e) in [−1, 1]: y = t until y = 3/4, then 1 − e^{−4(t − 3/4)}/4.
  const double H = 5.0;
  const double iae = (0.75 - 0.75 * 0.75 / 2) + 0.0625 * (1 - std::exp(-4 * (H - 0.75)));
  const SisoPlant plant = plant_of("1/s", -1.0, 1.0);
  SisoOptions options = options_of();
  options.record_trace = true;
  const SisoResult r = simulate_siso(compiled(plant, SisoTask::setpoint, H, 4001), {4, 0, 0, 1, 1}, options);
  EXPECT_NEAR(r.metrics.iae / iae, 1.0, 5e-6);
  EXPECT_EQ(r.metrics.max_abs_input, 1.0);
  for (const SisoTraceRow& row : r.trace) ASSERT_LE(std::fabs(row.u), 1.0);
  EXPECT_EQ(r.trace[0].u, 1.0);  // 4 e(0⁺) = 4, clipped
  const auto error = [&](std::size_t steps) {
    return simulate_siso(compiled(plant, SisoTask::setpoint, H, steps), {4, 0, 0, 1, 1}, options_of()).metrics.iae - iae;
  };
  EXPECT_GT(convergence(error, 333).order, 1.8);  // 3/4 off the grid: the kink costs no order
}

TEST(SisoSimulate, ALimitThatNeverBindsChangesNothing) {
  const ParameterVector g{1.2, 0.9, 0.5, 0.9, 0.6};
  const SisoResult free = simulate_siso(compiled(plant_of("exp(-0.5*s)/(2*s^0.7+1)"), SisoTask::setpoint, 20, 2000), g, options_of());
  const SisoResult limited =
      simulate_siso(compiled(plant_of("exp(-0.5*s)/(2*s^0.7+1)", -1e6, 1e6), SisoTask::setpoint, 20, 2000), g, options_of());
  EXPECT_EQ(free.metrics.iae, limited.metrics.iae);
  EXPECT_EQ(free.metrics.effort, limited.metrics.effort);
}

// Every metric (their JSON compares the doubles exactly) and the whole trace, bit for bit.
void expect_same(const SisoResult& a, const SisoResult& b, const std::string& what) {
  EXPECT_EQ(siso_metrics_to_json(a.metrics, a.cost), siso_metrics_to_json(b.metrics, b.cost)) << what;
  ASSERT_EQ(a.trace.size(), b.trace.size()) << what;
  if (!a.trace.empty()) {
    EXPECT_EQ(std::memcmp(a.trace.data(), b.trace.data(), a.trace.size() * sizeof(SisoTraceRow)), 0) << what;
  }
}

struct BatchCase {
  std::string plant;
  std::optional<double> low, high;
  SisoTask task;
  SisoControllerForm form;
  std::optional<double> filter;
  ParameterVector base;
  bool diverges;  // with Kp = 50 (a limited loop stays bounded)
};

// Every configuration of the lanes: dead time or the algebraic step, whole and fractional plants,
// both forms, the filter, limits; 11 candidates (groups of 8 and 3), one of which diverges.
TEST(SisoSimulate, BatchesEqualSingleRunsBitForBit) {
  const std::vector<BatchCase> cases = {
      {"exp(-1*s)/(s+1)", {}, {}, SisoTask::setpoint, SisoControllerForm::fopid, {}, {0.6, 0.5, 0.3, 0.9, 0.7}, true},
      {"66.16*exp(-1.93*s)/(12.72*s^0.5+1)", {}, {}, SisoTask::load, SisoControllerForm::fopid, {},
       {-0.002934, 0.0103, 0.05335, 0.9, 0.5}, true},
      {"1/(0.8*s^2.2+0.5*s^0.9+1)", -5.0, 8.0, SisoTask::setpoint, SisoControllerForm::fopid, {}, {20.5, 0.5, 3.7343, 1, 1.15}, false},
      {"1/(s+1)^3", -2.0, 3.0, SisoTask::setpoint, SisoControllerForm::fopid, 0.05, {2.72, 0.985, 1.72, 1, 1}, false},
      {"(2*s^0.5+1)/(s+1)^2", {}, {}, SisoTask::load, SisoControllerForm::fopid_series, {}, {1.4, 1.0, 0.4, 1.1, 10}, false},
      {"(s+2)/(s^2+0.5*s+4)", {}, {}, SisoTask::setpoint, SisoControllerForm::fopid_series, {}, {0.5, 1.0, 0.2, 1, 5}, false},
  };
  for (const bool fast : {true, false}) {
  for (const BatchCase& c : cases) {
    // 15 s in about 600 steps (made L/m by the default rule, so that every dead time is whole).
    SisoScenario s = make_siso_scenario(plant_of(c.plant, c.low, c.high), c.task, 15.0);
    s.timing.sample_time_s *= 4000.0 / 600.0;
    if (s.plant.transfer.delay_s > 0) s.timing.sample_time_s = s.plant.transfer.delay_s / std::ceil(s.plant.transfer.delay_s / s.timing.sample_time_s);
    s.timing.steps = static_cast<std::size_t>(std::ceil(15.0 / s.timing.sample_time_s));
    const CompiledSisoScenario scenario(s);
    SisoOptions options = options_of(c.form, c.filter);
    options.record_trace = true;
    options.fast_convolution = fast;
    std::vector<ParameterVector> gains;
    for (int i = 0; i < 11; ++i) {
      ParameterVector g = c.base;
      g[0] *= 1.0 + 0.05 * i;
      g[2] *= 1.0 - 0.03 * i;
      gains.push_back(g);
    }
    gains[6][0] = 50.0;
    std::vector<SisoResult> batch(gains.size());
    simulate_siso_batch(scenario, gains, options, batch);
    for (std::size_t i = 0; i < gains.size(); ++i) {
      expect_same(batch[i], simulate_siso(scenario, gains[i], options), c.plant + " candidate " + std::to_string(i));
    }
    EXPECT_EQ(batch[6].metrics.diverged, c.diverges) << c.plant;
    // A group of 4 lanes too (the batch of 11 used 8 and 4).
    std::vector<SisoResult> small(3);
    simulate_siso_batch(scenario, std::span<const ParameterVector>(gains.data() + 1, 3), options, small);
    for (std::size_t i = 0; i < 3; ++i) expect_same(small[i], batch[i + 1], c.plant + " of 3");
  }
  }
}

// The online FFT convolution computes the direct sums' values to rounding (amplified by the loop:
// ~1e-11 relative on the IAE of these loops).
TEST(SisoSimulate, TheFastConvolutionAgreesWithTheDirectSums) {
  for (const auto& [plant, form, g] : std::vector<std::tuple<std::string, SisoControllerForm, ParameterVector>>{
           {"exp(-1*s)/(s+1)", SisoControllerForm::fopid, {0.6, 0.5, 0.3, 0.9, 0.7}},
           {"66.16*exp(-1.93*s)/(12.72*s^0.5+1)", SisoControllerForm::fopid, {-0.002934, 0.0103, 0.05335, 0.9, 0.5}},
           {"1/(0.8*s^2.2+0.5*s^0.9+1)", SisoControllerForm::fopid_series, {4.0, 2.0, 0.3, 1.15, 8}}}) {
    const CompiledSisoScenario scenario(make_siso_scenario(plant_of(plant), SisoTask::setpoint, 30.0));
    SisoOptions fast = options_of(form), direct = options_of(form);
    direct.fast_convolution = false;
    const SisoMetrics a = simulate_siso(scenario, g, fast).metrics, b = simulate_siso(scenario, g, direct).metrics;
    EXPECT_NEAR(a.iae / b.iae, 1.0, 1e-10) << plant;
    EXPECT_NEAR(a.effort / b.effort, 1.0, 1e-10) << plant;
  }
}

TEST(SisoSimulate, ADivergedRunIsChargedTheCapFromWhereItStopped) {
  const CompiledSisoScenario scenario = compiled(plant_of("exp(-1*s)/(s+1)"), SisoTask::setpoint, 40.0, 4000);
  SisoOptions options = options_of();
  options.error_cap = 10.0;
  const SisoMetrics m = simulate_siso(scenario, {30, 0, 0, 1, 1}, options).metrics;
  ASSERT_TRUE(m.diverged);
  const double h = 0.01, t = static_cast<double>(m.diverged_at_step) * h;
  EXPECT_GT(m.diverged_at_step, 100);  // nothing moves before the dead time
  EXPECT_NEAR(m.iae, 10.0 * (40.0 - t), 10.0 * t + 0.1);  // the cap over the rest, plus |e| <= cap before
  EXPECT_GE(m.iae, 10.0 * (40.0 - t - h / 2));
  EXPECT_EQ(m.final_error, 10.0);
  EXPECT_FALSE(m.overshoot_percent);
  EXPECT_FALSE(m.settling_time_s);
}

TEST(SisoSimulate, OvershootAndSettlingOfASecondOrderLoop) {
  // 1/(s(s+1)) under Kp = 4: s² + s + 4, ζ = 1/4, ωn = 2: overshoot 100 exp(−πζ/√(1−ζ²)).
  const double zeta = 0.25, sigma = 0.5, wd = 2.0 * std::sqrt(1 - zeta * zeta);
  const double overshoot = 100.0 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  const auto e = [&](double t) { return std::exp(-sigma * t) * (std::cos(wd * t) + sigma / wd * std::sin(wd * t)); };
  // The last crossing of |e| = 0.02: scan back from the horizon, then bisect.
  double t = 20.0;
  while (std::fabs(e(t)) <= 0.02) t -= 1e-3;
  double lo = t, hi = t + 1e-3;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::fabs(e(mid)) > 0.02 ? lo : hi) = mid;
  }
  const SisoPlant plant = plant_of("1/(s*(s+1))");
  const SisoScenario scenario = make_siso_scenario(plant, SisoTask::setpoint);
  ASSERT_EQ(scenario.timing.steps, 4000u);
  ASSERT_EQ(scenario.timing.sample_time_s, 20.0 / 4000);  // τ = 1 s
  const SisoMetrics m = simulate_siso(CompiledSisoScenario(scenario), {4, 0, 0, 1, 1}, options_of()).metrics;
  EXPECT_NEAR(*m.overshoot_percent, overshoot, 5e-3);  // the sampled peak, and the quadrature's O(h²)
  EXPECT_NEAR(*m.settling_time_s, lo, 5e-4);           // a tenth of a step
  EXPECT_NEAR(m.peak_abs_error, 1.0, 1e-4);  // e(0⁺) = 1: the overshoot is smaller
  EXPECT_EQ(m.peak_time_s, 0.0);
}

// A fractional polynomial of order 4 with an 8-fold root (in s^1/2) is one difference equation:
// its rounding still leaves the IAE's digits (docs/plants.md, the exponent rule).
TEST(SisoSimulate, AFourthOrderFractionalPolynomialKeepsItsDigits) {
  const SisoPlant plant = plant_of("1/(s^0.5+1)^8");
  const double coarse = simulate_siso(compiled(plant, SisoTask::setpoint, 160.0, 4000), {0.5, 0.2, 0, 1, 1}, options_of()).metrics.iae;
  const double fine = simulate_siso(compiled(plant, SisoTask::setpoint, 160.0, 16000), {0.5, 0.2, 0, 1, 1}, options_of()).metrics.iae;
  EXPECT_NEAR(coarse / fine, 1.0, 1e-5);
}

// The tank's response starts like t^1/2: the observed order falls from 2 towards 1.5.
TEST(SisoSimulate, TheFluidTanksOrderFallsTowardsOneAndAHalf) {
  const SisoPlant plant = plant_of("66.16*exp(-1.93*s)/(12.72*s^0.5+1)");
  const SisoScenario base = make_siso_scenario(plant, SisoTask::setpoint, 300.0);
  std::vector<double> iae;
  for (std::size_t f : {1u, 2u, 4u, 8u}) {
    SisoScenario s = base;
    s.timing.sample_time_s /= static_cast<double>(f);
    s.timing.steps *= f;
    iae.push_back(simulate_siso(CompiledSisoScenario(s), {-0.002934, 0.0103, 0.05335, 0.9, 0.5}, options_of()).metrics.iae);
  }
  std::vector<double> orders;
  for (std::size_t i = 0; i + 2 < iae.size(); ++i) orders.push_back(std::log2((iae[i] - iae[i + 1]) / (iae[i + 1] - iae[i + 2])));
  std::printf("fluid tank: IAE %.10f %.10f %.10f %.10f, orders %.2f %.2f\n", iae[0], iae[1], iae[2], iae[3], orders[0], orders[1]);
  EXPECT_GT(orders[1], 1.3);
  EXPECT_LT(orders[1], orders[0]);
  EXPECT_LT(std::fabs(iae[0] / iae[3] - 1.0), 2e-5);  // the default step's error
}

TEST(SisoSimulate, TheSeriesFormWithoutDerivativeIsTheParallelPI) {
  const CompiledSisoScenario scenario = compiled(plant_of("exp(-0.5*s)/(s^2+2*s+1)"), SisoTask::setpoint, 30.0, 3000);
  const double series = simulate_siso(scenario, {1.5, 2.0, 0.0, 1.3, 10}, options_of(SisoControllerForm::fopid_series)).metrics.iae;
  const double parallel = simulate_siso(scenario, {1.5, 0.75, 0.0, 1.0, 0.5}, options_of()).metrics.iae;
  EXPECT_NEAR(series / parallel, 1.0, 1e-12);
}

TEST(SisoSimulate, TheDiscreteControllerAloneGivesTheSimulatorsControls) {
  SisoOptions options = options_of(SisoControllerForm::fopid_series);
  options.record_trace = true;
  options.fast_convolution = false;  // the controller's own sums, in its order
  const CompiledSisoScenario scenario = compiled(plant_of("exp(-0.2*s)/(s^0.8+1)"), SisoTask::setpoint, 10.0, 1000);
  const ParameterVector g{1.4, 1.0, 0.4, 1.1, 10};
  const SisoResult r = simulate_siso(scenario, g, options);
  DiscreteSisoController controller({options.controller, g}, scenario.sample_time_s(), scenario.samples());
  for (std::size_t n = 0; n < r.trace.size(); ++n) {
    const double jump = n == 0 ? 0.5 : 1.0;  // the trace holds right limits
    ASSERT_EQ(controller.step(jump * r.trace[n].e), jump * r.trace[n].u) << n;
  }
}

TEST(SisoSimulate, TheStepsAreSampledAsTheMeanOfTheirJump) {
  const CompiledSisoScenario setpoint = compiled(plant_of("1/(s+1)"), SisoTask::setpoint, 1.0, 10);
  EXPECT_EQ(setpoint.reference(0), 0.5);
  EXPECT_EQ(setpoint.reference(1), 1.0);
  EXPECT_EQ(setpoint.load(0), 0.0);
  const CompiledSisoScenario load = compiled(plant_of("1/(s+1)"), SisoTask::load, 1.0, 10);
  EXPECT_EQ(load.load(0), 0.5);
  EXPECT_EQ(load.load(7), 1.0);
  EXPECT_EQ(load.reference(3), 0.0);
}

TEST(SisoGrid, TheTimeScaleOfThePlant) {
  EXPECT_EQ(plant_time_scale_s(parse_transfer_function("2*exp(-0.5*s)/(2*s+1)", "g")), 2.5);
  EXPECT_EQ(plant_time_scale_s(parse_transfer_function("1/(s+1)^3", "g")), 3.0);  // max(3, √3, 1)
  EXPECT_NEAR(plant_time_scale_s(parse_transfer_function("66.16*exp(-1.93*s)/(12.72*s^0.5+1)", "g")), 12.72 * 12.72 + 1.93, 1e-12);
  EXPECT_NEAR(plant_time_scale_s(parse_transfer_function("1.0263/(s*(0.71*s+1))", "g")), 0.71, 1e-15);
  EXPECT_EQ(plant_time_scale_s(parse_transfer_function("2*exp(-0.3*s)", "g")), 0.3);
  EXPECT_EQ(plant_time_scale_s(parse_transfer_function("2", "g")), 1.0);
  EXPECT_EQ(plant_time_scale_s(parse_transfer_function("1/s", "g")), 1.0);
  EXPECT_EQ(plant_time_scale_s(parse_transfer_function("exp(-2*s)/s", "g")), 2.0);
}

TEST(SisoGrid, DefaultsAndOverrides) {
  const TransferFunction fopdt = parse_transfer_function("exp(-s)/(s+1)", "g");
  SisoTiming t = siso_timing(fopdt);
  EXPECT_EQ(t.sample_time_s, 0.01);  // 40 s / 4000, 100 steps a dead time
  EXPECT_EQ(t.steps, 4000u);
  const TransferFunction tank = parse_transfer_function("66.16*exp(-1.93*s)/(12.72*s^0.5+1)", "g");
  t = siso_timing(tank);
  const double horizon = 20.0 * (12.72 * 12.72 + 1.93);
  EXPECT_NEAR(t.sample_time_s, 1.93 / 3, 1e-15);  // horizon/4000 = 0.82 s, so 3 steps a dead time
  EXPECT_EQ(t.steps, static_cast<std::size_t>(std::ceil(horizon / (1.93 / 3))));
  EXPECT_GE(t.horizon_s(), horizon);
  const TransferFunction lag = parse_transfer_function("exp(-0.25*s)/(s+1)", "g");
  t = siso_timing(lag, 10.0);
  EXPECT_EQ(t.sample_time_s, 0.0025);
  EXPECT_EQ(t.steps, 4000u);
  t = siso_timing(lag, std::nullopt, 0.05);
  EXPECT_EQ(t.steps, 500u);  // 20 × 1.25 s
  t = siso_timing(lag, 10.0, 0.05);
  EXPECT_EQ(t.steps, 200u);
  const std::vector<std::pair<std::function<void()>, std::string>> refused = {
      {[&] { siso_timing(tank, std::nullopt, 0.3); }, "SisoTiming::sample_time_s = 0.3: the dead time 1.93 s must be a whole number of steps"},
      {[&] { siso_timing(lag, 10.01, 0.05); }, "SisoTiming::horizon_s = 10.01: must be a whole number of steps of SisoTiming::sample_time_s = 0.05"},
      {[&] { siso_timing(lag, -1.0); }, "SisoTiming::horizon_s = -1: must be a finite number > 0"},
      {[&] { siso_timing(lag, std::nullopt, 0.0); }, "SisoTiming::sample_time_s = 0: must be a finite number > 0"},
      {[&] { siso_timing(lag, 1000.0, 0.005); },
       "SisoTiming::horizon_s = 1000 and SisoTiming::sample_time_s = 0.005 give 200000 steps: must be at most 100000 (the full-memory sums cost "
       "the square of the steps)"},
  };
  for (const auto& [call, message] : refused) {
    try {
      call();
      ADD_FAILURE() << message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
}

TEST(SisoSimulate, BadInputIsRefused) {
  try {
    CompiledSisoScenario(make_siso_scenario(plant_of("1/(s-12)"), SisoTask::setpoint, 10.0, 0.125));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "plant scenario: SisoTiming::sample_time_s = 0.125: the discrete plant is singular (its "
                                     "denominator vanishes at s = 3/(2h) = 12, an unstable pole there): choose another step");
  }
  const CompiledSisoScenario scenario = compiled(plant_of("1/(s+1)"), SisoTask::setpoint, 1.0, 10);
  SisoOptions options = options_of();
  options.error_cap = 0.0;
  EXPECT_THROW(simulate_siso(scenario, {1, 1, 0, 1, 1}, options), InputError);
  try {
    simulate_siso(scenario, {1, 1, 0, 0, 1}, options_of());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "plant controller gains a = 0: must be in (0, 2]");
  }
  std::vector<SisoResult> one(1);
  const std::vector<ParameterVector> two(2, ParameterVector{1, 1, 0, 1, 1});
  EXPECT_THROW(simulate_siso_batch(scenario, two, options_of(), one), std::logic_error);
}

TEST(SisoSimulate, MetricsJsonNamesEveryValue) {
  const SisoResult r = simulate_siso(compiled(plant_of("exp(-0.5*s)/(s+1)"), SisoTask::load, 20.0, 400), {1, 1, 0, 1, 1}, options_of());
  const nlohmann::json j = siso_metrics_to_json(r.metrics, r.cost);
  for (const char* key : {"iae", "ise", "itae", "itse", "effort", "overshoot_percent", "settling_time_s", "peak_abs_error",
                          "peak_time_s", "final_error", "max_abs_input", "diverged", "diverged_at_step", "cost"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["overshoot_percent"].is_null());  // a load task has none
  EXPECT_EQ(j["cost"], r.metrics.iae);
}

}  // namespace
}  // namespace fopid
