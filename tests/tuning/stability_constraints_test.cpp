// Stability constraints in tuning (stability_constraints.hpp): the ceiling, the feasibility rule
// (infeasible after every feasible candidate, ranked by violation), ISRES's native constraints,
// and the record in the result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fopid/model/scenario.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizers/nlopt.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/sim/run_profile.hpp"
#include "fopid/tuning/stability_constraints.hpp"
#include "fopid/tuning/tuning.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "support/reference_values.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

const Gains kPid{6, 0.2, 3, 1, 1};  // discrete PM 42.7°, Ms 1.50 (docs/stability.md's margin table)

TEST(StabilityConstraints, TheCeilingIsTheCostOfARunDivergedAtItsFirstSample) {
  // IAE: 3 channels × T0 × e_cap × N = 3 × 0.1 × 10 × 600 on the line, and 630 samples on the circle.
  const std::vector<Scenario> scenarios = {builtin_scenario("line"), builtin_scenario("circle")};
  EXPECT_DOUBLE_EQ(cost_ceiling(scenarios, {}), 3 * 0.1 * 10 * 600 + 3 * 0.1 * 10 * 630);
  // No run costs more: a candidate that diverges at once costs exactly the ceiling.
  TuningProblem problem(scenarios, {}, paper_bounds(), 10, 1);
  const std::vector<SimResult> r = problem.simulate_all(Gains{20, 5, 10, 0, 0});
  EXPECT_LE(r[0].cost + r[1].cost, cost_ceiling(scenarios, {}));
}

TEST(StabilityConstraints, MarginConstraintsChargeTheViolationAboveTheCeiling) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  const double ceiling = cost_ceiling(scenarios, {});
  TuningProblem plain(scenarios, {}, paper_bounds(), 10, 1);
  TuningProblem constrained(scenarios, {}, paper_bounds(), 10, 1);
  StabilityConstraints c;
  c.min_phase_margin_deg = 20;
  c.max_sensitivity = 3;
  constrained.set_constraints(c);
  const ParameterVector paper = paper_optimal_gains().to_vector(), pid = kPid.to_vector();
  // The PID meets both: its cost is the unconstrained one, bit for bit.
  EXPECT_EQ(constrained.evaluate(pid), plain.evaluate(pid));
  // The paper's gains (discrete PM 5.80°, Ms 9.955) break both: ceiling + 1 + (20 − PM) + (Ms/3 − 1).
  const ConstraintCheck check = constrained.check(paper_optimal_gains());
  ASSERT_FALSE(check.met);
  const double pm = *check.margins.discrete.phase_margin_deg, ms = check.margins.discrete.max_sensitivity;
  EXPECT_TRUE(testing_support::near_reference(pm, testing_support::kPaperGainsMargins.discrete.phase_margin_deg));
  EXPECT_TRUE(testing_support::near_reference(ms, testing_support::kPaperGainsMargins.discrete.max_sensitivity));
  EXPECT_NEAR(check.violation, (20 - pm) + (ms / 3 - 1), 1e-12);
  EXPECT_DOUBLE_EQ(constrained.evaluate(paper), ceiling + 1 + check.violation);
  // ISRES's view of the latest point: g_PM = 20 − PM > 0, g_Ms = Ms − 3 > 0.
  std::vector<double> g(constrained.constraint_count());
  ASSERT_EQ(g.size(), 2u);
  ASSERT_TRUE(constrained.constraint_values(paper, g));
  EXPECT_DOUBLE_EQ(g[0], 20 - pm);
  EXPECT_DOUBLE_EQ(g[1], ms - 3);
  EXPECT_FALSE(constrained.constraint_values(pid, g));  // not in the latest batch
}

TEST(StabilityConstraints, RequireStableRunsTheProbes) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  StabilityConstraints c;
  c.require_stable = true;
  c.probe_horizon_s = 1000;
  // The paper's law drifts on the line for any gains (σ = m d v / I ≈ 1.8e-3 > 3.5e-4 = ln 2 / 2000).
  const ConstraintCheck drift = check_constraints(c, scenarios, kPid, {});
  ASSERT_EQ(drift.probes.size(), 1u);
  EXPECT_FALSE(drift.met);
  EXPECT_NEAR(drift.violation, (*drift.probes[0].growth_rate_per_s - drift.probes[0].tolerance_per_s) * 1000, 1e-12);
  SimOptions offset;
  offset.controller.structure = ControlStructure::offset_point;
  const ConstraintCheck holds = check_constraints(c, scenarios, Gains{4, 0.5, 4, 0.9, 0.8}, offset);
  EXPECT_TRUE(holds.met);
  EXPECT_EQ(holds.violation, 0.0);
  EXPECT_LT(holds.values[0], 0.0);
}

