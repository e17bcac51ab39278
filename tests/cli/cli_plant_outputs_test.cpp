// plot, export and report on a plant's loop, from the command line. The figures are decoded (PNG
// of the terminal's size, not blank, each line's colour drawn); their data are checked against
// computations written here: L(jω) typed out with std::complex (tests/support/exact_loop.hpp), the
// crossover and phase margin marked in the script against its bisection, the response's IAE
// integrated from the plotted trace against the second implementation's (plant_model.py) value.
// The export's kernel against the closed form of the BDF2 quadrature of Kp + Ki/s; the report's
// margins against the exact loop.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/exact_loop.hpp"
#include "support/figure_checks.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::Complex;
using testing_support::exact;
using testing_support::is_figure;
using testing_support::jw;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::run_cli;
using testing_support::shell_word;
using testing_support::TempDir;

constexpr const char* kLag = "1/(s+1)^3";
constexpr const char* kPidtunePi = "Kp=1.14,Ki=0.454,Kd=0,a=1,b=1";  // MATLAB pidtune's PI for the lag
// plant_model.py's IAE of that loop (docs/plants.md §8: the exact ODE, RK4 at a fifth of the step).
constexpr double kPidtunePiIae = 2.50189;

Complex lag_pi(double w) {
  const Complex s = jw(w);
  return (1.14 + 0.454 / s) / ((s + 1.0) * (s + 1.0) * (s + 1.0));
}

