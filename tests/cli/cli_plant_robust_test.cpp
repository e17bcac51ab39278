// tune --plant --uncertainty (docs/plants.md, "Robust tuning") against independent computations:
// the drawn plants rebuilt from the seed by tests/independent/plant_draw.py (its own SplitMix64
// and FNV-1a, bit for bit), the drawn plants' costs by tests/independent/plant_model.py (the exact
// ODE of the loop, on the drawn plant and its grid) within 0.1 %, the risk and the held-out summary
// recomputed here from the recorded draw costs, and the same bits on 1 and 2 threads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::run_command;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::write_file;

constexpr const char* kPython = "/usr/bin/python3";  // Debian's, with NumPy

const std::string kRobustPi =
    "tune --plant 'exp(-0.5*s)/(s+1)' --fix Kd=0,a=1,b=1 --uncertainty K=0.3,T=0.3,L=0.3 --samples 10 "
    "--risk cvar:0.8 --validate 40 --draw-seed 7 --budget 40 --population 8 --seed 3 --quiet ";

// The mean of the worst ⌈(1 − q) M⌉ costs, written from the definition (sim/risk.hpp's comment).
double cvar(std::vector<double> costs, double q) {
  std::sort(costs.begin(), costs.end(), std::greater<>());
  const auto n = static_cast<std::size_t>(std::ceil((1.0 - q) * static_cast<double>(costs.size()) - 1e-9));
  return std::accumulate(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(n), 0.0) / static_cast<double>(n);
}

// NumPy's default quantile: linear between order statistics.
double quantile(std::vector<double> costs, double p) {
  std::sort(costs.begin(), costs.end());
  const double h = static_cast<double>(costs.size() - 1) * p;
  const auto j = static_cast<std::size_t>(std::floor(h));
  return j + 1 < costs.size() ? costs[j] + (h - static_cast<double>(j)) * (costs[j + 1] - costs[j]) : costs[j];
}

// plant_draw.py's drawn plant for (stream, index).
nlohmann::json python_draw(const TempDir& dir, const nlohmann::json& nominal, int stream, std::size_t index) {
  write_file(dir.file("nominal.json"), nominal.dump());
  const auto py = run_command(std::string(kPython) + " " + source_path("tests/independent/plant_draw.py") + " " +
                              dir.file("nominal.json") + " 7 " + std::to_string(stream) + " " + std::to_string(index) +
                              " K=0.3,T=0.3,L=0.3");
  EXPECT_EQ(py.exit_code, 0) << py.err;
  return nlohmann::json::parse(py.out);
}

