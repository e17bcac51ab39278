// `fopid_tune simulate` end to end: files, header, keys, exit codes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/output_fixtures.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::names_in;
using testing_support::refused_in_one_line;
using testing_support::run_cli;
using testing_support::TempDir;

TEST(CliSimulate, WritesTracesAndMetricsForAllScenarios) {
  TempDir dir;
  const auto r = run_cli("simulate --scenario all --gains Kp=5.7632,Ki=0.005596,Kd=3.296,a=0.893,b=0.394 --out " +
                         dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| circle |"));
  for (const char* id : {"circle", "s_shape", "lemniscate", "line", "line_disturbed"}) {
    const std::string csv = testing_support::read_file(dir.file(std::string("out/") + id + ".csv"));
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,x_d,y_d,theta_d,x,y,theta,e_x,e_y,e_theta,v,omega,tau_R,tau_L") << id;
  }
  const std::string lemniscate = testing_support::read_file(dir.file("out/lemniscate.csv"));
  EXPECT_EQ(std::count(lemniscate.begin(), lemniscate.end(), '\n'), 501);  // header + 500 samples
  const auto metrics = nlohmann::json::parse(testing_support::read_file(dir.file("out/metrics.json")));
  EXPECT_EQ(metrics["gains"]["Kp"], 5.7632);
  EXPECT_TRUE(metrics["settings"].is_object());
  double total = 0;
  for (const char* id : {"circle", "s_shape", "lemniscate", "line", "line_disturbed"}) {
    const auto& m = metrics["scenarios"][id];
    for (const char* key : {"iae", "ise", "itae", "itse", "max_abs_error", "final_error"}) {
      ASSERT_TRUE(m[key].is_object()) << id << " " << key;
      EXPECT_EQ(m[key].size(), 3u);
      for (const char* channel : {"x", "y", "theta"}) EXPECT_TRUE(m[key][channel].is_number()) << channel;
    }
    EXPECT_TRUE(m["diverged"].is_boolean());
    total += m["cost"].get<double>();
  }
  EXPECT_DOUBLE_EQ(metrics["total_cost"].get<double>(), total);
}

// The tables of a simulate run, before its verdict. The verdict of `--gains paper` has one check
// more than that of the same five numbers from elsewhere: whether they sit on a bound of the box
// they were tuned in (the paper's box, known only by that name; docs/deploying.md).
std::string tables_before_verdict(const std::string& out) {
  return out.substr(0, out.find("Deployability of these gains"));
}

void expect_same_gains_verdict(const std::string& paper, const std::string& other) {
  EXPECT_EQ(tables_before_verdict(other), tables_before_verdict(paper));
  EXPECT_THAT(paper, HasSubstr("FAIL  inside the box"));
  EXPECT_THAT(other, Not(HasSubstr("inside the box")));
  for (const char* check : {"FAIL  discrete phase margin: 5.804 deg", "FAIL  discrete Ms: 9.955",
                            "ok    steady error: circle: 0.03055 m"}) {
    EXPECT_THAT(paper, HasSubstr(check));
    EXPECT_THAT(other, HasSubstr(check));
  }
}

TEST(CliSimulate, PaperGainsAndFileGainsAgree) {
  TempDir dir;
  testing_support::write_file(dir.file("g.json"), R"({"Kp": 5.7632, "Ki": 0.005596, "Kd": 3.296, "a": 0.893, "b": 0.394})");
  const auto a = run_cli("simulate --scenario circle --gains paper");
  const auto b = run_cli("simulate --scenario circle --gains " + dir.file("g.json"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  expect_same_gains_verdict(a.out, b.out);
}

TEST(CliSimulate, AReusedFolderLosesTheTracesOfTheLastRunNotTheUsersFiles) {
  TempDir dir;
  const std::string out = dir.file("out");
  ASSERT_EQ(run_cli("simulate --scenario all --out " + out).exit_code, 0);
  testing_support::write_file(out + "/notes.txt", "mine");
  const auto r = run_cli("simulate --scenario circle --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(names_in(out),
            (std::vector<std::string>{".fopid_tune-simulate-files", "circle.csv", "metrics.json", "notes.txt"}));
  const auto metrics = nlohmann::json::parse(testing_support::read_file(out + "/metrics.json"));
  EXPECT_EQ(metrics["scenario_ids"], nlohmann::json::array({"circle"}));
}

TEST(CliSimulate, MetricsRecordTheSchemaAndTheScenariosInTheOrderRun) {
  TempDir dir;
  ASSERT_EQ(run_cli("simulate --scenario line,circle --out " + dir.file("out")).exit_code, 0);
  const auto metrics = nlohmann::json::parse(testing_support::read_file(dir.file("out/metrics.json")));
  EXPECT_EQ(metrics["schema"], "fopid-tune/simulation/2");
  EXPECT_EQ(metrics["scenario_ids"], nlohmann::json::array({"line", "circle"}));
  EXPECT_EQ(metrics["metric_units"]["ise"], nlohmann::json({{"x", "m^2 s"}, {"y", "m^2 s"}, {"theta", "rad^2 s"}}));
}

TEST(CliSimulate, GainsAsFiveBareValuesOrAMetricsFileAreTheSameGains) {
  TempDir dir;
  const auto named = run_cli("simulate --scenario circle --gains paper --out " + dir.file("out"));
  ASSERT_EQ(named.exit_code, 0) << named.err;
  const auto bare = run_cli("simulate --scenario circle --gains 5.7632,0.005596,3.296,0.893,0.394");
  const auto from_metrics = run_cli("simulate --scenario circle --gains " + dir.file("out/metrics.json"));
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  ASSERT_EQ(from_metrics.exit_code, 0) << from_metrics.err;
  expect_same_gains_verdict(named.out, bare.out);
  expect_same_gains_verdict(named.out, from_metrics.out);
}

TEST(CliSimulate, AnOutThatCannotBeAFolderIsRefusedBeforeTheWork) {
  TempDir dir;
  testing_support::write_file(dir.file("file"), "x");
  const auto r = run_cli("simulate --scenario circle --out " + dir.file("file"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out = " + dir.file("file") + ": cannot write"));
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(testing_support::read_file(dir.file("file")), "x");
}

// A signal test (its own CTest entry).
TEST(SimulateSignal, SigintWritesNothingAndExits130) {
  TempDir dir;
  // Eight circles of 3000 s with the full-memory operator: a run that cannot end before the
  // signal, and that a lost signal ends within a minute.
  std::string scenarios;
  for (int i = 0; i < 8; ++i) {
    std::string text = testing_support::read_file(testing_support::source_path("scenarios/circle.json"));
    text.replace(text.find("\"horizon_s\": 63"), 15, "\"horizon_s\": 3000");
    text.replace(text.find("\"id\": \"circle\""), 14, "\"id\": \"long" + std::to_string(i) + "\"");
    testing_support::write_file(dir.file("long" + std::to_string(i) + ".json"), text);
    scenarios += (i == 0 ? "" : ",") + dir.file("long" + std::to_string(i) + ".json");
  }
  const std::string out = dir.file("out");
  testing_support::Background run({"simulate", "--scenario", scenarios, "--out", out}, dir.file("o.txt"),
                                  dir.file("e.txt"));
  ASSERT_TRUE(run.started());
  // The folder is made, before the work, once the signal handlers are in place.
  ASSERT_TRUE(testing_support::wait_until(run, [&] { return std::filesystem::exists(out); }));
  run.signal(SIGINT);
  const int status = run.wait();
  ASSERT_TRUE(WIFEXITED(status)) << "killed by SIGINT instead of stopping";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(testing_support::read_file(dir.file("o.txt")), "");
  EXPECT_EQ(testing_support::read_file(dir.file("e.txt")), "fopid_tune: interrupted; nothing written\n");
  EXPECT_FALSE(std::filesystem::exists(out));
}

struct BadCall {
  std::string arguments;
  std::string message;
};
// Readable test names in ctest.
inline void PrintTo(const BadCall& p, std::ostream* os) { *os << p.arguments; }


class CliSimulateBadInput : public ::testing::TestWithParam<BadCall> {};

TEST_P(CliSimulateBadInput, OneLineExitTwoNoOutput) {
  TempDir dir;
  const auto r = run_cli("simulate " + GetParam().arguments + " --out " + dir.file("out"));
  EXPECT_TRUE(refused_in_one_line(r, GetParam().message));
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/metrics.json")));
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, CliSimulateBadInput,
    ::testing::Values(BadCall{"--scenario cirle", "--scenario = \"cirle\": unknown scenario"},
                      BadCall{"--scenario /nonexistent/x.json", "/nonexistent/x.json: file not found"},
                      BadCall{"--gains Kp=1,Ki=1", "Kd is missing"},
                      BadCall{"--gains Kp=x,Ki=1,Kd=1,a=1,b=1", "--gains Kp = \"x\": must be a number"},
                      BadCall{"--gains Kq=1", "unknown parameter \"Kq\""},
                      BadCall{"--gains 5,0,3", "--gains = \"5,0,3\": expected five values Kp,Ki,Kd,a,b"},
                      BadCall{"--criterion iaee", "--criterion = \"iaee\": unknown criterion"},
                      BadCall{"--fractional fft", "--fractional = \"fft\": unknown fractional operator"},
                      BadCall{"--substeps 0", "--substeps = 0: must be in [1, 10000]"},
                      BadCall{"--tau-max -1", "--tau-max = -1: must be > 0"},
                      BadCall{"--error-cap 0", "--error-cap = 0: must be > 0"},
                      BadCall{"--memory-length 0", "--memory-length = 0"},
                      BadCall{"--substeps ten", "--substeps"},
                      BadCall{"--frobnicate 3", "frobnicate"}));

TEST(CliSimulate, BadScenarioFileExitsTwoNamingTheField) {
  TempDir dir;
  std::string text = testing_support::read_file(testing_support::source_path("scenarios/circle.json"));
  text.replace(text.find("\"horizon_s\": 63"), 15, "\"horizon_s\": -3");
  testing_support::write_file(dir.file("bad.json"), text);
  const auto r = run_cli("simulate --scenario " + dir.file("bad.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.json: horizon_s = -3: must be > 0"));
}

}  // namespace
}  // namespace fopid
