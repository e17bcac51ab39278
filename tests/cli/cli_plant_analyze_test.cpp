// analyze --plant from the command line against an exact frequency-response computation written
// here, independently of the library: L(jω) = C(jω) G(jω) typed out per loop with std::complex
// (principal powers by std::pow, the dead time as std::exp(−jωL)), the crossover by bisection of
// |L| − 1 on a dense grid, the phase margin from the principal argument there, Ms and Mt as the
// maxima of |1/(1 + L)| and |L/(1 + L)| on the grid refined by ternary search (issue 23's bars:
// crossover 0.1 %, phase margin 0.1°, Ms 0.5 %); loops known unstable reported unstable.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "support/exact_loop.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::shell_word;
using testing_support::TempDir;
using testing_support::Complex;
using testing_support::exact;
using testing_support::jw;
using testing_support::Loop;
using testing_support::Reference;

nlohmann::json analyze(const std::string& plant, const std::string& arguments) {
  TempDir dir;
  const auto r = run_cli("analyze --plant " + shell_word(plant) + " " + arguments + " --out " + dir.file("a.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| continuous |"));
  return nlohmann::json::parse(read_file(dir.file("a.json")));
}

struct Case {
  const char* name;
  const char* plant;
  const char* arguments;
  Loop L;
};

