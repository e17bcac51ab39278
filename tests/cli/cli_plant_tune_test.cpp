// tune --plant from the command line: the two examples run (a PI on 1/(s+1)^3 at Ms <=
// 1.4, a FOPID on the fluid tank in a box with negative gains allowed), the result's cost is what
// simulate gives for its gains bit for bit, its Ms what analyze finds, the same bits on 1 and 2
// threads, and an unconstrained PI that beats MATLAB pidtune's (IAE 2.50197, Ms 1.63).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::TempDir;

std::string gains_text(const nlohmann::json& gains, const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) {
    char value[40];
    std::snprintf(value, sizeof value, "%.17g", gains[name].get<double>());
    out += (out.empty() ? "" : ",") + name + "=" + value;
  }
  return out;
}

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
  const std::string gains = gains_text(result["gains"], {"Kp", "Ki", "Kd", "a", "b"});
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

TEST(CliPlantTune, BadInputIsRefusedBeforeAnyWork) {
  TempDir dir;
  const std::string out = " --out " + dir.file("r.json");
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--scenario circle" + out), "--scenario = \"circle\": not used with --plant"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--require-stable" + out), "--require-stable = \"true\": not used with --plant"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--bounds Ti=1:2" + out), "--bounds: unknown parameter \"Ti\" of fopid"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--bounds a=0:1" + out), "--bounds a = 0: must be in (0, 2]"));
  EXPECT_TRUE(refused_in_one_line(run_cli(kLagPi + "--max-sensitivity 1" + out), "--max-sensitivity = 1: must be in (1, 1000]"));
  EXPECT_TRUE(refused_in_one_line(run_cli("tune --task load" + out), "--task = \"load\": a flag of a plant's loop, only used with --plant"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

}  // namespace
}  // namespace fopid