std::vector<std::vector<double>> csv_rows(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// The number after `prefix` in `text` (the first occurrence).
double number_after(const std::string& text, const std::string& prefix) {
  const auto at = text.find(prefix);
  EXPECT_NE(at, std::string::npos) << prefix;
  return at == std::string::npos ? NAN : std::stod(text.substr(at + prefix.size()));
}

double wrapped_degrees(double deg) { return std::remainder(deg, 360.0); }

TEST(CliPlantPlot, FiguresOfGainsOnAPlant) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto r = run_cli("plot --plant " + shell_word(kLag) + " --gains " + kPidtunePi + " --task both --format png --out " +
                         dir.file("fig"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("wrote 4 figures"));
  EXPECT_TRUE(is_figure(dir.file("fig/setpoint_response.png"), 900, 700, {"#0072B2", "#D55E00"}));
  EXPECT_TRUE(is_figure(dir.file("fig/load_response.png"), 900, 700, {"#0072B2", "#D55E00", "#009E73"}));
  EXPECT_TRUE(is_figure(dir.file("fig/bode.png"), 900, 700, {"#0072B2", "#D55E00"}));
  EXPECT_TRUE(is_figure(dir.file("fig/nyquist.png"), 800, 700, {"#0072B2", "#D55E00", "#009E73"}));

  // The response drawn: its IAE by the trapezoidal rule over the plotted e (row 0 the right limit).
  const auto trace = csv_rows(dir.file("fig/data/setpoint.csv"));
  ASSERT_GT(trace.size(), 1000u);
  double iae = 0.0;
  for (std::size_t i = 1; i < trace.size(); ++i) {
    iae += 0.5 * (trace[i][0] - trace[i - 1][0]) * (std::abs(trace[i][3]) + std::abs(trace[i - 1][3]));
  }
  EXPECT_NEAR(iae / kPidtunePiIae, 1.0, 1e-3);
  EXPECT_DOUBLE_EQ(trace.back()[0], 60.0);  // 20 time scales of the lag

  // The Bode data: |L| and ∠L of the exact loop at every frequency drawn.
  const auto loop = csv_rows(dir.file("fig/data/loop_continuous.csv"));
  ASSERT_EQ(loop.size(), 800u);
  for (const auto& row : loop) {
    const Complex L = lag_pi(row[0]);
    EXPECT_NEAR(row[1] / std::abs(L), 1.0, 1e-8) << row[0];
    EXPECT_NEAR(wrapped_degrees(row[2] - std::arg(L) * 180.0 / M_PI), 0.0, 1e-6) << row[0];
  }
  // The marks: the crossover's line and the phase margin's label, against the exact loop's.
  const auto reference = exact(lag_pi, 1e3);
  const std::string script = read_file(dir.file("fig/plots.gp"));
  EXPECT_NEAR(number_after(script, "set arrow 1 from ") / reference.crossover, 1.0, 1e-3);
  EXPECT_NEAR(number_after(script, "\" PM "), reference.phase_margin_deg, 0.1);
  EXPECT_NEAR(number_after(script, "Ms ") / reference.ms, 1.0, 5e-3);
}

TEST(CliPlantPlot, TheDeadTimeTurnsThePhase) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto r = run_cli("plot --plant fluid_tank --gains Kp=-0.002934,Ki=0.01030,Kd=0.05335,a=0.9,b=0.5 --horizon 300 "
                         "--format png --out " + dir.file("fig"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto tank = [](double w) {
    const Complex s = jw(w);
    const Complex C = -0.002934 + 0.01030 * std::pow(s, -0.9) + 0.05335 * std::pow(s, 0.5);
    return C * 66.16 * std::exp(-1.93 * s) / (12.72 * std::pow(s, 0.5) + 1.0);
  };
  for (const auto& row : csv_rows(dir.file("fig/data/loop_continuous.csv"))) {
    const Complex L = tank(row[0]);
    EXPECT_NEAR(row[1] / std::abs(L), 1.0, 1e-8) << row[0];
    EXPECT_NEAR(wrapped_degrees(row[2] - std::arg(L) * 180.0 / M_PI), 0.0, 1e-6) << row[0];
  }
  // The published design: crossover 0.1 rad/s, phase margin 60°.
  const std::string script = read_file(dir.file("fig/plots.gp"));
  EXPECT_NEAR(number_after(script, "set arrow 1 from "), 0.1, 1e-3);
  EXPECT_NEAR(number_after(script, "\" PM "), 60.0, 0.1);
  EXPECT_TRUE(is_figure(dir.file("fig/bode.png"), 900, 700, {"#0072B2"}));
}

// tune --plant, briefly: a result file (PI on the lag, a box whose Kp bound binds).
std::string tuned(const TempDir& dir, const std::string& extra = "") {
  const std::string file = dir.file("pi.json");
  const auto r = run_cli("tune --plant " + shell_word(kLag) + " --fix Kd=0,a=1,b=1 --bounds Kp=0:0.8,Ki=0:2 --budget 120 "
                         "--seed 1 --quiet --out " + file + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return file;
}

TEST(CliPlantPlot, FiguresOfATuneResultAreThoseOfItsGains) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const std::string result = tuned(dir);
  const auto j = nlohmann::json::parse(read_file(result));
  const auto r = run_cli("plot " + result + " --format png,svg --out " + dir.file("fig"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("wrote 6 figures"));
  EXPECT_TRUE(is_figure(dir.file("fig/setpoint_response.png"), 900, 700, {"#0072B2", "#D55E00"}));
  EXPECT_THAT(read_file(dir.file("fig/bode.svg")), HasSubstr("<svg"));
  // The trace drawn is simulate's for the recorded gains, sample for sample.
  std::string gains;
  for (const char* name : {"Kp", "Ki", "Kd", "a", "b"}) {
    char text[64];
    std::snprintf(text, sizeof text, "%s%s=%.17g", gains.empty() ? "" : ",", name, j["gains"][name].get<double>());
    gains += text;
  }
  const auto s = run_cli("simulate --plant " + shell_word(kLag) + " --gains " + gains + " --out " + dir.file("sim"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(read_file(dir.file("fig/data/setpoint.csv")), read_file(dir.file("sim/setpoint.csv")));
}

TEST(CliPlantPlot, BadInputIsRefusedInOneLine) {
  TempDir dir;
  const std::string out = " --out " + dir.file("fig");
  EXPECT_TRUE(refused_in_one_line(run_cli("plot --plant " + shell_word(kLag) + out), "--gains: with --plant"));
  EXPECT_TRUE(refused_in_one_line(run_cli("plot --plant " + shell_word(kLag) + " --gains " + kPidtunePi + " --scenario circle" + out),
                                  "--scenario = \"circle\": a flag of the robot"));
  EXPECT_TRUE(refused_in_one_line(run_cli("plot --plant " + shell_word(kLag) + " --gains Kp=1,Ti=1,Td=0,nu=1,N=10" + out),
                                  "Ti is a gain of fopid_series"));
  EXPECT_TRUE(refused_in_one_line(run_cli("plot --gains paper --task load" + out), "--task = \"load\": a flag of a plant's loop"));
  const std::string result = tuned(dir);
  EXPECT_TRUE(refused_in_one_line(run_cli("plot " + result + " --plant " + shell_word(kLag) + out),
                                  "--plant: only with --gains"));
  EXPECT_TRUE(refused_in_one_line(run_cli("plot " + result + " --horizon 10" + out), "--horizon"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("fig")));
}

// The BDF2 quadrature of Kp + Ki/s at step h: A_j = Kp δ_j0 + Ki h (1 − 3^−(j+1)) (1/δ(ζ) =
// 2/((3 − ζ)(1 − ζ)) in partial fractions), B = 1.
TEST(CliPlantExport, TheKernelIsTheQuadratureOfTheController) {
  TempDir dir;
  const auto r = run_cli("export --plant " + shell_word(kLag) + " --gains " + kPidtunePi +
                         " --sample-time 0.02 --format json --out " + dir.file("pi.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("closed loop on the tasks: IAE"));
  const auto j = nlohmann::json::parse(read_file(dir.file("pi.json")));
  EXPECT_EQ(j["schema"], "fopid-tune/plant-export/1");
  EXPECT_EQ(j["sample_time_s"], 0.02);
  EXPECT_EQ(j["memory_samples"], 3001);  // 60 s at 0.02 s, and t = 0
  const auto& a = j["error_kernel"];
  ASSERT_EQ(a.size(), 3001u);
  for (std::size_t k = 0; k < a.size(); k += 250) {
    const double expected = (k == 0 ? 1.14 : 0.0) + 0.454 * 0.02 * (1.0 - std::pow(3.0, -static_cast<double>(k + 1)));
    EXPECT_NEAR(a[k].get<double>(), expected, 1e-14) << k;
  }
  EXPECT_EQ(j["output_kernel"], nlohmann::json::array({1.0}));
  // The closed loop of the export: the criterion of the tool's run to rounding, and near the
  // second implementation's (the step is 0.02 s here, not the default 0.015 s).
  EXPECT_LT(j["closed_loop"]["relative_difference"].get<double>(), 1e-10);
  EXPECT_NEAR(j["closed_loop"]["exported_cost"].get<double>() / kPidtunePiIae, 1.0, 1e-3);
}

TEST(CliPlantExport, AResultIsExportedWithItsCommandAndAShortMemoryShows) {
  TempDir dir;
  const std::string result = tuned(dir);
  const auto r = run_cli("export " + result + " --format c --out " + dir.file("c.h"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string header = read_file(dir.file("c.h"));
  EXPECT_THAT(header, HasSubstr("// Tuned with: "));
  EXPECT_THAT(header, HasSubstr("#define FOPID_PLANT_SAMPLE_TIME_S 0.014999999999999999"));
  EXPECT_THAT(header, HasSubstr("fopid_plant_step(fopid_plant_state *s, double error)"));
  // A memory of 10 samples forgets the integral: the closed loop says so.
  const auto shortened = run_cli("export " + result + " --memory 10 --format json --out " + dir.file("m.json"));
  ASSERT_EQ(shortened.exit_code, 0) << shortened.err;
  const auto j = nlohmann::json::parse(read_file(dir.file("m.json")));
  EXPECT_GT(j["closed_loop"]["relative_difference"].get<double>(), 1e-2);
}

TEST(CliPlantExport, BadInputIsRefusedInOneLine) {
  TempDir dir;
  const std::string out = " --out " + dir.file("x.h");
  const std::string plant = "export --plant " + shell_word(kLag) + " --gains " + kPidtunePi;
  EXPECT_TRUE(refused_in_one_line(run_cli(plant + " --format c --precision float" + out),
                                  "--precision = \"float\": a plant's controller is exported in double only"));
  EXPECT_TRUE(refused_in_one_line(run_cli(plant + " --format pdf" + out), "--format = \"pdf\": unknown format"));
  EXPECT_TRUE(refused_in_one_line(run_cli(plant + " --format c --memory 0" + out), "--memory = 0: must be in [1, 1000000]"));
  EXPECT_TRUE(refused_in_one_line(run_cli("export --plant fluid_tank --gains " + std::string(kPidtunePi) +
                                          " --sample-time 0.5 --format c" + out),
                                  "--sample-time = 0.5: the dead time 1.93 s must be a whole number of steps"));
  EXPECT_TRUE(refused_in_one_line(run_cli(plant + " --format c --robot robot.json" + out), "--robot"));
  const std::string result = tuned(dir);
  EXPECT_TRUE(refused_in_one_line(run_cli("export " + result + " --plant " + shell_word(kLag) + " --gains " + kPidtunePi +
                                          " --format c" + out),
                                  "with --plant the controller is --gains; give a file or --plant, not both"));
  EXPECT_TRUE(refused_in_one_line(run_cli("export " + result + " --task load --format c" + out),
                                  "--task = \"load\": not used with a plant file"));
  EXPECT_TRUE(refused_in_one_line(run_cli("export --format c --gains " + std::string(kPidtunePi) + out), "--gains"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.h")));
}

TEST(CliPlantReport, APlantTuningsReportAndItsWarnings) {
  TempDir dir;
  const std::string result = tuned(dir);
  const auto r = run_cli("report " + result + " --out " + dir.file("r.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The box's Kp <= 0.8 binds (the unconstrained optimum is Kp 1.58): said on the terminal.
  EXPECT_THAT(r.err, HasSubstr("Warning: " + result + ": Kp = "));
  EXPECT_THAT(r.err, HasSubstr("is at its upper bound 0.8 of the box searched"));
  const std::string md = read_file(dir.file("r.md"));
  EXPECT_THAT(md, HasSubstr("# Plant tuning: `" + result + "`"));
  EXPECT_TRUE(std::regex_search(md, std::regex(R"(\| Kp \| 0\.(79|8)[0-9]* \| 0 \| 0\.8 \| \*\*at its upper bound\*\* \|)"))) << md;
  EXPECT_THAT(md, HasSubstr("**at its upper bound**"));
  EXPECT_THAT(md, HasSubstr("| Kd | 0 | 0 | 0 | fixed |"));
  // The margins of the reported gains against the exact loop.
  const auto j = nlohmann::json::parse(read_file(result));
  const double kp = j["gains"]["Kp"], ki = j["gains"]["Ki"];
  const auto loop = [&](double w) {
    const Complex s = jw(w);
    return (kp + ki / s) / ((s + 1.0) * (s + 1.0) * (s + 1.0));
  };
  const auto reference = exact(loop, 1e3);
  const std::regex row(R"(\| continuous \| ([0-9.e+-]+) \| ([0-9.e+-]+) \| [^|]+ \| ([0-9.e+-]+) \| ([0-9.e+-]+) \|)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(md, m, row)) << md;
  EXPECT_NEAR(std::stod(m[1]) / reference.crossover, 1.0, 1e-3);
  EXPECT_NEAR(std::stod(m[2]), reference.phase_margin_deg, 0.1);
  EXPECT_NEAR(std::stod(m[3]) / reference.ms, 1.0, 5e-3);
  EXPECT_NEAR(std::stod(m[4]) / reference.mt, 1.0, 5e-3);
}

TEST(CliPlantReport, AConstraintNotMetAndAnOvershootAreWarned) {
  TempDir dir;
  // A box of aggressive gains only, under an Ms limit no candidate in it meets.
  const std::string file = dir.file("hot.json");
  const auto t = run_cli("tune --plant " + shell_word(kLag) + " --fix Kd=0,a=1,b=1 --bounds Kp=3:4,Ki=2:3 "
                         "--max-sensitivity 1.2 --budget 40 --seed 1 --quiet --out " + file);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto r = run_cli("report " + file + " --out " + dir.file("r.md"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("the tuning's constraint Ms <= 1.2 with a stable loop is not met"));
  EXPECT_THAT(r.err, AnyOf(HasSubstr("the closed loop is unstable"), HasSubstr("overshoots by")));
  EXPECT_THAT(read_file(dir.file("r.md")), Not(HasSubstr("None.")));
}

}  // namespace
}  // namespace fopid

namespace fopid {
namespace {

// eval --plant: the costs tune --plant minimises and simulate --plant totals, bit for bit.
TEST(CliPlantEval, CostsAreTunesObjectiveAndSimulatesTotalBitForBit) {
  TempDir dir;
  const std::string result = tuned(dir);
  const auto tune = nlohmann::json::parse(read_file(result));
  nlohmann::json best = tune["gains"];
  // A batch of 9 (more than one lock-step group), the tuned gains among them, then errors.
  nlohmann::json batch = nlohmann::json::array();
  for (int i = 0; i < 9; ++i) {
    nlohmann::json g = {{"Kp", 0.3 + 0.1 * i}, {"Ki", 0.2 + 0.03 * i}, {"Kd", 0.0}, {"a", 1.0}, {"b", 1.0}};
    batch.push_back(i == 4 ? best : g);
  }
  const std::string input = best.dump() + "\n" + batch.dump() + "\n" +
                            R"({"Kp":1,"Ti":1,"Td":0,"nu":1,"N":10})" + "\n" + R"({"Kp":1,"Ki":1,"Kd":0,"a":2.5,"b":1})" + "\n";
  const auto r = run_cli("eval --plant " + shell_word(kLag) + " --threads 2", input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> answers;
  for (std::string line; std::getline(lines, line);) answers.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(answers.size(), 12u) << r.out;
  const double tuned_cost = tune["runs"][0]["best_cost"].get<double>();
  EXPECT_EQ(answers[0]["cost"].get<double>(), tuned_cost);
  EXPECT_EQ(answers[0]["tasks"]["setpoint"].get<double>(), tuned_cost);
  EXPECT_EQ(answers[5]["cost"].get<double>(), tuned_cost);  // batch element 4
  EXPECT_THAT(answers[10]["error"].get<std::string>(), HasSubstr("line 3:"));
  EXPECT_THAT(answers[11]["error"].get<std::string>(), HasSubstr("line 4: a = 2.5: must be in (0, 2]"));
  // Each batch element against simulate --plant's total_cost on both tasks.
  const auto both = run_cli("eval --plant " + shell_word(kLag) + " --task both --criterion ise", batch.dump() + "\n");
  ASSERT_EQ(both.exit_code, 0) << both.err;
  for (int i : {0, 8}) {
    std::string gains;
    for (const char* name : {"Kp", "Ki", "Kd", "a", "b"}) {
      char text[64];
      std::snprintf(text, sizeof text, "%s%s=%.17g", gains.empty() ? "" : ",", name, batch[i][name].get<double>());
      gains += text;
    }
    const std::string out = dir.file("sim" + std::to_string(i));
    const auto s = run_cli("simulate --plant " + shell_word(kLag) + " --task both --criterion ise --gains " + gains + " --out " + out);
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const auto metrics = nlohmann::json::parse(read_file(out + "/metrics.json"));
    std::istringstream each(both.out);
    std::string line;
    for (int k = 0; k <= i; ++k) std::getline(each, line);
    const auto answer = nlohmann::json::parse(line);
    EXPECT_EQ(answer["cost"].get<double>(), metrics["total_cost"].get<double>()) << i;
    EXPECT_EQ(answer["tasks"]["load"].get<double>(), metrics["tasks"]["load"]["cost"].get<double>()) << i;
  }
}

TEST(CliPlantEval, RobotFlagsAreRefusedWithAPlant) {
  EXPECT_TRUE(refused_in_one_line(run_cli("eval --plant " + shell_word(kLag) + " --scenario circle", ""),
                                  "--scenario = \"circle\": a flag of the robot"));
  EXPECT_TRUE(refused_in_one_line(run_cli("eval --plant " + shell_word(kLag) + " --samples 4", ""), "--samples = \"4\""));
  EXPECT_TRUE(refused_in_one_line(run_cli("eval --task load", ""), "--task = \"load\": a flag of a plant's loop"));
}

}  // namespace
}  // namespace fopid
