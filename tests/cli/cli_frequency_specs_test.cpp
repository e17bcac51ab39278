// tune --plant --crossover --phase-margin --flat-phase from the command line: the two published
// designs of issue 24 come back from their specifications (the DC servo's FOPD of Shang et al.
// 2016, the fluid tank's FOPID with its orders fixed), and analyze confirms the specifications.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "support/gains_flag.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using testing_support::gains_flag;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::TempDir;


// Tunes for the specifications, then returns analyze's continuous margins of the result.
nlohmann::json designed(const TempDir& dir, const std::string& plant, const std::string& flags, nlohmann::json& result) {
  const auto r = run_cli("tune --plant " + plant + " " + flags + " --budget 20000 --seed 1 --threads 1 --out " +
                         dir.file("t.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("Specifications:"));
  result = nlohmann::json::parse(read_file(dir.file("t.json")));
  const auto an = run_cli("analyze --plant " + plant + " --gains " + gains_flag(result["gains"]) + " --out " +
                          dir.file("a.json"));
  EXPECT_EQ(an.exit_code, 0) << an.err;
  return nlohmann::json::parse(read_file(dir.file("a.json")))["margins"]["continuous"];
}

double slope_rad(const nlohmann::json& margins) {  // deg per decade → rad per unit of ln ω
  return margins["phase_slope_deg_per_decade"].get<double>() * M_PI / 180 / std::log(10.0);
}

TEST(CliFrequencySpecs, TheServosPublishedFopdComesBackFromItsSpecifications) {
  TempDir dir;
  nlohmann::json result;
  const nlohmann::json m = designed(dir, "dc_servo",
                                    "--fix Ki=0,a=1 --bounds Kp=0:20,Kd=0:20,b=0.5:1.5 --crossover 2.51 --phase-margin 83.9 "
                                    "--flat-phase",
                                    result);
  const nlohmann::json& g = result["gains"];
  EXPECT_NEAR(g["Kp"].get<double>(), 2.6992, 5e-4);  // 2.6992 (1 + 0.6192 s^0.9694)
  EXPECT_NEAR(g["Kd"].get<double>() / g["Kp"].get<double>(), 0.6192, 5e-5);
  EXPECT_NEAR(g["b"].get<double>(), 0.9694, 5e-5);
  EXPECT_NEAR(m["crossover_rad_s"].get<double>(), 2.51, 2.51 * 5e-3);
  EXPECT_NEAR(m["phase_margin_deg"].get<double>(), 83.9, 0.2);
  EXPECT_LE(std::abs(slope_rad(m)), 0.01);
  EXPECT_TRUE(result["feasible"].get<bool>());
  EXPECT_LT(result["frequency_specs"]["cost"].get<double>(), 1e-6);
}

TEST(CliFrequencySpecs, TheFluidTanksPublishedFopidComesBackWithItsOrdersFixed) {
  TempDir dir;
  nlohmann::json result;
  const nlohmann::json m = designed(dir, "fluid_tank",
                                    "--fix a=0.9,b=0.5 --bounds Kp=-0.05:0.05,Ki=0:0.1,Kd=0:0.5 --crossover 0.1 "
                                    "--phase-margin 60 --flat-phase",
                                    result);
  const nlohmann::json& g = result["gains"];
  EXPECT_NEAR(g["Kp"].get<double>(), -0.002934, 5e-7);
  EXPECT_NEAR(g["Ki"].get<double>(), 0.01030, 5e-6);
  EXPECT_NEAR(g["Kd"].get<double>(), 0.05335, 1e-5);
  EXPECT_NEAR(m["crossover_rad_s"].get<double>(), 0.1, 0.1 * 5e-3);
  EXPECT_NEAR(m["phase_margin_deg"].get<double>(), 60.0, 0.2);
  EXPECT_LE(std::abs(slope_rad(m)), 0.01);
}

}  // namespace
}  // namespace fopid
