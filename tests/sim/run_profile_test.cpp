// A run's profile (run_profile.hpp): the demand before the torque limit, the saturated samples, the
// settled window and its largest position error, on hand-made traces and on the simulator's own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/run_profile.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid {
namespace {

TraceRow row(double t, double e_x, double e_y, double demand_right, double demand_left) {
  TraceRow r{};
  r.t = t;
  r.e_x = e_x;
  r.e_y = e_y;
  r.tau_R_demand = demand_right;
  r.tau_L_demand = demand_left;
  return r;
}

TEST(RunProfile, SettleTimeIsHalfTheHorizonAtMost) {
  Scenario s = builtin_scenario("line");  // 60 s
  EXPECT_EQ(settle_time_of(s, 20.0), 20.0);
  EXPECT_EQ(settle_time_of(s, 45.0), 30.0);
  s.horizon_s = 12.0;
  EXPECT_EQ(settle_time_of(s, 20.0), 6.0);
}

TEST(RunProfile, MeasuresDemandSaturationAndTheSettledError) {
  Scenario s = builtin_scenario("line");
  s.horizon_s = 0.5;  // 5 samples; settled from 0.25 s
  SimResult run;
  run.trace = {row(0.0, 0.1, 0.0, 2.0, -3.0), row(0.1, 0.03, 0.04, 0.6, 0.1), row(0.2, 0.0, 0.2, 0.5, 0.0),
               row(0.3, 0.006, 0.008, -0.2, 0.4), row(0.4, 0.0, 0.0, 0.1, 0.1)};
  const RunProfile p = profile_run(s, run, 20.0, 0.5);
  EXPECT_EQ(p.scenario, "line");
  EXPECT_EQ(p.settle_time_s, 0.25);
  EXPECT_EQ(p.samples, 5u);
  EXPECT_EQ(p.samples_run, 5u);
  EXPECT_EQ(p.peak_demand_N_m, 3.0);
  EXPECT_EQ(p.settled_peak_demand_N_m, 0.4);        // samples at 0.3 and 0.4 s
  EXPECT_EQ(p.saturated_samples, 2u);               // 3 N m and 0.6 N m; 0.5 is at the limit, not over
  EXPECT_DOUBLE_EQ(p.saturated_fraction(), 0.4);
  EXPECT_DOUBLE_EQ(p.settled_error_m, 0.01);        // hypot(0.006, 0.008), not the 0.2 before 0.25 s
  EXPECT_FALSE(p.diverged);
  // Without a limit nothing saturates.
  EXPECT_EQ(profile_run(s, run, 20.0, std::nullopt).saturated_samples, 0u);
}

TEST(RunProfile, ADivergedRunIsMeasuredOverWhatItRan) {
  Scenario s = builtin_scenario("line");
  s.horizon_s = 0.5;
  SimResult run;
  run.metrics.diverged = true;
  run.metrics.diverged_at_sample = 2;
  run.trace = {row(0.0, 1, 0, 5, 5), row(0.1, 2, 0, 0.7, 0.7)};
  const RunProfile p = profile_run(s, run, 20.0, 1.0);
  EXPECT_TRUE(p.diverged);
  EXPECT_EQ(p.samples_run, 2u);
  EXPECT_DOUBLE_EQ(p.saturated_fraction(), 0.2);  // one of the scenario's 5 samples
  EXPECT_EQ(p.settled_error_m, 0.0);              // nothing ran after 0.25 s
  SimResult untraced;
  EXPECT_THROW(profile_run(s, untraced, 20.0, 1.0), std::logic_error);
}

// The simulator's trace records the law's torques before the clip: with no limit they are the
// applied ones, bit for bit; with a limit the applied ones are the demand clipped, and up to the
// first clip the limited run is the free one, so its demand is the free run's torque.
TEST(RunProfile, TheTraceRecordsTheDemandBeforeTheLimit) {
  for (const ControlStructure law : {ControlStructure::paper, ControlStructure::offset_point}) {
    Scenario free_robot = builtin_scenario("circle");
    SimOptions options;
    options.controller.structure = law;
    options.record_trace = true;
    const Gains gains = law == ControlStructure::paper ? paper_optimal_gains() : Gains{4, 0.5, 4, 0.9, 0.8};
    const SimResult free = simulate(CompiledScenario(free_robot), gains, options);
    for (const TraceRow& r : free.trace) {
      ASSERT_EQ(r.tau_R_demand, r.tau_R);
      ASSERT_EQ(r.tau_L_demand, r.tau_L);
    }
    Scenario limited_robot = free_robot;
    limited_robot.robot.tau_max_N_m = 0.3;
    const SimResult limited = simulate(CompiledScenario(limited_robot), gains, options);
    ASSERT_EQ(limited.trace.size(), free.trace.size());
    bool clipped = false;
    std::size_t compared = 0;
    for (std::size_t k = 0; k < limited.trace.size(); ++k) {
      const TraceRow& r = limited.trace[k];
      EXPECT_EQ(r.tau_R, std::clamp(r.tau_R_demand, -0.3, 0.3)) << k;
      EXPECT_EQ(r.tau_L, std::clamp(r.tau_L_demand, -0.3, 0.3)) << k;
      if (!clipped) {
        EXPECT_EQ(r.tau_R_demand, free.trace[k].tau_R) << k;
        ++compared;
      }
      clipped = clipped || std::abs(r.tau_R_demand) > 0.3 || std::abs(r.tau_L_demand) > 0.3;
    }
    EXPECT_TRUE(clipped) << "the start's kick should exceed 0.3 N m";
    EXPECT_GE(compared, 1u);
    const RunProfile p = profile_run(limited_robot, limited, 20.0, 0.3);
    EXPECT_GT(p.peak_demand_N_m, 0.3);
    EXPECT_GE(p.saturated_samples, 1u);
  }
}

// A robot that starts on a straight reference at its speed has nothing to correct: no demand but
// rounding's, no error, nothing saturated (the line's reference has no acceleration, and the
// paper's law and the offset point both command the reference's).
TEST(RunProfile, ARobotOnItsLineDemandsNothing) {
  for (const ControlStructure law : {ControlStructure::paper, ControlStructure::offset_point}) {
    Scenario s = builtin_scenario("line");
    s.start.x = 1.9;
    s.start.y = 0.9;
    s.start.theta = 0.0;
    s.start_speed_m_s = 0.1;
    s.robot.tau_max_N_m = 0.5;
    SimOptions options;
    options.controller.structure = law;
    options.record_trace = true;
    const SimResult run = simulate(CompiledScenario(s), Gains{4, 0.5, 4, 0.9, 0.8}, options);
    const RunProfile p = profile_run(s, run, 20.0, s.robot.tau_max_N_m);
    EXPECT_LT(p.peak_demand_N_m, 1e-12) << to_string(law);
    EXPECT_EQ(p.saturated_samples, 0u);
    EXPECT_LT(p.settled_error_m, 1e-12);
  }
}

}  // namespace
}  // namespace fopid
