// The controller travels whole, end to end (issue 20, item 1): simulate, analyze, eval, plot and
// export on --gains of an offset-point tuning, of a --tau-max tuning and of an Oustaloup tuning
// give that tuning's numbers (not the paper law's, the unlimited robot's or GL's); a model flag
// beside the file overrides its value with one warning naming both; export and tune's
// --export, --export-header write the same bytes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::line_count;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::run_cli;
using testing_support::TempDir;

struct Tuning {
  std::string name;
  std::string flags;     // what the tuning was made with
  std::string recorded;  // a fragment of the settings it records
};

const Tuning kTunings[] = {
    {"offset_point", "--controller offset_point", "\"type\": \"offset_point\""},
    {"tau_max", "--tau-max 0.5", "\"tau_max_N_m\": 0.5"},
    {"oustaloup", "--fractional oustaloup --oustaloup-order 6 --band-high 20", "\"fractional\": \"oustaloup\""},
    {"loop_elements", "--derivative-filter 0.1 --latency 1 --torque-rate-limit 2 --channel-weights 1,1,0.5",
     "\"latency_samples\": 1"},
};

// The optimum of a short tuning on all five scenarios, and its cost.
struct Tuned {
  std::string file;
  double cost = 0;
  std::string gains;  // Kp,Ki,Kd,a,b
};

Tuned tune(const TempDir& dir, const Tuning& t) {
  Tuned out;
  out.file = dir.file(t.name + ".json");
  const auto r = run_cli("--scenario all --budget 40 --seed 2 --quiet " + t.flags + " --out " + out.file);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(out.file));
  out.cost = j["table1"]["optimal_cost"].get<double>();
  std::ostringstream gains;
  gains.precision(17);
  const auto& g = j["table1"]["optimal"];
  gains << g["Kp"].get<double>() << "," << g["Ki"].get<double>() << "," << g["Kd"].get<double>() << ","
        << g["a"].get<double>() << "," << g["b"].get<double>();
  out.gains = gains.str();
  return out;
}

double simulated_cost(const std::string& arguments, const TempDir& dir, const std::string& folder) {
  const auto r = run_cli("simulate " + arguments + " --out " + dir.file(folder));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "") << arguments;  // nothing overridden, nothing to warn about
  return nlohmann::json::parse(read_file(dir.file(folder + "/metrics.json")))["total_cost"].get<double>();
}

class EverySetting : public ::testing::TestWithParam<Tuning> {};

