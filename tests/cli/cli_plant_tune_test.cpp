// tune --plant from the command line: the two examples run (a PI on 1/(s+1)^3 at Ms <=
// 1.4, a FOPID on the fluid tank in a box with negative gains allowed), the result's cost is what
// simulate gives for its gains bit for bit, its Ms what analyze finds, the same bits on 1 and 2
// threads, and an unconstrained PI that beats MATLAB pidtune's (IAE 2.50197, Ms 1.63).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "support/gains_flag.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::gains_flag;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::TempDir;


const std::string kLagPi = "tune --plant '1/(s+1)^3' --task setpoint --controller fopid --fix Kd=0,a=1,b=1 ";

TEST(CliPlantTune, APiOnTheThirdOrderLagMeetsMsAndIsWhatSimulateAndAnalyzeSay) {
  TempDir dir;
  const auto r = run_cli(kLagPi + "--max-sensitivity 1.4 --budget 300 --seed 2 --out " + dir.file("pi.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| continuous |"));
  const nlohmann::json result = nlohmann::json::parse(read_file(dir.file("pi.json")));
  EXPECT_TRUE(result["feasible"].get<bool>());
  EXPECT_EQ(result["gains"]["Kd"].get<double>(), 0.0);
  EXPECT_EQ(result["gains"]["a"].get<double>(), 1.0);
  const std::string gains = gains_flag(result["gains"]);
  const auto sim = run_cli("simulate --plant '1/(s+1)^3' --gains " + gains + " --out " + dir.file("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const nlohmann::json metrics = nlohmann::json::parse(read_file(dir.file("sim") + "/metrics.json"));
  EXPECT_EQ(metrics["total_cost"].get<double>(), result["total_cost"].get<double>());
  EXPECT_EQ(metrics["total_cost"].get<double>(), result["runs"][0]["best_cost"].get<double>());
  const auto an = run_cli("analyze --plant '1/(s+1)^3' --gains " + gains + " --out " + dir.file("an.json"));
  ASSERT_EQ(an.exit_code, 0) << an.err;
  const double ms = nlohmann::json::parse(read_file(dir.file("an.json")))["margins"]["continuous"]["max_sensitivity"].get<double>();
  EXPECT_LE(ms, 1.4);
  EXPECT_GT(ms, 1.35);  // the constraint binds: the least IAE is at the edge
}

TEST(CliPlantTune, TheSameBitsOnOneAndTwoThreads) {
  TempDir dir;
  for (const char* threads : {"1", "2"}) {
    const auto r = run_cli(kLagPi + "--max-sensitivity 1.4 --budget 120 --seed 5 --quiet --threads " + threads +
                           " --out " + dir.file(std::string("t") + threads + ".json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(repeatable_result(dir.file("t1.json")), repeatable_result(dir.file("t2.json")));
}

TEST(CliPlantTune, AnUnconstrainedPiBeatsMatlabPidtunes) {
  TempDir dir;
  const auto r = run_cli(kLagPi + "--budget 300 --seed 1 --quiet --out " + dir.file("pi.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(nlohmann::json::parse(read_file(dir.file("pi.json")))["total_cost"].get<double>(), 2.50197);
}

TEST(CliPlantTune, AFopidOnTheFluidTankInABoxWithNegativeGains) {
  TempDir dir;
  const auto r = run_cli("tune --plant '66.16*exp(-1.93*s)/(12.72*s^0.5+1)' --horizon 300 "
                         "--bounds Kp=-0.01:0.05,Ki=0:0.05,Kd=0:0.2,a=0.5:1.5,b=0.1:0.9 --max-sensitivity 1.4 "
                         "--budget 30 --seed 1 --out " + dir.file("tank.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(dir.file("tank.json")));
  EXPECT_EQ(result["bounds"]["lower"]["Kp"].get<double>(), -0.01);
  EXPECT_EQ(result["runs"][0]["evaluations"].get<int>(), 30);
  for (const char* name : {"Kp", "Ki", "Kd", "a", "b"}) {
    EXPECT_GE(result["gains"][name].get<double>(), result["bounds"]["lower"][name].get<double>()) << name;
    EXPECT_LE(result["gains"][name].get<double>(), result["bounds"]["upper"][name].get<double>()) << name;
  }
}

// The ultimate gain of e^{−s}/(s + 1) under P control, from the phase condition atan ω + ω = π
// (bisection) and Kc = 1/|G(jω)| = √(1 + ω²).
double ultimate_gain_of_the_unit_fopdt() {
  double low = 1.0, high = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = (low + high) / 2;
    (std::atan(mid) + mid < M_PI ? low : high) = mid;
  }
  return std::sqrt(1 + low * low);
}

const std::string kFopdtP =
    "tune --plant 'exp(-1*s)/(s+1)' --horizon 1.5 --fix Ki=0,Kd=0,a=1,b=1 --budget 60 --seed 1 --quiet ";

TEST(CliPlantTune, RequireStableRejectsTheLoopsAboveTheUltimateGain) {
  TempDir dir;
  const double kc = ultimate_gain_of_the_unit_fopdt();  // 2.2618
  ASSERT_NEAR(kc, 2.2618, 1e-4);
  // Over 1.5 s the least IAE is at the top of the box, an unstable loop; the constraint moves the
  // optimum to just below Kc.
  ASSERT_EQ(run_cli(kFopdtP + "--bounds Kp=1:3 --out " + dir.file("free.json")).exit_code, 0);
  const nlohmann::json free = nlohmann::json::parse(read_file(dir.file("free.json")));
  EXPECT_GT(free["gains"]["Kp"].get<double>(), kc);
  EXPECT_FALSE(free["margins"]["continuous"]["stable"].get<bool>());
  ASSERT_EQ(run_cli(kFopdtP + "--bounds Kp=1:3 --require-stable --out " + dir.file("stable.json")).exit_code, 0);
  const nlohmann::json stable = nlohmann::json::parse(read_file(dir.file("stable.json")));
  EXPECT_TRUE(stable["feasible"].get<bool>());
  EXPECT_TRUE(stable["require_stable"].get<bool>());
  EXPECT_LT(stable["gains"]["Kp"].get<double>(), kc);
  EXPECT_GT(stable["gains"]["Kp"].get<double>(), 0.95 * kc);  // binding
  // A box above Kc: every candidate is rejected, and the terminal says so.
  const auto r = run_cli("tune --plant 'exp(-1*s)/(s+1)' --horizon 1.5 --fix Ki=0,Kd=0,a=1,b=1 --budget 20 "
                         "--bounds Kp=2.3:3 --require-stable --out " + dir.file("none.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Warning: no candidate met the constraints (--require-stable)"));
  const nlohmann::json none = nlohmann::json::parse(read_file(dir.file("none.json")));
  EXPECT_FALSE(none["feasible"].get<bool>());
  EXPECT_GT(none["runs"][0]["best_cost"].get<double>(), 1000.0);  // charged above the ceiling
}

// The phase margin of the PI on 1/(s + 1)^3, from L(jω) = (Kp + Ki/(jω))/(jω + 1)^3 written here:
// the crossover |L| = 1 by bisection (|L| falls monotonically for these gains), PM = 180° + arg L.
double pi_lag_phase_margin_deg(double kp, double ki) {
  const auto loop = [&](double w) {
    const std::complex<double> s(0, w);
    return (kp + ki / s) / std::pow(s + 1.0, 3);
  };
  double low = 1e-3, high = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(low * high);
    (std::abs(loop(mid)) > 1 ? low : high) = mid;
  }
  return 180.0 + std::arg(loop(low)) * 180.0 / M_PI;
}

TEST(CliPlantTune, MinPhaseMarginHoldsOnTheExactLoopAndBinds) {
  TempDir dir;
  ASSERT_EQ(run_cli(kLagPi + "--min-phase-margin 60 --budget 200 --seed 1 --quiet --out " + dir.file("pm.json")).exit_code, 0);
  const nlohmann::json r = nlohmann::json::parse(read_file(dir.file("pm.json")));
  EXPECT_TRUE(r["feasible"].get<bool>());
  EXPECT_EQ(r["min_phase_margin_deg"].get<double>(), 60.0);
  const double pm = pi_lag_phase_margin_deg(r["gains"]["Kp"].get<double>(), r["gains"]["Ki"].get<double>());
  EXPECT_GE(pm, 60.0 - 1e-6);
  EXPECT_LT(pm, 62.0);  // the least IAE wants less: the constraint binds
  EXPECT_NEAR(r["margins"]["continuous"]["phase_margin_deg"].get<double>(), pm, 0.01);
  // A box of loops all under 60°: none meets it.
  const auto none = run_cli(kLagPi + "--bounds Kp=3:4,Ki=1:2 --min-phase-margin 60 --budget 16 --out " + dir.file("none.json"));
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_THAT(none.out, HasSubstr("Warning: no candidate met the constraints (--min-phase-margin 60)"));
  EXPECT_FALSE(nlohmann::json::parse(read_file(dir.file("none.json")))["feasible"].get<bool>());
}

TEST(CliPlantTune, AnOptimiserListRunsEachOnTheWholeBudgetAndKeepsTheBest) {
  TempDir dir;
  ASSERT_EQ(run_cli(kLagPi + "--optimizer ea,random,neldermead --budget 60 --seed 4 --quiet --out " + dir.file("l.json")).exit_code, 0);
  const nlohmann::json r = nlohmann::json::parse(read_file(dir.file("l.json")));
  ASSERT_EQ(r["runs"].size(), 3u);
  std::size_t best = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(r["runs"][i]["evaluations"].get<int>(), 60);
    if (r["runs"][i]["best_cost"].get<double>() < r["runs"][best]["best_cost"].get<double>()) best = i;
  }
  EXPECT_EQ(r["runs"][0]["optimizer"], "ea");
  EXPECT_EQ(r["best_run"].get<std::size_t>(), best);
  EXPECT_EQ(r["gains"], r["runs"][best]["gains"]);
  EXPECT_EQ(r["total_cost"].get<double>(), r["runs"][best]["best_cost"].get<double>());
  // Each run is the run of that optimiser alone.
  ASSERT_EQ(run_cli(kLagPi + "--optimizer random --budget 60 --seed 4 --quiet --out " + dir.file("one.json")).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("one.json")))["runs"][0]["gains"], r["runs"][1]["gains"]);
}

TEST(CliPlantTune, TheInitialPointIsTheFirstEvaluated) {
  TempDir dir;
  ASSERT_EQ(run_cli(kLagPi + "--initial Kp=1.14,Ki=0.454,Kd=0,a=1,b=1 --budget 1 --quiet --out " + dir.file("i.json")).exit_code, 0);
  const nlohmann::json r = nlohmann::json::parse(read_file(dir.file("i.json")));
  EXPECT_EQ(r["gains"]["Kp"].get<double>(), 1.14);
  EXPECT_EQ(r["gains"]["Ki"].get<double>(), 0.454);
  EXPECT_NEAR(r["total_cost"].get<double>(), 2.50189, 1e-3 * 2.50189);  // plant_model.py's IAE of pidtune's PI
}

TEST(CliPlantTune, MarkdownHoldsTheTerminalsTables) {
  TempDir dir;
  const auto r = run_cli(kLagPi + "--budget 16 --out " + dir.file("m.json") + " --markdown " + dir.file("m.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_file(dir.file("m.md"));
  EXPECT_THAT(md, HasSubstr("Plant: 1/(s^3+3*s^2+3*s+1)"));
  EXPECT_THAT(md, HasSubstr("| task | horizon s |"));
  EXPECT_THAT(md, HasSubstr("| continuous |"));
  const std::size_t table = md.find("Controller:");
  ASSERT_NE(table, std::string::npos);
  EXPECT_THAT(r.out, HasSubstr(md.substr(table)));
}

TEST(CliPlantTune, AParetoFrontOfIaeAndEffortIsNonDominatedAndEachPointIsWhatSimulateGives) {
  TempDir dir;
  ASSERT_EQ(run_cli(kLagPi + "--objectives iae,effort --optimizer nsga2 --budget 240 --seed 1 --quiet --out " +
                    dir.file("p.json")).exit_code, 0);
  const nlohmann::json r = nlohmann::json::parse(read_file(dir.file("p.json")));
  const nlohmann::json& front = r["pareto"]["front"];
  ASSERT_GE(front.size(), 3u);
  // Sorted by IAE, and so (non-dominated) by falling effort; no point dominates another.
  for (std::size_t i = 0; i + 1 < front.size(); ++i) {
    EXPECT_LT(front[i]["iae"].get<double>(), front[i + 1]["iae"].get<double>());
    EXPECT_GT(front[i]["effort"].get<double>(), front[i + 1]["effort"].get<double>());
  }
  // The knee by its definition (pareto_front.hpp): the largest 1 − u − v in objectives normalised
  // between the front's ends.
  const double i0 = front.front()["iae"], i1 = front.back()["iae"];
  const double e0 = front.back()["effort"], e1 = front.front()["effort"];
  std::size_t knee = 0;
  double farthest = -1;
  for (std::size_t i = 0; i < front.size(); ++i) {
    const double d = 1 - (front[i]["iae"].get<double>() - i0) / (i1 - i0) - (front[i]["effort"].get<double>() - e0) / (e1 - e0);
    if (d > farthest) farthest = d, knee = i;
  }
  EXPECT_EQ(r["pareto"]["knee"].get<std::size_t>(), knee);
  // Both ends are what simulate finds for their gains, bit for bit.
  for (const std::size_t i : {std::size_t{0}, front.size() - 1}) {
    const std::string out = dir.file("sim" + std::to_string(i));
    ASSERT_EQ(run_cli("simulate --plant '1/(s+1)^3' --gains " + gains_flag(front[i]["gains"]) +
                      " --out " + out).exit_code, 0);
    const nlohmann::json m = nlohmann::json::parse(read_file(out + "/metrics.json"))["tasks"]["setpoint"];
    EXPECT_EQ(m["iae"].get<double>(), front[i]["iae"].get<double>());
    EXPECT_EQ(m["effort"].get<double>(), front[i]["effort"].get<double>());
  }
}

TEST(CliPlantTune, BadInputIsRefusedBeforeAnyWork) {
  TempDir dir;
  const std::string out = " --out " + dir.file("r.json");
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--scenario circle" + out), "--scenario = \"circle\": not used with --plant"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--probe-horizon 30" + out), "--probe-horizon = \"30\": not used with --plant"));
  // The result records the optimum's loop analysis: a plant it cannot analyse is refused before the
  // search (a budget of ten million evaluations would not end within the test's time otherwise).
  EXPECT_TRUE(refused_in_one_line(run_cli("tune --plant '1/(s^2+1)' --budget 10000000" + out),
                                  "a pole on the stability boundary other than s = 0"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--bounds Ti=1:2" + out), "--bounds: unknown parameter \"Ti\" of fopid"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--bounds a=0:1" + out), "--bounds a = 0: must be in (0, 2]"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--max-sensitivity 1" + out), "--max-sensitivity = 1: must be in (1, 1000]"));
  EXPECT_TRUE(refused_in_one_line(run_cli("tune --task load" + out), "--task = \"load\": a flag of a plant's loop, only used with --plant"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

}  // namespace
}  // namespace fopid
