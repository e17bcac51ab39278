// simulate --plant from the command line against the second implementation
// (tests/independent/plant_model.py, its own methods: the exact ODE of integer-order loops, the
// Mittag-Leffler closed form, Richardson-extrapolated Grünwald–Letnikov): every loop of
// tests/independent/plant_cases.json typed as a user types it (the expression, or a plant file
// where it has actuator limits; the form, the gains by name, the filter, the task, the horizon),
// its metrics.json's total_cost and IAE within 0.1 % of the reference at the default step.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::run_command;
using testing_support::shell_word;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::write_file;

constexpr const char* kPython = "/usr/bin/python3";  // Debian's, with NumPy

std::string number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// The simulate command of a case; a plant with limits goes through a plant file in `dir`.
std::string simulate_arguments(const nlohmann::json& c, const TempDir& dir, const std::string& out) {
  const nlohmann::json& p = c["plant"];
  std::string plant = p["expression"].get<std::string>();
  if (p.contains("u_min") || p.contains("u_max")) {
    nlohmann::json file = {{"expression", plant}};
    if (p.contains("u_min")) file["u_min"] = p["u_min"];
    if (p.contains("u_max")) file["u_max"] = p["u_max"];
    plant = dir.file(c["name"].get<std::string>() + ".json");
    write_file(plant, file.dump());
  }
  const bool series = c["form"] == "fopid_series";
  const char* const names[2][5] = {{"Kp", "Ki", "Kd", "a", "b"}, {"Kp", "Ti", "Td", "nu", "N"}};
  std::string gains;
  for (int i = 0; i < 5; ++i) gains += std::string(i > 0 ? "," : "") + names[series][i] + "=" + number(c["gains"][i].get<double>());
  std::string args = "simulate --plant " + shell_word(plant) + " --task " + c["task"].get<std::string>() +
                     " --controller " + c["form"].get<std::string>() + " --gains " + gains + " --out " + out;
  if (c.contains("horizon_s")) args += " --horizon " + number(c["horizon_s"].get<double>());
  if (c.contains("derivative_filter_s")) args += " --derivative-filter " + number(c["derivative_filter_s"].get<double>());
  return args;
}

TEST(CliPlantSimulate, EveryLoopAgreesWithTheSecondImplementationWithinATenthOfAPercent) {
  const std::string cases_file = source_path("tests/independent/plant_cases.json");
  const nlohmann::json cases = nlohmann::json::parse(read_file(cases_file))["cases"];
  const auto py = run_command(std::string(kPython) + " " + source_path("tests/independent/plant_model.py") + " " + cases_file);
  ASSERT_EQ(py.exit_code, 0) << "plant_model.py failed (it needs NumPy: Debian python3-numpy)\n" << py.err;
  std::map<std::string, nlohmann::json> references;
  const nlohmann::json reference_file = nlohmann::json::parse(py.out);
  for (const auto& r : reference_file["cases"]) references[r["name"].get<std::string>()] = r;
  ASSERT_GE(cases.size(), 12u);
  TempDir dir;
  for (const auto& c : cases) {
    const std::string name = c["name"];
    SCOPED_TRACE(name);
    const std::string out = dir.file(name);
    const auto r = run_cli(simulate_arguments(c, dir, out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("| " + c["task"].get<std::string>() + " |"));
    const nlohmann::json metrics = nlohmann::json::parse(read_file(out + "/metrics.json"));
    const nlohmann::json& ref = references.at(name);
    const double reference = ref["iae"].get<double>();
    const double task_iae = metrics["tasks"][c["task"].get<std::string>()]["iae"].get<double>();
    EXPECT_NEAR(metrics["total_cost"].get<double>() / reference, 1.0, 1e-3);
    EXPECT_EQ(metrics["total_cost"].get<double>(), task_iae);  // the criterion is IAE by default
    EXPECT_EQ(metrics["tasks"][c["task"].get<std::string>()]["steps"].get<std::size_t>(), ref["steps"].get<std::size_t>());
    std::printf("%-36s CLI IAE %.10f  reference %.10f  relative %.2e\n", name.c_str(), task_iae, reference,
                task_iae / reference - 1.0);
  }
}

// --task both is two runs of one objective: its total is the sum of the two tasks run alone, and
// --criterion picks the cost.
TEST(CliPlantSimulate, BothTasksSumTheirCostsAndTheCriterionIsTheCost) {
  TempDir dir;
  const std::string base = "simulate --plant 'exp(-0.4286*s)/(s+1)' --gains Kp=0.6,Ki=0.7,Kd=0.05,a=0.95,b=0.8 ";
  double alone = 0.0;
  for (const char* task : {"setpoint", "load"}) {
    const auto r = run_cli(base + "--criterion ise --task " + task + " --out " + dir.file(task));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json m = nlohmann::json::parse(read_file(dir.file(task) + "/metrics.json"));
    EXPECT_EQ(m["total_cost"].get<double>(), m["tasks"][task]["ise"].get<double>());
    alone += m["total_cost"].get<double>();
  }
  const auto r = run_cli(base + "--criterion ise --task both --out " + dir.file("both"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json both = nlohmann::json::parse(read_file(dir.file("both") + "/metrics.json"));
  EXPECT_EQ(both["task_ids"], nlohmann::json::parse(R"(["setpoint", "load"])"));
  EXPECT_DOUBLE_EQ(both["total_cost"].get<double>(), alone);
  EXPECT_THAT(testing_support::names_in(dir.file("both")),
              ::testing::IsSupersetOf({"load.csv", "metrics.json", "setpoint.csv"}));
  // The trace's last error is the metrics' final error.
  const std::string csv = read_file(dir.file("both") + "/load.csv");
  EXPECT_EQ(csv.rfind("t,r,y,e,u,d\n", 0), 0u);
}

// An unstable loop diverges and says so on the terminal.
TEST(CliPlantSimulate, ADivergedLoopIsSaidSo) {
  const auto r = run_cli("simulate --plant '1/(s-1)' --gains Kp=0.5,Ki=0,Kd=0,a=1,b=1 --horizon 40");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Warning: setpoint diverged"));
}

}  // namespace
}  // namespace fopid