TEST_P(EverySetting, EveryCommandOnTheGainsOfATuningGivesThatTuningsNumbers) {
  const Tuning& t = GetParam();
  {
    TempDir dir;
    const Tuned tuned = tune(dir, t);
    EXPECT_THAT(read_file(tuned.file), HasSubstr(t.recorded));
    // simulate: the tuning's cost, bit for bit, and the same as the gains with the tuning's flags.
    EXPECT_EQ(simulated_cost("--gains " + tuned.file, dir, "restored"), tuned.cost);
    EXPECT_EQ(simulated_cost("--scenario all --gains " + tuned.gains + " " + t.flags, dir, "by_flags"), tuned.cost);
    // Without what the file records (the defaults), the gains cost something else: the spec matters.
    EXPECT_NE(simulated_cost("--scenario all --gains " + tuned.gains, dir, "bare"), tuned.cost);
    // eval: the candidate on stdin, evaluated with the file's controller.
    const auto e = run_cli("eval --gains " + tuned.file,
                           nlohmann::json::parse(read_file(tuned.file))["table1"]["optimal"].dump() + "\n");
    ASSERT_EQ(e.exit_code, 0) << e.err;
    EXPECT_EQ(nlohmann::json::parse(e.out)["cost"].get<double>(), tuned.cost);
    // analyze: the analysis of the gains with the tuning's flags, to the byte but the command.
    const auto a = run_cli("analyze --gains " + tuned.file + " --probe-horizon 200 --threads 1 --out " + dir.file("a.json"));
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const auto b = run_cli("analyze --gains " + tuned.gains + " " + t.flags + " --probe-horizon 200 --threads 1 --out " +
                           dir.file("b.json"));
    ASSERT_EQ(b.exit_code, 0) << b.err;
    auto ja = nlohmann::json::parse(read_file(dir.file("a.json")));
    auto jb = nlohmann::json::parse(read_file(dir.file("b.json")));
    ja.erase("command");
    jb.erase("command");
    ja["settings"].erase("scenario_selector");
    jb["settings"].erase("scenario_selector");
    EXPECT_EQ(ja, jb);
    // plot: the figures' data of the gains with the tuning's flags.
    const auto p = run_cli("plot --gains " + tuned.file + " --format svg --out " + dir.file("figs_a"));
    ASSERT_EQ(p.exit_code, 0) << p.err;
    const auto q = run_cli("plot --gains " + tuned.gains + " " + t.flags + " --format svg --out " + dir.file("figs_b"));
    ASSERT_EQ(q.exit_code, 0) << q.err;
    for (const char* data : {"data/circle_gains.csv", "data/line_disturbed_gains.csv"}) {
      EXPECT_EQ(read_file(dir.file(std::string("figs_a/") + data)), read_file(dir.file(std::string("figs_b/") + data)))
          << data;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(CliSpec, EverySetting, ::testing::ValuesIn(kTunings),
                         [](const ::testing::TestParamInfo<Tuning>& info) { return info.param.name; });

TEST(CliSpec, AModelFlagOverridesTheRecordedValueWithOneWarningNamingBoth) {
  TempDir dir;
  const Tuned tuned = tune(dir, kTunings[0]);  // the offset point
  const auto r = run_cli("simulate --gains " + tuned.file + " --controller paper --out " + dir.file("paper"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "fopid_tune: warning: --controller = paper overrides offset_point recorded in " + tuned.file + "\n");
  EXPECT_EQ(line_count(r.err), 1);
  // The flag's value stands: the paper's law on the offset point's gains.
  EXPECT_EQ(simulated_cost("--scenario all --gains " + tuned.gains, dir, "bare"),
            nlohmann::json::parse(read_file(dir.file("paper/metrics.json")))["total_cost"].get<double>());
  // One line per flag that changes something; a flag equal to the record changes nothing.
  const auto two = run_cli("simulate --gains " + tuned.file + " --controller offset_point --lookahead 0.3 --tau-max 0.4");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(line_count(two.err), 2) << two.err;
  EXPECT_THAT(two.err, HasSubstr("--lookahead = 0.3 overrides 0.2 recorded in"));
  EXPECT_THAT(two.err, HasSubstr("--tau-max = 0.4 overrides none recorded in"));
  EXPECT_THAT(two.err, Not(HasSubstr("--controller")));
}

TEST(CliSpec, AScenarioOfAnotherSampleTimeIsRefused) {
  TempDir dir;
  const Tuned tuned = tune(dir, kTunings[1]);
  auto line = nlohmann::json::parse(read_file(testing_support::source_path("scenarios/line.json")));
  line["sample_time_s"] = 0.05;
  line["id"] = "fast_line";
  testing_support::write_file(dir.file("fast_line.json"), line.dump());
  const auto r = run_cli("simulate --gains " + tuned.file + " --scenario " + dir.file("fast_line.json"));
  EXPECT_TRUE(refused_in_one_line(r, "scenario fast_line samples at T0 = 0.05 s, but the controller recorded in " +
                                         tuned.file + " runs at T0 = 0.1 s"))
      << r.err;
}

TEST(CliSpec, ExportWritesTheControllerAndItsClosedLoopCheckAndTunesShorthandsWriteTheSameBytes) {
  TempDir dir;
  const std::string result = dir.file("op.json");
  const auto r = run_cli("--scenario all --budget 40 --seed 2 --quiet --controller offset_point --out " + result +
                         " --export " + dir.file("tuned.json") + " --export-header " + dir.file("tuned.h"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = run_cli("export " + result + " --format json --out " + dir.file("exported.json"));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_THAT(json.out, HasSubstr("exported controller in double: cost "));
  const auto c = run_cli("export " + result + " --format c --out " + dir.file("exported.h"));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(read_file(dir.file("exported.json")), read_file(dir.file("tuned.json")));
  EXPECT_EQ(read_file(dir.file("exported.h")), read_file(dir.file("tuned.h")));
  const auto exported = nlohmann::json::parse(read_file(dir.file("exported.json")));
  EXPECT_LT(exported["closed_loop"]["relative_difference"].get<double>(), 1e-9);
  // The exported file restores whole: its gains with its controller cost the tuning's cost.
  const double cost = nlohmann::json::parse(read_file(result))["table1"]["optimal_cost"].get<double>();
  EXPECT_EQ(simulated_cost("--gains " + dir.file("exported.json"), dir, "from_export"), cost);
  // Re-exported from the gains file: the same controller.
  const auto again = run_cli("export " + dir.file("exported.json") + " --format c --out " + dir.file("again.h"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_file(dir.file("again.h")), read_file(dir.file("exported.h")));
  // In float the loss is measured, printed and recorded.
  const auto single = run_cli("export " + result + " --format json --precision float --out " + dir.file("float.json"));
  ASSERT_EQ(single.exit_code, 0) << single.err;
  EXPECT_THAT(single.out, HasSubstr("exported controller in float: cost "));
  EXPECT_THAT(single.out, HasSubstr(": the float loss)"));
  const auto f = nlohmann::json::parse(read_file(dir.file("float.json")));
  EXPECT_EQ(f["closed_loop"]["precision"], "float");
  EXPECT_GT(f["closed_loop"]["relative_difference"].get<double>(), 0.0);
  EXPECT_EQ(f["implementation"]["precision"], "float");
}

TEST(CliSpec, ExportRefusesWhatItCannotMake) {
  TempDir dir;
  const Tuned tuned = tune(dir, kTunings[0]);
  EXPECT_TRUE(refused_in_one_line(run_cli("export " + tuned.file + " --format yaml --out " + dir.file("x")),
                                  "--format = \"yaml\": unknown format (expected one of: json, c)"));
  EXPECT_TRUE(refused_in_one_line(run_cli("export " + tuned.file + " --format c --precision half --out " + dir.file("x")),
                                  "--precision = \"half\": unknown precision (expected one of: double, float)"));
  EXPECT_TRUE(refused_in_one_line(run_cli("export " + tuned.file + " --format c --memory 0 --out " + dir.file("x")),
                                  "--memory = 0: must be in [1, 1000000]"));
  EXPECT_TRUE(refused_in_one_line(
      run_cli("export " + tuned.file + " --fractional gl_short --format c --memory 300 --out " + dir.file("x")),
      "--memory = 300: only for full-memory GL (gl, gl_fft) and gl_blocked's blocks; gl_short keeps"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("x")));
}

TEST(CliSpec, TheStandaloneControllerRunsTheRecordedControllerAndFailsLoudly) {
  TempDir dir;
  const std::string program = std::string(FOPID_BUILD_DIR) + "/standalone_controller ";
  // The untuned offset-point gains exported with their law: the file runs what --offset-point runs.
  const auto e = run_cli("export 4,0.5,4,0.9,0.8 --controller offset_point --format json --out " + dir.file("op.json"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto from_file = testing_support::run_command(program + dir.file("op.json"));
  const auto built_in = testing_support::run_command(program + "--offset-point");
  EXPECT_EQ(from_file.exit_code, 0) << from_file.out;
  EXPECT_EQ(from_file.out, built_in.out);
  EXPECT_THAT(from_file.out, HasSubstr("tracks the line"));
  // Gains that cannot hold the line: it says so and its exit status says so too.
  testing_support::write_file(dir.file("weak.json"), R"({"Kp": 0.2, "Ki": 0, "Kd": 0.1, "a": 1, "b": 1})");
  const auto weak = testing_support::run_command(std::string(FOPID_BUILD_DIR) + "/standalone_controller " + dir.file("weak.json"));
  EXPECT_THAT(weak.out, HasSubstr("does NOT track the line"));
  EXPECT_EQ(weak.exit_code, 1);
  const auto bad = testing_support::run_command(std::string(FOPID_BUILD_DIR) + "/standalone_controller " + dir.file("none.json"));
  EXPECT_EQ(bad.exit_code, 2);
}

}  // namespace
}  // namespace fopid
