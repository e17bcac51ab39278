// The deployability verdict (deployability.hpp): the thresholds and their text, the torque limit's
// rule, the integral time's closed form, and the checks on gain sets whose findings are known: the
// nominal optimum on three bounds of the paper's box with 6.3° of phase margin, the paper's law
// drifting on a line (erratum E8), the offset point holding it, and the held-out checks.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "fopid/analysis/stability.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/deployability.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

const Gains kNominalOptimum{20, 5, 9.50678, 0, 0.672353};  // results/table1.json, 12.32467
const Gains kOffsetPointGains{4, 0.5, 4, 0.9, 0.8};        // docs/model.md §9: PM 37.2°, Ms 1.73

std::map<std::string, DeploymentCheck> by_name(const Deployability& v) {
  std::map<std::string, DeploymentCheck> out;
  for (const DeploymentCheck& c : v.checks) out[c.name] = c;
  return out;
}

TEST(Deployability, ThresholdsReadNameValueListsAndRefuseBadOnes) {
  DeploymentThresholds t;
  t.apply_overrides("phase_margin_deg=45, torque_limit_N_m=1,steady_error_m=0.05", "--verdict-thresholds");
  EXPECT_EQ(t.min_phase_margin_deg, 45.0);
  EXPECT_EQ(t.torque_limit_N_m, 1.0);
  EXPECT_EQ(t.max_steady_error_m, 0.05);
  EXPECT_EQ(t.max_sensitivity, 2.0);  // untouched
  const DeploymentThresholds before = t;
  EXPECT_THROW(t.apply_overrides("phase_margin=45", "--verdict-thresholds"), InputError);
  EXPECT_THROW(t.apply_overrides("sensitivity=2,sensitivity=3", "--verdict-thresholds"), InputError);
  EXPECT_THROW(t.apply_overrides("sensitivity=nan", "--verdict-thresholds"), InputError);
  EXPECT_THROW(t.apply_overrides("sensitivity", "--verdict-thresholds"), InputError);
  EXPECT_THROW(t.apply_overrides("", "--verdict-thresholds"), InputError);
  EXPECT_EQ(t, before);  // a bad text changes nothing
  try {
    t.apply_overrides("pm=30", "--verdict-thresholds");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown threshold (expected one of: bound_margin, torque_limit_N_m"),
              std::string::npos)
        << e.what();
  }
  // The ranges, named by the key.
  const auto refused = [](const std::string& text, const std::string& message) {
    DeploymentThresholds u;
    u.apply_overrides(text, "--verdict-thresholds");
    try {
      u.validate();
      return std::string("accepted");
    } catch (const InputError& e) {
      return std::string(e.what()).find(message) != std::string::npos ? std::string("ok") : std::string(e.what());
    }
  };
  EXPECT_EQ(refused("sensitivity=1", "DeploymentThresholds::sensitivity = 1: must be in (1, 1000]"), "ok");
  EXPECT_EQ(refused("phase_margin_deg=0", "DeploymentThresholds::phase_margin_deg = 0: must be in (0, 90]"), "ok");
  EXPECT_EQ(refused("bound_margin=0.5", "DeploymentThresholds::bound_margin = 0.5: must be in [0, 0.5)"), "ok");
  EXPECT_EQ(refused("saturated_fraction=1.5", "saturated_fraction = 1.5: must be in [0, 1]"), "ok");
  EXPECT_EQ(refused("probe_horizon_s=50", "probe_horizon_s = 50: must be in [100, 100000] s"), "ok");
  EXPECT_EQ(refused("worst_draw_ratio=0.5", "worst_draw_ratio = 0.5: must be >= 1"), "ok");
  EXPECT_EQ(refused("torque_limit_N_m=0", "DeploymentThresholds::torque_limit_N_m = 0: must be > 0"), "ok");
  EXPECT_EQ(refused("steady_error_m=-1", "steady_error_m = -1: must be > 0"), "ok");
}

TEST(Deployability, ThresholdsRoundTripThroughJson) {
  DeploymentThresholds t;
  t.apply_overrides("integral_time_s=90,torque_limit_N_m=0.8,diverged_fraction=0.01", "x");
  EXPECT_EQ(DeploymentThresholds::from_json(t.to_json(), "t.json"), t);
  EXPECT_EQ(DeploymentThresholds::from_json(DeploymentThresholds{}.to_json(), "t.json"), DeploymentThresholds{});
  EXPECT_TRUE(DeploymentThresholds{}.to_json()["torque_limit_N_m"].is_null());
  nlohmann::json typo = t.to_json();
  typo["phase_margin"] = 3;
  EXPECT_THROW(DeploymentThresholds::from_json(typo, "t.json"), InputError);
  EXPECT_EQ(deployment_threshold_names().size(), t.to_json().size());
}

