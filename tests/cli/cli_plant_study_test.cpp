// study --plant and simulate --plant --uncertainty --draws (docs/plants.md): a study's runs are the
// tune --plant runs of their optimiser and seed bit for bit, with exact budgets and the same bytes
// on any thread count; the held-out draws of given gains are those of tune --plant's held-out
// validation bit for bit, rebuilt from the seed by tests/independent/plant_draw.py and costed by
// plant_model.py's exact ODE.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/gains_flag.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::gains_flag;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::run_command;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::write_file;

constexpr const char* kPython = "/usr/bin/python3";  // Debian's, with NumPy

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_file(path)); }

// The study file without the fields that depend on how it was executed.
std::string repeatable_study(const std::string& path) {
  nlohmann::json j = read_json(path);
  for (const char* key : {"command", "threads", "parallel_runs", "threads_per_run", "wall_seconds"}) j.erase(key);
  return j.dump();
}

const std::string kLag = "--plant '1/(s+1)^3' ";

TEST(CliPlantStudy, EveryRunIsTheTunePlantRunOfItsOptimiserAndSeedWithAnExactBudget) {
  TempDir dir;
  const auto s = run_cli("study " + kLag + "--optimizer ea,crs2 --seeds 3 --seed-base 4 --budget 60 --population 8 --quiet "
                         "--out " + dir.file("s.json") + " --csv " + dir.file("s.csv"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json study = read_json(dir.file("s.json"));
  EXPECT_EQ(study["schema"], "fopid-tune/study/2");
  EXPECT_EQ(study["plant"]["controller"]["form"], "fopid");
  EXPECT_EQ(study["scenarios"], nlohmann::json::array({"setpoint"}));
  ASSERT_EQ(study["runs"].size(), 6u);
  EXPECT_EQ(study["interrupted"], false);
  EXPECT_EQ(study["rank_sum"]["reference"], "ea");
  double best = 1e300;
  std::vector<std::uint64_t> seeds;
  for (const nlohmann::json& run : study["runs"]) {
    const std::string optimizer = run["optimizer"];
    const std::uint64_t seed = run["seed"];
    seeds.push_back(seed);
    const auto t = run_cli("tune " + kLag + "--optimizer " + optimizer + " --seed " + std::to_string(seed) +
                           " --budget 60 --population 8 --quiet --out " + dir.file("t.json"));
    ASSERT_EQ(t.exit_code, 0) << t.err;
    const nlohmann::json tuned = read_json(dir.file("t.json"))["runs"][0];
    // The same bits: best cost, best point (in the form's names), evaluations.
    EXPECT_EQ(run["best_cost"].dump(), tuned["best_cost"].dump()) << optimizer << " seed " << seed;
    EXPECT_EQ(run["best_point"].dump(), tuned["gains"].dump()) << optimizer << " seed " << seed;
    EXPECT_EQ(run["evaluations"], tuned["evaluations"]);
    if (optimizer == "ea") EXPECT_EQ(run["evaluations"].get<int>(), 60);
    EXPECT_LE(run["evaluations"].get<int>(), 60);
    EXPECT_EQ(run["budget"], 60);
    // The history ends at the best cost, never later than the run's last evaluation.
    const nlohmann::json& history = run["history"];
    ASSERT_FALSE(history.empty());
    EXPECT_EQ(history.back()["best_cost"].dump(), run["best_cost"].dump());
    EXPECT_LE(history.back()["evaluation"].get<int>(), run["evaluations"].get<int>());
    best = std::min(best, run["best_cost"].get<double>());
  }
  EXPECT_EQ(seeds, (std::vector<std::uint64_t>{4, 5, 6, 4, 5, 6}));
  EXPECT_EQ(study["best_known"].get<double>(), best);  // the study's best
  // The IOHanalyzer CSV: a line per history entry, the plant's function id.
  const std::string csv = read_file(dir.file("s.csv"));
  std::size_t entries = 0;
  for (const auto& run : study["runs"]) entries += run["history"].size();
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), entries + 1);
  EXPECT_THAT(csv, HasSubstr("fopid_tune_plant_iae_setpoint,"));
}