TEST(CliPlantRobust, DrawnPlantsAreRebuiltFromTheSeedAndTheirCostsArePlantModelPys) {
  TempDir dir;
  const auto r = run_cli(kRobustPi + "--out " + dir.file("robust.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(dir.file("robust.json")));
  const nlohmann::json& robust = result["robust"];
  const nlohmann::json& worst = robust["validation"]["worst_draw"];
  const nlohmann::json nominal = result["plant"];
  ASSERT_EQ(nominal["delay_s"].get<double>(), 0.5);

  // The worst held-out draw: the same factors and plant bit for bit.
  const nlohmann::json drawn = python_draw(dir, nominal, 2, worst["index"].get<std::size_t>());
  for (const char* name : {"K", "T", "L"}) EXPECT_EQ(drawn["factors"][name].get<double>(), worst["factors"][name].get<double>()) << name;
  EXPECT_EQ(drawn["plant"]["numerator"], worst["plant"]["numerator"]);
  EXPECT_EQ(drawn["plant"]["denominator"], worst["plant"]["denominator"]);
  EXPECT_EQ(drawn["plant"]["delay_s"].get<double>(), worst["plant"]["delay_s"].get<double>());
  EXPECT_NE(worst["plant"]["delay_s"].get<double>(), 0.5);  // a draw moves the dead time

  // Its cost and three training draws' costs by the exact ODE, on each drawn plant.
  const nlohmann::json& g = result["gains"];
  const nlohmann::json gains = {g["Kp"], g["Ki"], g["Kd"], g["a"], g["b"]};
  nlohmann::json cases = nlohmann::json::array();
  const auto add_case = [&](const std::string& name, const nlohmann::json& plant) {
    cases.push_back({{"name", name}, {"method", "exact_ode"}, {"plant", plant}, {"form", "fopid"}, {"gains", gains},
                     {"task", "setpoint"}, {"horizon_s", robust["horizon_s"]}});
  };
  add_case("worst", worst["plant"]);
  for (int d = 0; d < 3; ++d) add_case("training" + std::to_string(d), python_draw(dir, nominal, 1, d)["plant"]);
  write_file(dir.file("cases.json"), nlohmann::json({{"cases", cases}}).dump());
  const auto py = run_command(std::string(kPython) + " " + source_path("tests/independent/plant_model.py") + " " + dir.file("cases.json"));
  ASSERT_EQ(py.exit_code, 0) << "plant_model.py failed (it needs NumPy: Debian python3-numpy)\n" << py.err;
  const nlohmann::json reference = nlohmann::json::parse(py.out)["cases"];
  ASSERT_EQ(reference.size(), 4u);
  EXPECT_EQ(reference[0]["steps"].get<std::size_t>(), worst["steps"].get<std::size_t>());
  EXPECT_NEAR(reference[0]["sample_time_s"].get<double>(), worst["sample_time_s"].get<double>(), 1e-15);
  const double worst_cost = worst["cost"].get<double>();
  EXPECT_NEAR(worst_cost, reference[0]["iae"].get<double>(), 1e-3 * worst_cost);
  for (int d = 0; d < 3; ++d) {
    const double cost = robust["training_costs"][d].get<double>();
    EXPECT_NEAR(cost, reference[d + 1]["iae"].get<double>(), 1e-3 * cost) << "training draw " << d;
  }
}

TEST(CliPlantRobust, TheCostIsTheRiskOfTheTrainingDrawsAndTheHeldOutSummaryOfItsDraws) {
  TempDir dir;
  const auto r = run_cli(kRobustPi + "--out " + dir.file("robust.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(dir.file("robust.json")));
  const nlohmann::json& robust = result["robust"];
  const auto training = robust["training_costs"].get<std::vector<double>>();
  ASSERT_EQ(training.size(), 10u);
  const double best = result["runs"][0]["best_cost"].get<double>();
  EXPECT_NEAR(best, cvar(training, 0.8), 1e-12 * best);  // the mean of the worst 2 of 10
  EXPECT_GT(best, std::accumulate(training.begin(), training.end(), 0.0) / 10);  // not the mean
  const nlohmann::json& v = robust["validation"];
  const auto costs = v["costs"].get<std::vector<double>>();
  ASSERT_EQ(costs.size(), 40u);
  EXPECT_EQ(v["draws"].get<std::size_t>(), 40u);
  const double mean = std::accumulate(costs.begin(), costs.end(), 0.0) / 40;
  EXPECT_NEAR(v["mean"].get<double>(), mean, 1e-12 * mean);
  EXPECT_NEAR(v["p90"].get<double>(), quantile(costs, 0.9), 1e-12 * mean);
  EXPECT_NEAR(v["cvar90"].get<double>(), cvar(costs, 0.9), 1e-12 * mean);  // the worst 4
  EXPECT_EQ(v["worst"].get<double>(), *std::max_element(costs.begin(), costs.end()));
  EXPECT_EQ(costs[v["worst_draw"]["index"].get<std::size_t>()], v["worst"].get<double>());
  // The nominal table is the nominal plant's: its cost differs from the robust one.
  EXPECT_NE(result["total_cost"].get<double>(), best);
}

TEST(CliPlantRobust, TheTerminalShowsTheHeldOutCvar) {
  TempDir dir;
  std::string command = kRobustPi;
  command.replace(command.find("--quiet "), 8, "");
  const auto r = run_cli(command + "--out " + dir.file("robust.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Robust: cvar:0.8 over 10 training draws of --uncertainty K=0.3,T=0.3,L=0.3 (draw seed 7)"));
  EXPECT_THAT(r.out, HasSubstr("Held-out (40 draws): mean "));
  EXPECT_THAT(r.out, HasSubstr(", CVaR90 "));
}

TEST(CliPlantRobust, TheSameBitsOnOneAndTwoThreads) {
  TempDir dir;
  for (const char* threads : {"1", "2"}) {
    const auto r = run_cli(kRobustPi + "--threads " + threads + " --out " + dir.file(std::string("t") + threads + ".json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(repeatable_result(dir.file("t1.json")), repeatable_result(dir.file("t2.json")));
}

TEST(CliPlantRobust, ATermListPlantsCoefficientsAndTheTanksFractionalOrderAreDrawn) {
  // a1 is the constant of 12.72 s^0.5 + 1, b0 the gain; alpha moves the order itself.
  TempDir dir;
  const auto r = run_cli("tune --plant fluid_tank --horizon 100 --uncertainty b0=0.1,alpha=0.2,a1=0.1 --samples 4 "
                         "--validate 8 --budget 16 --population 8 --quiet --out " + dir.file("tank.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json result = nlohmann::json::parse(read_file(dir.file("tank.json")));
  const nlohmann::json& worst = result["robust"]["validation"]["worst_draw"];
  const double alpha = worst["factors"]["alpha"].get<double>();
  EXPECT_GE(alpha, 0.8);
  EXPECT_LE(alpha, 1.2);
  const nlohmann::json& den = worst["plant"]["denominator"];
  const nlohmann::json& nominal_den = result["plant"]["denominator"];
  for (std::size_t i = 0; i < 2; ++i) {
    if (nominal_den[i][1].get<double>() == 0.5) {
      EXPECT_EQ(den[i][1].get<double>(), 0.5 * alpha);
      EXPECT_EQ(den[i][0].get<double>(), nominal_den[i][0].get<double>());
    }
  }
  EXPECT_EQ(worst["plant"]["numerator"][0][0].get<double>(),
            result["plant"]["numerator"][0][0].get<double>() * worst["factors"]["b0"].get<double>());
}

}  // namespace
}  // namespace fopid
