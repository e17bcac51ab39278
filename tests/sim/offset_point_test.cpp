// The offset-point controller (docs/model.md §9): exact linearisation, a hand-derived first sample,
// the lateral error and the heading on a 2000 s line, lanes, and the fast GL (gl_fft) agreeing
// with the direct sum.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fopid/control/control_structure.hpp"
#include "fopid/model/robot.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid {
namespace {

SimOptions offset_point(double lookahead_m = 0.2) {
  SimOptions options;
  options.controller.structure = ControlStructure::offset_point;
  options.controller.lookahead_m = lookahead_m;
  return options;
}

// docs/model.md §9's untuned gains.
const Gains kUntuned{4, 0.5, 4, 0.9, 0.8};

TEST(OffsetPoint, AccelerationOfThePointEqualsTheCommandUnderExactCancellation) {
  // The plant's v', ω' under the law's torques, put into P'' = d²/dt² (x + l cosθ, y + l sinθ):
  //   P_x'' = v' cosθ − v ω sinθ − l (ω' sinθ + ω² cosθ),  P_y'' = v' sinθ + v ω cosθ + l (ω' cosθ − ω² sinθ)
  // must give back the commanded (a_x, a_y) for any state and command.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> any(-2, 2), angle(-10, 10), length(0.02, 1);
  Robot robot;
  for (int trial = 0; trial < 1000; ++trial) {
    robot.cg_offset_m = 0.05 * any(rng);
    const double l = length(rng), theta = angle(rng), v = any(rng), omega = any(rng);
    const double ax = any(rng), ay = any(rng);
    const double c = std::cos(theta), s = std::sin(theta);
    const WheelTorques tau = offset_point_torque(robot, l, ax, ay, c, s, v, omega);
    const SpeedRates rates = speed_rates(robot, v, omega, tau);
    const double px = rates.v_dot * c - v * omega * s - l * (rates.omega_dot * s + omega * omega * c);
    const double py = rates.v_dot * s + v * omega * c + l * (rates.omega_dot * c - omega * omega * s);
    EXPECT_NEAR(px, ax, 1e-12 * (1 + std::abs(ax) + std::abs(v * omega) / l)) << trial;
    EXPECT_NEAR(py, ay, 1e-12 * (1 + std::abs(ay) + std::abs(v * omega) / l)) << trial;
  }
}

TEST(OffsetPoint, ReferenceAccelerationIsTheSecondDerivativeOfTheReferencePoint) {
  // P_d'' from q_d', q_d'' against a central difference of P_d on the lemniscate (θ_d varies).
  const Scenario lemniscate = builtin_scenario("lemniscate");
  const double l = 0.3, h = 1e-4;
  for (double t = 1.0; t < 49.0; t += 3.7) {
    const ReferencePoint r = evaluate_reference(lemniscate.reference, t);
    const ReferencePoint before = evaluate_reference(lemniscate.reference, t - h);
    const ReferencePoint after = evaluate_reference(lemniscate.reference, t + h);
    const OffsetPointReference p = offset_point_reference(r.q, r.dq, r.ddq, l);
    const OffsetPointReference pb = offset_point_reference(before.q, before.dq, before.ddq, l);
    const OffsetPointReference pa = offset_point_reference(after.q, after.dq, after.ddq, l);
    EXPECT_NEAR(p.ddx, (pa.x - 2 * p.x + pb.x) / (h * h), 1e-5) << t;
    EXPECT_NEAR(p.ddy, (pa.y - 2 * p.y + pb.y) / (h * h), 1e-5) << t;
  }
}

TEST(OffsetPoint, FirstSampleOfTheLineMatchesAHandDerivedCase) {
  // line: q_d(0) = (1.9, 0.9, 0), start (2, 1, π/6), v = ω = 0, l = 0.2, u = Kp e_P with Kp = 1:
  //   P_d = (2.1, 0.9), P = (2 + 0.2 cos 30°, 1 + 0.2 sin 30°), e_P = (−0.0732050808, −0.2);
  //   P_d'' = 0, so a = e_P; v'_cmd = cos30 a_x + sin30 a_y = −0.1633974596,
  //   ω'_cmd = (−sin30 a_x + cos30 a_y) / 0.2 = −0.6830127019;
  //   F = 0.65 v'_cmd, N = 0.36 ω'_cmd, τR,L = 0.0165 (F ± N / 0.105) = −0.040391442, 0.036886567.
  SimOptions options = offset_point();
  options.record_trace = true;
  const SimResult r = simulate(CompiledScenario(builtin_scenario("line")), Gains{1, 0, 0, 1, 1}, options);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_NEAR(r.trace[0].tau_R, -0.04039144203291535, 1e-15);
  EXPECT_NEAR(r.trace[0].tau_L, 0.03688656652403297, 1e-15);
  // The cost still counts c's pose error: e(0) = (−0.1, −0.1, −π/6).
  EXPECT_DOUBLE_EQ(r.trace[0].e_x, 1.9 - 2.0);
  EXPECT_DOUBLE_EQ(r.trace[0].e_theta, -std::numbers::pi / 6);
}

TEST(OffsetPoint, LateralErrorDecaysAndHeadingSettlesOnA2000sLine) {
  Scenario line = builtin_scenario("line");
  line.horizon_s = 2000;
  SimOptions options = offset_point();
  options.fractional.method = FractionalMethod::gl_fft;
  options.record_trace = true;
  const SimResult r = simulate(CompiledScenario(line), kUntuned, options);
  ASSERT_FALSE(r.metrics.diverged);
  ASSERT_EQ(r.trace.size(), 20000u);
  const auto largest = [&](double from_s, double to_s, auto value) {
    double m = 0;
    for (const TraceRow& row : r.trace) {
      if (row.t >= from_s && row.t < to_s) m = std::max(m, std::abs(value(row)));
    }
    return m;
  };
  const auto lateral = [](const TraceRow& row) { return row.e_y; };  // θ_d = 0
  const auto heading = [](const TraceRow& row) { return row.e_theta; };
  // The paper's law grows the lateral error to ~0.09 m by 2000 s (issue 11); this one decays.
  EXPECT_LT(largest(1500, 2000, lateral), 1e-6);
  // It decays from window to window (about e^{−0.0009 t}, docs/model.md §10's probe).
  EXPECT_LT(largest(1500, 2000, lateral), 0.1 * largest(200, 500, lateral));
  EXPECT_LT(largest(1500, 2000, lateral), largest(1000, 1500, lateral));
  EXPECT_LT(largest(1000, 1500, lateral), largest(500, 1000, lateral));
  EXPECT_LT(largest(1500, 2000, heading), 1e-6);
  // Along the line the point leads: c settles on the line, at the reference's position.
  EXPECT_LT(largest(1500, 2000, [](const TraceRow& row) { return row.e_x; }), 1e-6);
}

TEST(OffsetPoint, UntunedGainsCostWhatAnIndependentModelGives) {
  // docs/model.md §9: an implementation independent of the tool (full-memory GL, IAE) gives 15.79
  // for (4, 0.5, 4, 0.9, 0.8) at l = 0.2 m over the five scenarios (printed to four digits).
  double total = 0;
  for (const std::string& id : paper_scenario_ids()) {
    total += simulate(CompiledScenario(builtin_scenario(id)), kUntuned, offset_point()).cost;
  }
  EXPECT_NEAR(total, 15.79, 1e-3 * 15.79);
  // And at l = 0.05 m the same gains diverge on at least one scenario.
  bool diverged = false;
  for (const std::string& id : paper_scenario_ids()) {
    diverged = diverged || simulate(CompiledScenario(builtin_scenario(id)), kUntuned, offset_point(0.05)).metrics.diverged;
  }
  EXPECT_TRUE(diverged);
}

TEST(OffsetPoint, TheRecordedControllerRoundTrips) {
  const ControllerSettings s{ControlStructure::offset_point, 0.35};
  EXPECT_EQ(s.to_json(), (nlohmann::json{{"type", "offset_point"}, {"lookahead_m", 0.35}}));
  EXPECT_EQ(ControllerSettings::from_json(s.to_json(), "f.json"), s);
  EXPECT_THROW(ControllerSettings::from_json({{"type", "pid"}, {"lookahead_m", 0.2}}, "f.json"), InputError);
  EXPECT_THROW((ControllerSettings{ControlStructure::offset_point, 0.0}.validate()), InputError);
  EXPECT_THROW((ControllerSettings{ControlStructure::paper, std::nan("")}.validate()), InputError);
}

TEST(OffsetPoint, LanesEqualLoneRunsBitForBit) {
  const CompiledScenario s_shape(builtin_scenario("s_shape"));
  const std::vector<Gains> gains = {kUntuned, {2, 0.3, 3, 0.7, 0.5}, {8, 1, 6, 0.95, 0.6}, {1, 0, 1, 1, 1},
                                    {5, 0.1, 3, 0.9, 0.4}, {3, 2, 2, 0.5, 0.9}, {6, 0.2, 5, 0.8, 0.3},
                                    {4, 4, 9, 0.2, 0.7}, {10, 0.5, 8, 0.9, 0.8}};
  for (const FractionalMethod method : {FractionalMethod::gl, FractionalMethod::gl_fft, FractionalMethod::oustaloup}) {
    SimOptions options = offset_point(0.25);
    options.fractional.method = method;
    std::vector<SimResult> batch(gains.size());
    simulate_batch(s_shape, gains, options, batch);
    for (std::size_t i = 0; i < gains.size(); ++i) {
      EXPECT_EQ(batch[i].cost, simulate(s_shape, gains[i], options).cost) << i;
    }
  }
}

TEST(FastGl, CostsAgreeWithTheDirectSumTo1e12) {
  // gl_fft is the full-memory sum by FFT: only the rounding differs. Every scenario, both
  // structures, gains that converge and a set that diverges on some scenarios.
  const std::vector<Gains> gains = {paper_optimal_gains(), kUntuned, {20, 5, 9.51, 0, 0.672}, {1, 1, 1, 0.7, 0.1}};
  for (const ControlStructure structure : {ControlStructure::paper, ControlStructure::offset_point}) {
    for (const std::string& id : paper_scenario_ids()) {
      const CompiledScenario scenario(builtin_scenario(id));
      SimOptions direct;
      direct.controller.structure = structure;
      SimOptions fast = direct;
      fast.fractional.method = FractionalMethod::gl_fft;
      std::vector<SimResult> a(gains.size()), b(gains.size());
      simulate_batch(scenario, gains, direct, a);
      simulate_batch(scenario, gains, fast, b);
      for (std::size_t i = 0; i < gains.size(); ++i) {
        EXPECT_NEAR(b[i].cost, a[i].cost, 1e-12 * a[i].cost) << id << " " << to_string(gains[i]);
        EXPECT_EQ(b[i].metrics.diverged, a[i].metrics.diverged);
      }
    }
  }
}

}  // namespace
}  // namespace fopid
