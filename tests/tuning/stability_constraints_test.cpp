// Stability constraints in tuning (stability_constraints.hpp): the ceiling, the feasibility rule
// (infeasible after every feasible candidate, ranked by violation), ISRES's native constraints,
// and the record in the result.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fopid/model/scenario.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizers/nlopt.hpp"
#include "fopid/tuning/paper_problem.hpp"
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