TEST(StabilityConstraints, BadBoundsAreRefused) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  for (const double pm : {0.0, -5.0, 91.0, std::nan("")}) {
    StabilityConstraints c;
    c.min_phase_margin_deg = pm;
    EXPECT_THROW(c.validate(scenarios), InputError) << pm;
  }
  for (const double ms : {1.0, 0.5, 1001.0, std::nan("")}) {
    StabilityConstraints c;
    c.max_sensitivity = ms;
    EXPECT_THROW(c.validate(scenarios), InputError) << ms;
  }
  StabilityConstraints c;
  c.require_stable = true;
  c.probe_horizon_s = 50;
  EXPECT_THROW(c.validate(scenarios), InputError);
}

// A constrained job: every optimiser ends on a point that meets the constraints (the PID start
// meets them, and nothing infeasible can beat a feasible point), bit-identical across threads.
// The margins are the loop's, whatever the horizon: the line cut to 12 s (a sixth of its cost).
TEST(StabilityConstraints, EveryOptimiserEndsFeasibleAndReproducibly) {
  for (const std::string optimizer : {"ea", "crs2", "isres", "esch"}) {
    TuneJob job;
    job.scenarios = testing_support::shortened_scenarios("line");
    job.run.budget = 120;
    job.run.initial = kPid.to_vector();
    job.optimizers = {optimizer};
    job.constraints.min_phase_margin_deg = 30;
    job.constraints.max_sensitivity = 2;
    job.threads = 1;
    const TuneOutcome one = run_tune_job(job);
    job.threads = 2;
    const TuneOutcome two = run_tune_job(job);
    ASSERT_EQ(one.runs.size(), 1u);
    const OptimizerRun& run = one.runs[0];
    EXPECT_TRUE(run.constraints.met) << optimizer;
    EXPECT_LT(run.result.best_cost, cost_ceiling(job.scenarios, job.simulation)) << optimizer;
    EXPECT_GE(*run.constraints.margins.discrete.phase_margin_deg, 30) << optimizer;
    EXPECT_LE(run.constraints.margins.discrete.max_sensitivity, 2) << optimizer;
    EXPECT_EQ(run.result.best_cost, two.runs[0].result.best_cost) << optimizer;
    EXPECT_EQ(run.result.best_point, two.runs[0].result.best_point) << optimizer;
  }
}

// --max-torque and --max-steady-error read the job's own nominal runs (their limit, their law): the
// violation is the relative excess of the largest settled demand and the largest settled error.
TEST(StabilityConstraints, TorqueAndSteadyErrorConstraintsChargeTheirRelativeExcess) {
  const std::vector<Scenario> scenarios = {builtin_scenario("circle"), builtin_scenario("line_disturbed")};
  const Gains gains = paper_optimal_gains();
  StabilityConstraints measure;
  measure.max_torque_N_m = 1e9;
  measure.max_steady_error_m = 1e9;
  const ConstraintCheck loose = check_constraints(measure, scenarios, gains, {});
  ASSERT_EQ(loose.runs.size(), 2u);
  EXPECT_TRUE(loose.met);
  double peak = 0.0, error = 0.0;
  for (const Scenario& s : scenarios) {
    SimOptions traced;
    traced.record_trace = true;
    const RunProfile p = profile_run(s, simulate(CompiledScenario(s), gains, traced), 20.0, std::nullopt);
    peak = std::max(peak, p.settled_peak_demand_N_m);
    error = std::max(error, p.settled_error_m);
  }
  EXPECT_EQ(loose.runs[0].settled_peak_demand_N_m, profile_run(scenarios[0], [&] {
              SimOptions traced;
              traced.record_trace = true;
              return simulate(CompiledScenario(scenarios[0]), gains, traced);
            }(), 20.0, std::nullopt).settled_peak_demand_N_m);
  StabilityConstraints c;
  c.max_torque_N_m = peak / 2;     // g = 2 − 1 = 1
  c.max_steady_error_m = error / 4;  // g = 4 − 1 = 3
  const ConstraintCheck tight = check_constraints(c, scenarios, gains, {});
  EXPECT_FALSE(tight.met);
  EXPECT_NEAR(tight.violation, 1.0 + 3.0, 1e-12);
  ASSERT_EQ(tight.values.size(), c.count());
  EXPECT_NEAR(tight.values[0], 1.0, 1e-12);
  EXPECT_NEAR(tight.values[1], 3.0, 1e-12);
  // Only the constraints given are recorded, so a job without them keeps its old identity.
  EXPECT_FALSE(StabilityConstraints{}.to_json().contains("max_torque_N_m"));
  EXPECT_EQ(c.to_json()["max_torque_N_m"], peak / 2);
  EXPECT_EQ(c.to_json()["settle_time_s"], 20.0);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    StabilityConstraints b;
    b.max_torque_N_m = bad;
    EXPECT_THROW(b.validate(scenarios), InputError);
    b = {};
    b.max_steady_error_m = bad;
    EXPECT_THROW(b.validate(scenarios), InputError);
  }
}