TEST(Deployability, TheTorqueLimitIsTheThresholdsTheRobotsTheSetsOrTheDefault) {
  std::vector<Scenario> scenarios = {builtin_scenario("circle"), builtin_scenario("line")};
  DeploymentThresholds t;
  EXPECT_EQ(deployment_torque_limit(t, scenarios, std::nullopt).limit_N_m, 0.5);  // the default set's
  const UncertaintySet set = resolve_uncertainty("default", "test");
  EXPECT_EQ(deployment_torque_limit(t, scenarios, set).limit_N_m, 0.5);
  EXPECT_NE(deployment_torque_limit(t, scenarios, set).source.find("uncertainty set"), std::string::npos);
  for (Scenario& s : scenarios) s.robot.tau_max_N_m = 0.3;
  EXPECT_EQ(deployment_torque_limit(t, scenarios, set).limit_N_m, 0.3);  // the robot's, as tuned
  scenarios[1].robot.tau_max_N_m = 0.4;                                  // robots that differ: not one limit
  EXPECT_EQ(deployment_torque_limit(t, scenarios, std::nullopt).limit_N_m, 0.5);
  t.torque_limit_N_m = 2.0;
  EXPECT_EQ(deployment_torque_limit(t, scenarios, set).limit_N_m, 2.0);
}

TEST(Deployability, IntegralTimeIsWhenTheResponseToAConstantErrorDoubles) {
  const double T0 = 0.1;
  // a = 1: Kp/Ki + 2 T0 (the classic integral time and two samples).
  EXPECT_NEAR(*integral_time_s(Gains{6, 0.2, 3, 1, 1}, T0), 30.0 + 0.2, 1e-12);
  // a = 0.5: (Kp Γ(1.5)/Ki + 2 √T0)², Γ(1.5) = √π / 2.
  const double half = std::pow(5.0 * std::sqrt(std::numbers::pi) / 2.0 / 1.0 + 2.0 * std::sqrt(T0), 2.0);
  EXPECT_NEAR(*integral_time_s(Gains{5, 1, 3, 0.5, 1}, T0), half, 1e-9 * half);
  // Its defining identity: Kp + Ki T_i^a/Γ(1+a) = 2 (Kp + Ki T0^a/Γ(1+a)).
  const Gains g{7, 2, 3, 0.3, 1};
  const double Ti = *integral_time_s(g, T0), gamma = std::tgamma(1.3);
  EXPECT_NEAR(g.Kp + g.Ki * std::pow(Ti, 0.3) / gamma, 2 * (g.Kp + g.Ki * std::pow(T0, 0.3) / gamma), 1e-9);
  // None without Ki or with a = 0; and a small order cannot double within a minute by a large Ki
  // or a Kp of 0: T_i >= 2^(1/a) T0.
  EXPECT_FALSE(integral_time_s(Gains{5, 0, 3, 0.5, 1}, T0));
  EXPECT_FALSE(integral_time_s(kNominalOptimum, T0));
  EXPECT_GE(*integral_time_s(Gains{0, 1000, 3, 0.05, 1}, T0), std::pow(2.0, 20) * T0 * (1 - 1e-12));
  EXPECT_FALSE(integral_time_s(Gains{5, 1, 3, 1e-4, 1}, T0));  // overflows: none to speak of
}

// The main job's optimum (results/table1.json): three parameters on the paper's box, 6.3° of
// phase margin and Ms 9.5, no integral action, and the paper's lateral drift on the lines.
TEST(Deployability, TheNominalOptimumIsNotDeployableForTheReasonsKnown) {
  const std::vector<Scenario> scenarios = resolve_scenarios("all", "test");
  const Deployability v = judge_deployability({scenarios, {}, kNominalOptimum, paper_bounds(), {}, {}}, {}, 2);
  EXPECT_FALSE(v.deployable);
  const auto c = by_name(v);
  EXPECT_FALSE(c.at("inside the box").ok);
  EXPECT_EQ(*c.at("inside the box").value, 0.0);
  for (const char* on : {"Kp = 20 at its upper bound 20", "Ki = 5 at its upper bound 5", "a = 0 at its lower bound 0"}) {
    EXPECT_NE(c.at("inside the box").detail.find(on), std::string::npos) << c.at("inside the box").detail;
  }
  const LoopMargins d = stability_margins(kNominalOptimum, 0.1, {}).discrete;
  EXPECT_EQ(*c.at("discrete phase margin").value, *d.phase_margin_deg);
  EXPECT_NEAR(*c.at("discrete phase margin").value, 6.3, 0.05);  // docs/model.md §10
  EXPECT_FALSE(c.at("discrete phase margin").ok);
  EXPECT_NEAR(*c.at("discrete Ms").value, 9.52, 0.02);
  EXPECT_FALSE(c.at("discrete Ms").ok);
  EXPECT_TRUE(c.at("linear loop stable").ok);  // the idealised channel is stable; E8 is the probes'
  EXPECT_FALSE(c.at("integral action").ok);
  EXPECT_FALSE(c.at("integral action").value);
  EXPECT_FALSE(c.at("long-horizon probe: line").ok);
  EXPECT_EQ(v.torque_limit.limit_N_m, 0.5);
  const DeploymentCheck& torque = c.at("peak torque after settling");
  EXPECT_EQ(torque.limit, 0.5);
  EXPECT_TRUE(torque.at_most);
  // Every check's ok follows from its value and limit, except the box's (on the margin fails)
  // and the probes' (the probe's own stability, which also fails on a divergence).
  for (const DeploymentCheck& check : v.checks) {
    if (check.name == "inside the box" || check.name.rfind("long-horizon probe", 0) == 0) continue;
    const bool follows = check.value && (check.at_most ? *check.value <= check.limit : *check.value >= check.limit);
    EXPECT_EQ(check.ok, follows) << check.name;
  }
  EXPECT_EQ(v.failed(), static_cast<std::size_t>(std::count_if(v.checks.begin(), v.checks.end(),
                                                                [](const DeploymentCheck& x) { return !x.ok; })));
}