TEST(CliPlantAnalyze, MarginsAgreeWithAnExactFrequencyResponse) {
  const std::vector<Case> cases = {
      {"third-order lag, MATLAB pidtune's PI", "1/(s+1)^3", "--gains Kp=1.14,Ki=0.454,Kd=0,a=1,b=1",
       [](double w) { return (1.14 + 0.454 / jw(w)) / std::pow(jw(w) + 1.0, 3); }},
      {"FOPDT, PI", "exp(-0.4286*s)/(s+1)", "--gains Kp=1.5,Ki=1.2,Kd=0,a=1,b=1",
       [](double w) { return (1.5 + 1.2 / jw(w)) * std::exp(-0.4286 * jw(w)) / (jw(w) + 1.0); }},
      {"fluid tank, published FOPID", "66.16*exp(-1.93*s)/(12.72*s^0.5+1)", "--gains Kp=-0.002934,Ki=0.0103,Kd=0.05335,a=0.9,b=0.5",
       [](double w) {
         const Complex s = jw(w);
         return (-0.002934 + 0.0103 * std::pow(s, -0.9) + 0.05335 * std::pow(s, 0.5)) * 66.16 * std::exp(-1.93 * s) /
                (12.72 * std::pow(s, 0.5) + 1.0);
       }},
      {"Podlubny's plant, PD^1.15", "1/(0.8*s^2.2+0.5*s^0.9+1)", "--gains Kp=20.5,Ki=0,Kd=3.7343,a=1,b=1.15",
       [](double w) {
         const Complex s = jw(w);
         return (20.5 + 3.7343 * std::pow(s, 1.15)) / (0.8 * std::pow(s, 2.2) + 0.5 * std::pow(s, 0.9) + 1.0);
       }},
      {"DC servo, filtered PD", "1.0263/(s*(0.71*s+1))", "--gains Kp=4,Ki=0,Kd=0.5,a=1,b=1 --derivative-filter 0.05",
       [](double w) {
         const Complex s = jw(w);
         return (4.0 + 0.5 * s / (0.05 * s + 1.0)) * 1.0263 / (s * (0.71 * s + 1.0));
       }},
      {"FOPDT, series FOPID", "exp(-1*s)/(2*s+1)", "--controller fopid_series --gains Kp=1.2,Ti=2.2,Td=0.4,nu=0.9,N=10",
       [](double w) {
         const Complex s = jw(w);
         return 1.2 * (2.2 * s + 1.0) / (2.2 * s) * (0.4 * std::pow(s, 0.9) + 1.0) / (0.04 * std::pow(s, 0.9) + 1.0) *
                std::exp(-s) / (2.0 * s + 1.0);
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const nlohmann::json a = analyze(c.plant, c.arguments);
    const nlohmann::json& m = a["margins"]["continuous"];
    const Reference ref = exact(c.L, a["margins"]["band_high_rad_s"].get<double>());
    std::printf("%-38s crossover %.6f (%.6f)  PM %.4f (%.4f)  Ms %.5f (%.5f)  Mt %.5f (%.5f)\n", c.name,
                m["crossover_rad_s"].get<double>(), ref.crossover, m["phase_margin_deg"].get<double>(), ref.phase_margin_deg,
                m["max_sensitivity"].get<double>(), ref.ms, m["max_complementary_sensitivity"].get<double>(), ref.mt);
    EXPECT_NEAR(m["crossover_rad_s"].get<double>() / ref.crossover, 1.0, 1e-3);
    EXPECT_NEAR(m["phase_margin_deg"].get<double>(), ref.phase_margin_deg, 0.1);
    EXPECT_NEAR(m["max_sensitivity"].get<double>() / ref.ms, 1.0, 5e-3);
    EXPECT_NEAR(m["max_complementary_sensitivity"].get<double>() / ref.mt, 1.0, 5e-3);
    EXPECT_TRUE(m["stable"].get<bool>());
    EXPECT_TRUE(a["margins"]["stability_decided"].get<bool>());
    EXPECT_TRUE(a["margins"]["discrete"]["stable"].get<bool>());
    for (const char* field : {"crossover_rad_s", "phase_margin_deg", "gain_margin_upper_db", "max_sensitivity",
                              "phase_slope_deg_per_decade", "max_complementary_sensitivity", "max_noise_sensitivity"}) {
      EXPECT_TRUE(a["margins"]["discrete"].contains(field)) << field;
      EXPECT_TRUE(m.contains(field)) << field;
    }
  }
}

// The fluid tank's published FOPID was designed for a crossover of 0.1 rad/s, a phase margin of
// 60° and a flat phase there (iso-damping): the analysis finds exactly that.
TEST(CliPlantAnalyze, TheTanksPublishedDesignIsFound) {
  const nlohmann::json a = analyze("fluid_tank", "--gains Kp=-0.002934,Ki=0.0103,Kd=0.05335,a=0.9,b=0.5");
  const nlohmann::json& m = a["margins"]["continuous"];
  EXPECT_NEAR(m["crossover_rad_s"].get<double>(), 0.1, 1e-3);
  EXPECT_NEAR(m["phase_margin_deg"].get<double>(), 60.0, 0.1);
  EXPECT_NEAR(m["phase_slope_deg_per_decade"].get<double>(), 0.0, 0.1);
}

TEST(CliPlantAnalyze, KnownUnstableLoopsAreReportedUnstable) {
  // Above the ultimate gain of e^{−s}/(s + 1) (2.26): a pair of poles crosses into the right half-plane.
  nlohmann::json a = analyze("exp(-1*s)/(s+1)", "--gains Kp=3,Ki=0,Kd=0,a=1,b=1");
  EXPECT_FALSE(a["margins"]["continuous"]["stable"].get<bool>());
  EXPECT_EQ(a["margins"]["continuous"]["unstable_closed_loop_poles"].get<int>(), 2);
  EXPECT_FALSE(a["margins"]["discrete"]["stable"].get<bool>());
  // Below it the same loop is stable.
  a = analyze("exp(-1*s)/(s+1)", "--gains Kp=2,Ki=0,Kd=0,a=1,b=1");
  EXPECT_TRUE(a["margins"]["continuous"]["stable"].get<bool>());
  // An unstable plant: 1/(s − 1) under P control has its closed-loop pole at 1 − Kp.
  a = analyze("1/(s-1)", "--gains Kp=0.5,Ki=0,Kd=0,a=1,b=1");
  EXPECT_EQ(a["margins"]["continuous"]["open_loop_unstable_poles"].get<int>(), 1);
  EXPECT_EQ(a["margins"]["continuous"]["unstable_closed_loop_poles"].get<int>(), 1);
  EXPECT_FALSE(a["margins"]["continuous"]["stable"].get<bool>());
  a = analyze("1/(s-1)", "--gains Kp=2,Ki=0,Kd=0,a=1,b=1");
  EXPECT_EQ(a["margins"]["continuous"]["open_loop_unstable_poles"].get<int>(), 1);
  EXPECT_TRUE(a["margins"]["continuous"]["stable"].get<bool>());
  EXPECT_TRUE(a["margins"]["discrete"]["stable"].get<bool>());
  // A derivative order above the plant's relative order with dead time: not decided, not stable.
  TempDir dir;
  const auto r = run_cli("analyze --plant fluid_tank --gains Kp=-0.002934,Ki=0.0103,Kd=0.05335,a=0.9,b=1.2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| undecided |"));
  EXPECT_THAT(r.out, HasSubstr("its stability is not decided; treat it as unstable"));
}

}  // namespace
}  // namespace fopid