// A run that diverges breaks every run constraint, and a candidate that breaks a margin is not
// simulated: each run constraint then costs 10 a scenario.
TEST(StabilityConstraints, DivergedOrSkippedRunsAreCharged) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  StabilityConstraints c;
  c.max_torque_N_m = 1e9;
  c.max_steady_error_m = 1e9;
  const ConstraintCheck diverged = check_constraints(c, scenarios, paper_initial_gains(), {});  // diverges
  ASSERT_EQ(diverged.runs.size(), 1u);
  ASSERT_TRUE(diverged.runs[0].diverged);
  EXPECT_FALSE(diverged.met);
  // Each term's g is its measured excess (about −1 here) + 10, and the diverged scenario adds 10.
  EXPECT_NEAR(diverged.violation, 9.0 + 9.0 + 10.0, 0.01);
  c.min_phase_margin_deg = 30;
  const ConstraintCheck skipped = check_constraints(c, scenarios, paper_optimal_gains(), {});  // PM 5.8°
  EXPECT_TRUE(skipped.runs.empty());
  const double pm = *skipped.margins.discrete.phase_margin_deg;
  EXPECT_NEAR(skipped.violation, (30 - pm) + 2 * 10.0, 1e-12);
}

TEST(StabilityConstraints, IntegralTimeConstraintIsLogarithmic) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  StabilityConstraints c;
  c.max_integral_time_s = 60;
  EXPECT_TRUE(check_constraints(c, scenarios, kPid, {}).met);  // T_i = 6/0.2 + 0.2 = 30.2 s
  c.max_integral_time_s = 30.2 / 2;
  const ConstraintCheck half = check_constraints(c, scenarios, kPid, {});
  EXPECT_NEAR(half.violation, std::log(2.0), 1e-9);
  EXPECT_EQ(check_constraints(c, scenarios, Gains{6, 0, 3, 1, 1}, {}).violation, 1000.0);  // none
}

// In a tuning run a candidate whose cost is not below the best so far cannot become the best, so
// its probes are deferred: it keeps its cost. A fresh problem (best so far: none) probes it.
TEST(StabilityConstraints, ProbesAreDeferredForCandidatesThatCannotBecomeTheBest) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  SimOptions offset;
  offset.controller.structure = ControlStructure::offset_point;
  StabilityConstraints c;
  c.require_stable = true;
  c.probe_horizon_s = 400;
  const ParameterVector holds = Gains{4, 0.5, 4, 0.9, 0.8}.to_vector();
  const ParameterVector drifts = paper_optimal_gains().to_vector();  // diverges under the offset point
  TuningProblem plain(scenarios, offset, paper_bounds(), 10, 1);
  const double drift_cost = plain.evaluate(drifts);
  TuningProblem fresh(scenarios, offset, paper_bounds(), 10, 1);
  fresh.set_constraints(c);
  EXPECT_GT(fresh.evaluate(drifts), cost_ceiling(scenarios, offset));  // probed, and it diverges
  TuningProblem after_good(scenarios, offset, paper_bounds(), 10, 1);
  after_good.set_constraints(c);
  const double good = after_good.evaluate(holds);
  ASSERT_LT(good, drift_cost);
  EXPECT_EQ(after_good.evaluate(drifts), drift_cost);  // deferred: its own cost
  EXPECT_EQ(after_good.best_cost(), good);             // and the best point stays the probed one
  const ConstraintCheck final_check = after_good.check(paper_optimal_gains());
  EXPECT_FALSE(final_check.met);  // a check of its own always probes
  EXPECT_FALSE(final_check.probes.empty());
}

TEST(CliConstraints, TheResultRecordsTheConstraintsAndWhetherTheOptimumMeetsThem) {
  testing_support::TempDir dir;
  const auto r = testing_support::run_cli("--scenario line --budget 60 --quiet --initial 6,0.2,3,1,1 "
                                          "--min-phase-margin 30 --max-sensitivity 2 --out " + dir.file("c.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(testing_support::read_file(dir.file("c.json")));
  EXPECT_EQ(j["constraints"]["min_phase_margin_deg"], 30.0);
  EXPECT_EQ(j["constraints"]["max_sensitivity"], 2.0);
  EXPECT_EQ(j["constraints"]["require_stable"], false);
  EXPECT_EQ(j["constraints"]["optimum_meets_them"], true);
  EXPECT_EQ(j["constraints"]["ceiling"], 1800.0);
  EXPECT_EQ(j["runs"][0]["constraints"]["met"], true);
  EXPECT_GE(j["runs"][0]["constraints"]["discrete_phase_margin_deg"].get<double>(), 30.0);
  EXPECT_EQ(j["settings"]["controller"]["type"], "paper");
}

}  // namespace
}  // namespace fopid