// A box of fixed parameters (--fix) is no bound the search met, and the thresholds move the verdict.
TEST(Deployability, FixedParametersAndThresholdsAreHonoured) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  Bounds box = paper_bounds();
  box.lower[3] = box.upper[3] = 0.9;  // a held at 0.9
  box.lower[4] = box.upper[4] = 0.8;  // b held at 0.8
  SimOptions offset;
  offset.controller.structure = ControlStructure::offset_point;
  DeploymentThresholds t;
  t.probe_horizon_s = 400;
  const Deployability v = judge_deployability({scenarios, offset, kOffsetPointGains, box, {}, {}}, t, 2);
  const auto c = by_name(v);
  // Kp = 4 of [0, 20], Ki = 0.5 of [0, 5] and Kd = 4 of [0, 10]: the nearest is Ki, 10 % in.
  EXPECT_NEAR(*c.at("inside the box").value, 0.1, 1e-12);
  EXPECT_TRUE(c.at("inside the box").ok);
  EXPECT_NEAR(*c.at("discrete phase margin").value, 37.2, 0.1);
  EXPECT_NEAR(*c.at("discrete Ms").value, 1.73, 0.01);
  EXPECT_TRUE(c.at("long-horizon probe: line").ok);
  // The same gains against a phase margin of 40° and a bound margin of 20 %.
  t.apply_overrides("phase_margin_deg=40,bound_margin=0.2", "x");
  const auto strict = by_name(judge_deployability({scenarios, offset, kOffsetPointGains, box, {}, {}}, t, 2));
  EXPECT_FALSE(strict.at("discrete phase margin").ok);
  EXPECT_EQ(strict.at("discrete phase margin").limit, 40.0);
  EXPECT_FALSE(strict.at("inside the box").ok);
}

TEST(Deployability, TheHeldOutChecksCompareWithTheNominalCostUnderTheLimit) {
  const std::vector<Scenario> scenarios = {builtin_scenario("line")};
  SimOptions offset;
  offset.controller.structure = ControlStructure::offset_point;
  DeploymentThresholds t;
  t.probe_horizon_s = 400;
  const Deployability v =
      judge_deployability({scenarios, offset, kOffsetPointGains, std::nullopt, {}, HeldOutScore{100, 4.0, 0.02}}, t, 1);
  const auto c = by_name(v);
  EXPECT_EQ(c.count("inside the box"), 0u);  // no box: no such check
  Scenario limited = scenarios[0];
  limited.robot.tau_max_N_m = 0.5;
  const double nominal = simulate(CompiledScenario(limited), kOffsetPointGains, offset).cost;
  EXPECT_EQ(c.at("held-out worst draw").value, 4.0);
  EXPECT_DOUBLE_EQ(c.at("held-out worst draw").limit, 2.0 * nominal);
  EXPECT_EQ(c.at("held-out worst draw").ok, 4.0 <= 2.0 * nominal);
  EXPECT_EQ(c.at("held-out diverged draws").value, 0.02);
  EXPECT_FALSE(c.at("held-out diverged draws").ok);  // none may diverge by default
  EXPECT_FALSE(v.deployable);
}

TEST(Deployability, TheVerdictRoundTripsThroughJsonAndRefusesContradictions) {
  const std::vector<Scenario> scenarios = {builtin_scenario("circle")};
  DeploymentThresholds t;
  t.probe_horizon_s = 200;
  const Deployability v = judge_deployability({scenarios, {}, paper_optimal_gains(), paper_bounds(), {}, {}}, t, 1);
  const nlohmann::json j = deployability_to_json(v);
  EXPECT_EQ(j["verdict"], v.deployable ? "deployable" : "not deployable");
  const Deployability back = deployability_from_json(j, "r.json");
  EXPECT_EQ(deployability_to_json(back), j);
  ASSERT_FALSE(v.deployable);
  nlohmann::json lie = j;
  lie["verdict"] = "deployable";
  EXPECT_THROW(deployability_from_json(lie, "r.json"), InputError);
}

}  // namespace
}  // namespace fopid