TEST(CliPlantStudy, TheSameBytesOnOneAndTwoThreads) {
  TempDir dir;
  for (const char* threads : {"1", "2"}) {
    const auto s = run_cli("study " + kLag + "--task both --optimizer ea,neldermead --seeds 2 --budget 40 --population 8 "
                           "--quiet --threads " + std::string(threads) + " --out " + dir.file(std::string("s") + threads + ".json"));
    ASSERT_EQ(s.exit_code, 0) << s.err;
  }
  EXPECT_EQ(repeatable_study(dir.file("s1.json")), repeatable_study(dir.file("s2.json")));
}

TEST(CliPlantStudy, FixesBoundsConstraintsAndTheSeriesFormAreTunePlants) {
  TempDir dir;
  const std::string flags = "--controller fopid_series --bounds Kp=0.1:2,Ti=0.5:5 --fix nu=1,N=10,Td=0 "
                            "--max-sensitivity 1.4 --budget 30 --population 6 ";
  const auto s = run_cli("study " + kLag + flags + "--seeds 2 --seed-base 9 --quiet --out " + dir.file("s.json"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json study = read_json(dir.file("s.json"));
  EXPECT_EQ(study["plant"]["max_sensitivity"].get<double>(), 1.4);
  EXPECT_EQ(study["bounds"]["Ti"], nlohmann::json::array({0.5, 5.0}));
  EXPECT_EQ(study["bounds"]["N"], nlohmann::json::array({10.0, 10.0}));
  ASSERT_EQ(study["runs"].size(), 2u);
  for (const nlohmann::json& run : study["runs"]) {
    const auto t = run_cli("tune " + kLag + flags + "--seed " + std::to_string(run["seed"].get<int>()) +
                           " --quiet --out " + dir.file("t.json"));
    ASSERT_EQ(t.exit_code, 0) << t.err;
    const nlohmann::json tuned = read_json(dir.file("t.json"));
    EXPECT_EQ(run["best_point"].dump(), tuned["runs"][0]["gains"].dump());
    EXPECT_EQ(run["best_cost"].dump(), tuned["runs"][0]["best_cost"].dump());
    EXPECT_EQ(run["best_point"]["N"].get<double>(), 10.0);
  }
  // report reads the plant study back (the series form's names).
  const auto r = run_cli("report " + dir.file("s.json") + " --out " + dir.file("r.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(read_file(dir.file("r.md")), HasSubstr("Optimiser study"));
}

TEST(CliPlantStudy, VariantsHoldTheirParametersAndARobustStudyDrawsAtTheSeedBase) {
  TempDir dir;
  const auto s = run_cli("study " + kLag + "--variants 'pid;fopid' --uncertainty K=0.2 --samples 3 --seeds 2 "
                         "--seed-base 5 --budget 24 --population 6 --quiet --out " + dir.file("s.json"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json study = read_json(dir.file("s.json"));
  EXPECT_EQ(study["robust"]["draw_seed"], 5);
  ASSERT_EQ(study["runs"].size(), 4u);
  for (const nlohmann::json& run : study["runs"]) {
    const std::string variant = run["variant"];
    const std::string fix = variant == "pid" ? " --fix a=1,b=1" : "";
    if (variant == "pid") {
      EXPECT_EQ(run["best_point"]["a"].get<double>(), 1.0);
      EXPECT_EQ(run["best_point"]["b"].get<double>(), 1.0);
    }
    // Seed 6's run has seed 5's draws, the study's draw seed.
    const auto t = run_cli("tune " + kLag + "--uncertainty K=0.2 --samples 3 --validate 0 --draw-seed 5 --seed " +
                           std::to_string(run["seed"].get<int>()) + fix + " --budget 24 --population 6 --quiet --out " +
                           dir.file("t.json"));
    ASSERT_EQ(t.exit_code, 0) << t.err;
    EXPECT_EQ(run["best_cost"].dump(), read_json(dir.file("t.json"))["runs"][0]["best_cost"].dump()) << variant;
  }
}

const std::vector<std::string> kFopidNames = {"Kp", "Ki", "Kd", "a", "b"};

// plant_draw.py's drawn plant for (stream, index): stream 2 is the validation stream.
nlohmann::json python_draw(const TempDir& dir, const nlohmann::json& nominal, std::uint64_t seed, std::size_t index,
                           const std::string& uncertainty) {
  write_file(dir.file("nominal.json"), nominal.dump());
  const auto py = run_command(std::string(kPython) + " " + source_path("tests/independent/plant_draw.py") + " " +
                              dir.file("nominal.json") + " " + std::to_string(seed) + " 2 " + std::to_string(index) +
                              " " + uncertainty);
  EXPECT_EQ(py.exit_code, 0) << py.err;
  return nlohmann::json::parse(py.out);
}

TEST(CliPlantDraws, SimulateDrawsAreTheHeldOutDrawsOfTuneBitForBit) {
  TempDir dir;
  const std::string plant = "--plant 'exp(-0.5*s)/(s+1)' ";
  const auto t = run_cli("tune " + plant + "--fix Kd=0,a=1,b=1 --uncertainty K=0.3,T=0.3,L=0.3 --samples 4 --validate 40 "
                         "--draw-seed 7 --budget 24 --population 6 --seed 2 --quiet --out " + dir.file("t.json"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const nlohmann::json result = read_json(dir.file("t.json"));
  const nlohmann::json& validation = result["robust"]["validation"];
  const std::string gains = gains_flag(result["gains"], kFopidNames);
  const auto s = run_cli("simulate " + plant + "--gains " + gains + " --uncertainty K=0.3,T=0.3,L=0.3 --draws 40 "
                         "--seed 7 --out " + dir.file("d"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_THAT(s.out, HasSubstr("validation stream"));
  // draws.csv: every held-out cost of tune's report, the same double.
  std::istringstream csv(read_file(dir.file("d/draws.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "draw,cost,diverged");
  std::vector<double> costs;
  while (std::getline(csv, line)) {
    const auto first = line.find(','), second = line.rfind(',');
    EXPECT_EQ(std::stoul(line.substr(0, first)), costs.size());
    costs.push_back(std::stod(line.substr(first + 1, second - first - 1)));
    EXPECT_EQ(line.substr(second + 1), "0");
  }
  EXPECT_EQ(costs, validation["costs"].get<std::vector<double>>());
  const nlohmann::json summary = read_json(dir.file("d/draws.json"));
  EXPECT_EQ(summary["schema"], "fopid-tune/plant-draws/1");
  EXPECT_EQ(summary["stream"], "validation");
  EXPECT_EQ(summary["seed"], 7);
  EXPECT_EQ(summary["draws"], 40);
  for (const char* key : {"mean", "p50", "p90", "cvar90", "worst", "diverged_fraction"}) {
    EXPECT_EQ(summary[key].dump(), validation[key].dump()) << key;
  }
  EXPECT_EQ(summary["worst_draw"], validation["worst_draw"]["index"]);
  const double mean = std::accumulate(costs.begin(), costs.end(), 0.0) / 40;
  EXPECT_NEAR(summary["mean"].get<double>(), mean, 1e-12 * mean);

  // Draws 0 and 1 rebuilt from the seed by plant_draw.py, their IAE by the exact ODE (0.1 %).
  nlohmann::json cases = nlohmann::json::array();
  const nlohmann::json& g = result["gains"];
  for (std::size_t d = 0; d < 2; ++d) {
    cases.push_back({{"name", "draw" + std::to_string(d)}, {"method", "exact_ode"},
                     {"plant", python_draw(dir, result["plant"], 7, d, "K=0.3,T=0.3,L=0.3")["plant"]},
                     {"form", "fopid"}, {"gains", {g["Kp"], g["Ki"], g["Kd"], g["a"], g["b"]}},
                     {"task", "setpoint"}, {"horizon_s", summary["horizon_s"]}});
  }
  write_file(dir.file("cases.json"), nlohmann::json({{"cases", cases}}).dump());
  const auto py = run_command(std::string(kPython) + " " + source_path("tests/independent/plant_model.py") + " " +
                              dir.file("cases.json"));
  ASSERT_EQ(py.exit_code, 0) << "plant_model.py failed (it needs NumPy: Debian python3-numpy)\n" << py.err;
  const nlohmann::json reference = nlohmann::json::parse(py.out)["cases"];
  for (std::size_t d = 0; d < 2; ++d) EXPECT_NEAR(costs[d], reference[d]["iae"].get<double>(), 1e-3 * costs[d]) << d;
}

// tune --plant --validate-gains G scores G on the held-out draws of the optimum: simulate's draws
// for G bit for bit, and a result file given as G is scored as its gains.
TEST(CliPlantDraws, ValidateGainsScoresGivenGainsOnTheOptimumsDraws) {
  TempDir dir;
  const std::string plant = "--plant 'exp(-0.5*s)/(s+1)' ";
  const std::string robust = "--uncertainty K=0.3,T=0.3,L=0.3 ";
  const auto first = run_cli("tune " + plant + "--fix Kd=0,a=1,b=1 " + robust + "--samples 4 --validate 30 --draw-seed 7 "
                             "--budget 24 --population 6 --seed 2 --quiet --out " + dir.file("first.json"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto t = run_cli("tune " + plant + "--fix Kd=0,a=1,b=1 " + robust + "--samples 4 --validate 30 --draw-seed 7 "
                         "--budget 12 --population 6 --seed 5 --validate-gains Kp=0.5,Ki=0.5,Kd=0,a=1,b=1 --validate-gains " +
                         dir.file("first.json") + " --out " + dir.file("t.json"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_THAT(t.out, HasSubstr("Held-out, --validate-gains Kp=0.5,Ki=0.5,Kd=0,a=1,b=1: mean "));
  const nlohmann::json sets = read_json(dir.file("t.json"))["robust"]["validation_gains"];
  ASSERT_EQ(sets.size(), 2u);
  const auto s = run_cli("simulate " + plant + "--gains Kp=0.5,Ki=0.5,Kd=0,a=1,b=1 " + robust + "--draws 30 --seed 7 --out " +
                         dir.file("d"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json summary = read_json(dir.file("d/draws.json"));
  EXPECT_EQ(sets[0]["label"], "Kp=0.5,Ki=0.5,Kd=0,a=1,b=1");
  for (const char* key : {"mean", "p50", "p90", "cvar90", "worst", "worst_draw", "diverged_fraction", "draws"}) {
    EXPECT_EQ(sets[0][key].dump(), summary[key].dump()) << key;
  }
  // The first run's optimum, given by its file: scored as that run's own held-out report said.
  const nlohmann::json own = read_json(dir.file("first.json"));
  EXPECT_EQ(sets[1]["costs"].dump(), own["robust"]["validation"]["costs"].dump());
  EXPECT_EQ(sets[1]["gains"].dump(), own["gains"].dump());
}

TEST(CliPlantDraws, ThreadsChangeNoBitAndAnotherSeedOtherDraws) {
  TempDir dir;
  const std::string base = "simulate --plant fluid_tank --horizon 100 --gains Kp=-0.002934,Ki=0.01030,Kd=0.05335,a=0.9,b=0.5 "
                           "--uncertainty b0=0.2,L=0.2 --draws 20 ";
  for (const char* threads : {"1", "2"}) {
    const auto s = run_cli(base + "--threads " + std::string(threads) + " --out " + dir.file(threads));
    ASSERT_EQ(s.exit_code, 0) << s.err;
  }
  EXPECT_EQ(read_file(dir.file("1/draws.csv")), read_file(dir.file("2/draws.csv")));
  EXPECT_EQ(read_file(dir.file("1/draws.json")), read_file(dir.file("2/draws.json")));
  const auto other = run_cli(base + "--seed 2 --out " + dir.file("3"));
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(read_file(dir.file("1/draws.csv")), read_file(dir.file("3/draws.csv")));
  EXPECT_EQ(read_json(dir.file("1/draws.json"))["gains"]["Kp"].get<double>(), -0.002934);
}

}  // namespace
}  // namespace fopid
