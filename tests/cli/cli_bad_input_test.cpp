// The catalogue of bad inputs (docs/bad-input.md): every flag of `tune` and `simulate`, every
// kind of bad scenario field and every kind of bad file. Each gets one line on stderr that names
// the input, its value and the rule, exit status 2, and leaves the outputs as they were: no new
// file anywhere in the test's folder, and the previous result untouched.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::rows;
using testing_support::run_cli;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::write_file;

constexpr const char* kPrevious = "previous result\n";

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// Every file and folder under `dir`, with each file's content (a file above 1 MiB, the sparse
// huge.json, by its size and time).
std::set<std::pair<std::string, std::string>> snapshot(const std::filesystem::path& dir) {
  std::set<std::pair<std::string, std::string>> entries;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    std::string content = e.is_directory() ? "(folder)" : "(other)";
    if (e.is_regular_file() && e.file_size() > (1u << 20)) {
      content = std::to_string(e.file_size()) + " bytes, " +
                std::to_string(e.last_write_time().time_since_epoch().count());
    } else if (e.is_regular_file()) {
      content = read_file(e.path().string());
    }
    entries.insert({e.path().string(), content});
  }
  return entries;
}

// The files the catalogue refers to as {dir}/NAME, and the previous outputs.
void make_fixtures(const TempDir& dir) {
  const std::string circle = read_file(source_path("scenarios/circle.json"));
  std::filesystem::create_directory(dir.file("a_folder"));
  write_file(dir.file("a_file"), "not a folder\n");
  write_file(dir.file("empty.json"), "");
  write_file(dir.file("blank.json"), "  \n\t\n");
  write_file(dir.file("truncated.json"), circle.substr(0, circle.size() / 2));
  std::string garbage;
  for (int i = 0; i < 256; ++i) garbage += static_cast<char>((i * 37 + 11) % 256);
  write_file(dir.file("garbage.json"), garbage);
  write_file(dir.file("array.json"), "[1, 2, 3]");
  write_file(dir.file("gains_missing_Kd.json"), R"({"Kp": 1, "Ki": 1, "a": 0.5, "b": 0.5})");
  write_file(dir.file("gains_typo.json"), R"({"Kp": 1, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5, "c": 1})");
  write_file(dir.file("gains_nan.json"), R"({"Kp": "nan", "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5})");
  write_file(dir.file("gains_inf.json"), R"({"Kp": 1e999, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5})");
  write_file(dir.file("gains_negative.json"), R"({"Kp": -2, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5})");
  write_file(dir.file("robot_bad_mass.json"), replace_all(read_file(source_path("scenarios/robot.json")),
                                                          "\"mass_kg\": 0.65", "\"mass_kg\": -1"));
  write_file(dir.file("result_like.json"), R"({"schema": "fopid-tune/result/1"})");
  write_file(dir.file("robot.json"), read_file(source_path("scenarios/robot.json")));
  write_file(dir.file("line.json"), read_file(source_path("scenarios/line.json")));
  write_file(dir.file("gains_ok.json"), R"({"Kp": 1, "Ki": 1, "Kd": 1, "a": 0.7, "b": 0.1})");
  // Uncertainty files, one per class of bad field (the library's catalogue: uncertainty_test.cpp).
  const std::string u = R"({"schema": "fopid-tune/uncertainty/1", )";
  write_file(dir.file("u_typo.json"), u + R"("default": {"mass_kgg": {"type": "fixed", "value": 1}}})");
  write_file(dir.file("u_inverted.json"), u + R"("default": {"mass_kg": {"type": "uniform", "low": 0.78, "high": 0.52}}})");
  write_file(dir.file("u_negative.json"), u + R"("default": {"pose_noise": {"x_m": -0.001, "y_m": 0, "theta_rad": 0}}})");
  write_file(dir.file("u_type.json"), u + R"("default": {"mass_kg": "heavy"}})");
  write_file(dir.file("u_scenario.json"), u + R"("default": {}, "scenarios": {"cirle": {}}})");
  write_file(dir.file("u_latency.json"), u + R"("default": {"latency_samples": {"type": "fixed", "value": 2000}}})");
  write_file(dir.file("u_filter.json"), u + R"("default": {"derivative_filter_s": {"type": "uniform", "low": -1, "high": 1}}})");
  write_file(dir.file("u_rate.json"), u + R"("default": {"torque_rate_limit_N_m_s": {"type": "fixed", "value": 0}}})");
  // A key twice: JSON leaves it undefined, and "last one wins" silently changed the robot.
  write_file(dir.file("gains_dup.json"), R"({"Kp": 1, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5, "Kp": 2})");
  write_file(dir.file("robot_dup.json"), replace_all(read_file(source_path("scenarios/robot.json")),
                                                     "\"mass_kg\": 0.65,", "\"mass_kg\": 0.65, \"mass_kg\": 500,"));
  write_file(dir.file("scenario_dup.json"), replace_all(circle, "\"mass_kg\": 0.65,", "\"mass_kg\": 0.65, \"mass_kg\": 500,"));
  nlohmann::json s_shape = nlohmann::json::parse(read_file(source_path("scenarios/s_shape.json")));
  s_shape["reference"]["segments"][1]["v_m_s"] = "@DUP@";
  write_file(dir.file("segments_dup.json"),
             replace_all(s_shape.dump(2), "\"v_m_s\": \"@DUP@\"", "\"v_m_s\": 0.1, \"v_m_s\": 0.2"));
  {
    // One byte more than an input may have (input_file.hpp), sparse: its size without its bytes.
    std::ofstream huge(dir.file("huge.json"), std::ios::binary);
    huge.seekp(256 << 20);
    huge.put('}');
  }
  // Outputs that are not regular files: a FIFO (a device needs root: cli_outputs_test.cpp).
  ::mkfifo(dir.file("a_fifo").c_str(), 0644);
  std::filesystem::create_symlink(dir.file("a_fifo"), dir.file("fifo_link"));
  std::filesystem::create_directory(dir.file("fifo_folder"));
  ::mkfifo(dir.file("fifo_folder/line.csv").c_str(), 0644);
  write_file(dir.file("out.json"), kPrevious);
  std::filesystem::create_symlink(dir.file("out.json"), dir.file("out_link.json"));
  std::filesystem::create_directory(dir.file("sim"));
  write_file(dir.file("sim/metrics.json"), kPrevious);
}

struct BadInput {
  std::string arguments;  // {dir} stands for the test's folder
  std::string message;    // {dir} too
};
std::string case_name(const BadInput& p) { return p.arguments; }

// Runs `command` (which has its own --out) and checks the one-line error and the untouched folder.
void expect_refused(const TempDir& dir, const std::string& command, const std::string& message) {
  const auto before = snapshot(dir.path());
  const auto r = run_cli(replace_all(command, "{dir}", dir.path().string()));
  EXPECT_TRUE(refused_in_one_line(r, replace_all(message, "{dir}", dir.path().string())));
  EXPECT_EQ(snapshot(dir.path()), before) << "a file was written or changed";
  EXPECT_EQ(read_file(dir.file("out.json")), kPrevious);
}

// `command`, then each of `defaults` whose flag the case does not give, then the case: last, so
// that a flag without its value ("--budget") is the last word.
std::string with_defaults(const std::string& command,
                          const std::vector<std::pair<std::string, std::string>>& defaults,
                          const std::string& arguments) {
  const auto gives = [&](const std::string& flag) {
    for (auto at = arguments.find(flag); at != std::string::npos; at = arguments.find(flag, at + 1)) {
      const auto next = at + flag.size();
      if (next == arguments.size() || arguments[next] == ' ' || arguments[next] == '=') return true;
    }
    return false;
  };
  std::string line = command;
  for (const auto& [flag, value] : defaults) {
    if (!gives(flag)) line += " " + flag + (value.empty() ? "" : " " + value);
  }
  return line + " " + arguments;
}

// A table's cases, each in its own folder with the fixtures, several at a time (one CTest entry a
// table); in the sanitizer build a sample of them (for_each_case_in_parallel).
template <typename Case>
void run_catalogue(const std::vector<Case>& cases, void (*check)(const Case&)) {
  testing_support::for_each_case_in_parallel<Case>(cases, check, [](const Case& c) { return case_name(c); });
}

// ---- tune --------------------------------------------------------------------------------------

void check_tune_flag(const BadInput& bad) {
  TempDir dir;
  make_fixtures(dir);
  const std::string command = with_defaults(
      "tune", {{"--quiet", ""}, {"--scenario", "line"}, {"--budget", "20"}, {"--out", "{dir}/out.json"}},
      bad.arguments);
  expect_refused(dir, command, bad.message);
}

const char* const kTuneFlagCases[][2] = {
    // --budget: missing, wrong type, empty, out of range, too large for its type
    {"--budget", "--budget: 1 required INT missing"},
    {"--budget many", "--budget = \"many\": must be a whole number"},
    {"--budget ''", "--budget = \"\": must be a whole number"},
    {"--budget 1e3", "--budget = \"1e3\": must be a whole number"},
    {"--budget 2.5", "--budget = \"2.5\": must be a whole number"},
    {"--budget 0", "--budget = 0: must be >= 1"},
    {"--budget -5", "--budget = -5: must be >= 1"},
    {"--budget 10000001", "--budget = 10000001: must be <= 10000000"},
    {"--budget 99999999999999999999", "--budget = \"99999999999999999999\": must be a whole number in [1, 10000000]"},
    // --seed: negative and too large would wrap around in CLI11
    {"--seed -1", "--seed = \"-1\": must be a whole number in [0, 18446744073709551615]"},
    {"--seed 18446744073709551616", "--seed = \"18446744073709551616\": must be a whole number in [0, 18446744073709551615]"},
    {"--seed 1.5", "--seed = \"1.5\": must be a whole number"},
    {"--seed ''", "--seed = \"\": must be a whole number"},
    // --threads: negative, absurd (OpenMP would crash), wrong type
    {"--threads -1", "--threads = -1: must be in [0, 1024] (0: all cores)"},
    {"--threads 100000000", "--threads = 100000000: must be in [0, 1024] (0: all cores)"},
    {"--threads two", "--threads = \"two\": must be a whole number"},
    {"--threads 3000000000", "--threads = \"3000000000\": must be a whole number in [0, 1024] (0: all cores)"},
    {"--population 99999999999", "--population = \"99999999999\": must be a whole number, 0 (the optimiser's default) or in [4, 100000]"},
    // --rank-timeout (checked in one process as under mpirun): not a positive finite number
    {"--rank-timeout 0", "--rank-timeout = 0: must be a number of seconds > 0"},
    {"--rank-timeout -5", "--rank-timeout = -5: must be a number of seconds > 0"},
    {"--rank-timeout nan", "--rank-timeout = \"nan\": must be a finite number"},
    // --population
    {"--population 2", "--population = 2: must be 0 (the optimiser's default) or >= 4"},
    {"--population -1", "--population = -1: must be 0 (the optimiser's default) or >= 4"},
    {"--population 50", "--population = 50: must be <= 100000 and <= --budget (20)"},
    {"--budget 200000 --population 100001", "--population = 100001: must be <= 100000"},
    {"--population x", "--population = \"x\": must be a whole number"},
    // --optimizer
    {"--optimizer pso2", "--optimizer = \"pso2\": unknown optimiser (expected one of: ea, crs2, isres, esch, neldermead, sbplx, cmaes, xnes, pso, sade, de1220, gaco, nsga2, random)"},
    {"--optimizer ea,cmaes2", "--optimizer = \"cmaes2\": unknown optimiser"},
    {"--optimizer ea,", "--optimizer = \"\": unknown optimiser"},
    {"--optimizer ea,crs2,ea", "--optimizer: \"ea\" is given twice (its second run, on the same seed, would repeat the first)"},
    {"--optimizer cmaes --population 4", "--population = 4: cmaes needs at least 5"},
    {"--optimizer every --population 6", "--population = 6: sade needs at least 7"},
    {"--optimizer nsga2 --population 10", "--population = 10: nsga2 needs a multiple of 4 of at least 8"},
    {"--optimizer EA", "--optimizer = \"EA\": unknown optimiser"},
    {"--optimizer ''", "--optimizer = \"\": unknown optimiser"},
    {"--optimizer", "--optimizer: 1 required TEXT missing"},
    // --bounds: low > high, not finite, unknown name, bad syntax, outside the allowed range
    {"--bounds Kp=5:1", "--bounds Kp=5:1: lower bound 5 > upper bound 1"},
    {"--bounds Kp=nan:1", "--bounds Kp lower bound = \"nan\": must be a finite number"},
    {"--bounds Kp=0:1e999", "--bounds Kp upper bound = \"1e999\": must be a finite number"},
    {"--bounds Kp=0:inf", "--bounds Kp upper bound = \"inf\": must be a finite number"},
    {"--bounds Kx=0:1", "--bounds: unknown parameter \"Kx\" (expected Kp, Ki, Kd, a, b)"},
    {"--bounds Kp=0", "--bounds Kp=0: expected LOW:HIGH"},
    {"--bounds Kp", "--bounds item \"Kp\": expected NAME=LOW:HIGH"},
    {"--bounds Kp=a:b", "--bounds Kp lower bound = \"a\": must be a number"},
    {"--bounds b=0:3", "--bounds b=0:3: orders must lie in [0, 2]"},
    {"--bounds Kd=-1:3", "--bounds Kd=-1:3: gains must be >= 0"},
    {"--bounds ''", "--bounds = \"\": must not be empty"},
    // --initial: outside the bounds, not finite, missing parameter, bad files
    {"--initial Kp=30,Ki=1,Kd=1,a=0.7,b=0.1", "--initial Kp = 30: must lie inside the bounds [0, 20]"},
    {"--bounds Kp=2:3 --initial initial", "--initial Kp = 1: must lie inside the bounds [2, 3]"},
    {"--initial Kp=nan,Ki=1,Kd=1,a=0.7,b=0.1", "--initial Kp = \"nan\": must be a finite number"},
    {"--initial Kp=1,Ki=1", "--initial = \"Kp=1,Ki=1\": Kd is missing"},
    {"--initial ''", "--initial = \"\": expected paper, initial"},
    {"--initial {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--initial {dir}/gains_typo.json", "{dir}/gains_typo.json: c = 1: unknown field"},
    {"--initial {dir}/gains_negative.json", "--initial Kp = -2: must lie inside the bounds [0, 20]"},
    {"--initial {dir}/gains_dup.json", "{dir}/gains_dup.json: Kp: key given twice in one object (each key must appear once; JSON readers disagree on which one counts)"},
    {"--robot {dir}/robot_dup.json", "{dir}/robot_dup.json: mass_kg: key given twice in one object"},
    // --uncertainty and the robust flags: every class of bad file field, unknown set, flags of
    // the robust objective without a set, values out of range
    {"--uncertainty {dir}/u_typo.json", "{dir}/u_typo.json: default.mass_kgg = {\"type\":\"fixed\",\"value\":1}: unknown field"},
    {"--uncertainty {dir}/u_inverted.json", "{dir}/u_inverted.json: default.mass_kg.high = 0.52: must be > low (0.78)"},
    {"--uncertainty {dir}/u_negative.json", "{dir}/u_negative.json: default.pose_noise.x_m = -0.001: must be >= 0"},
    {"--uncertainty {dir}/u_type.json", "{dir}/u_type.json: default.mass_kg = \"heavy\": must be a JSON object, got string"},
    {"--uncertainty {dir}/u_scenario.json", "{dir}/u_scenario.json: scenarios.cirle: no scenario \"cirle\" in this run (the run has: line)"},
    {"--uncertainty {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--uncertainty nominal", "--uncertainty = \"nominal\": unknown uncertainty set (expected default, or the path of a .json file)"},
    {"--uncertainty ''", "--uncertainty = \"\": must not be empty"},
    {"--samples 5", "--samples = \"5\": only used with --uncertainty (robust tuning)"},
    {"--risk mean", "--risk = \"mean\": only used with --uncertainty"},
    {"--validate 10", "--validate = \"10\": only used with --uncertainty"},
    {"--validate-gains {dir}/gains_ok.json", "--validate-gains = \"{dir}/gains_ok.json\": only used with --uncertainty"},
    {"--uncertainty default --samples 0", "--samples = 0: must be in [1, 100000]"},
    {"--uncertainty default --samples x", "--samples = \"x\": must be a whole number"},
    {"--uncertainty default --risk cvar:1.5", "--risk = \"cvar:1.5\": Q = 1.5 must be in (0, 1)"},
    {"--uncertainty default --risk median", "--risk = \"median\": unknown risk measure (expected one of: mean, cvar:Q with Q in (0, 1), worst)"},
    {"--uncertainty default --validate -1", "--validate = -1: must be in [0, 1000000]"},
    {"--draw-seed 5", "--draw-seed = \"5\": only used with --uncertainty (robust tuning)"},
    {"--uncertainty default --draw-seed -1", "--draw-seed = \"-1\": must be a whole number in [0, 18446744073709551615]"},
    {"--uncertainty default --draw-seed 18446744073709551616", "--draw-seed = \"18446744073709551616\": must be a whole number in [0, 18446744073709551615]"},
    {"--uncertainty default --draw-seed x", "--draw-seed = \"x\": must be a whole number"},
    {"--uncertainty default --draw-seed ''", "--draw-seed = \"\": must be a whole number"},
    {"--uncertainty default --validate-gains {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--uncertainty default --validate-gains {dir}/gains_typo.json", "{dir}/gains_typo.json: c = 1: unknown field"},
    // --out and --markdown: a folder, under a regular file, unwritable, empty, a folder name
    {"--out {dir}/a_folder", "--out = {dir}/a_folder: cannot write: is a folder"},
    {"--out {dir}/a_file/r.json", "--out = {dir}/a_file/r.json: cannot write: cannot create folder {dir}/a_file"},
    {"--out /proc/fopid/r.json", "--out = /proc/fopid/r.json: cannot write"},
    {"--out /proc/r.json", "--out = /proc/r.json: cannot write"},
    {"--out {dir}/new_folder/", "--out = {dir}/new_folder/: cannot write: names a folder, not a file"},
    {"--out ''", "--out = \"\": must not be empty"},
    {"--markdown {dir}/a_folder", "--markdown = {dir}/a_folder: cannot write: is a folder"},
    {"--markdown /proc/t.md", "--markdown = /proc/t.md: cannot write"},
    {"--markdown ''", "--markdown = \"\": must not be empty"},
    // outputs that are not regular files (a link is followed), folders that are not folders
    {"--out {dir}/a_fifo", "--out = {dir}/a_fifo: cannot write: is a FIFO (named pipe), not a regular file (it is not replaced)"},
    {"--out {dir}/fifo_link", "--out = {dir}/fifo_link: cannot write: is a FIFO (named pipe), not a regular file"},
    {"--markdown {dir}/a_fifo", "--markdown = {dir}/a_fifo: cannot write: is a FIFO"},
    {"--checkpoint {dir}/a_fifo", "--checkpoint = {dir}/a_fifo: cannot write: is a FIFO"},
    {"--export {dir}/a_fifo", "--export = {dir}/a_fifo: cannot write: is a FIFO"},
    {"--export-header {dir}/fifo_link", "--export-header = {dir}/fifo_link: cannot write: is a FIFO"},
    {"--plot {dir}/a_fifo", "--plot = {dir}/a_fifo: cannot write: is a FIFO (named pipe), not a folder"},
    {"--plot {dir}/a_file", "--plot = {dir}/a_file: cannot write: is a regular file, not a folder"},
    // two outputs on one path (after links, "..", "."), a file inside an output folder, an
    // output over an input
    {"--export-header {dir}/out.json", "--export-header = {dir}/out.json: the same file as --out = {dir}/out.json (every output needs a path of its own)"},
    {"--markdown {dir}/out_link.json", "--markdown = {dir}/out_link.json: the same file as --out = {dir}/out.json"},
    {"--export {dir}/x.json --export-header {dir}/sub/../x.json", "--export-header = {dir}/sub/../x.json: the same file as --export = {dir}/x.json"},
    {"--markdown {dir}/t.md --export {dir}/./t.md", "--export = {dir}/./t.md: the same file as --markdown = {dir}/t.md"},
    {"--plot {dir}/out.json", "--plot = {dir}/out.json: the same folder as --out = {dir}/out.json"},
    {"--plot {dir}/figs --export {dir}/figs/best.json", "--export = {dir}/figs/best.json: inside the --plot folder {dir}/figs, which fopid_tune fills with files of its own (choose a path outside it)"},
    {"--plot {dir}", "--out = {dir}/out.json: inside the --plot folder {dir}"},
    {"--robot {dir}/robot.json --export {dir}/robot.json", "--export = {dir}/robot.json: would replace the input --robot = {dir}/robot.json (an output must not overwrite what the command reads)"},
    {"--scenario {dir}/line.json --markdown {dir}/line.json", "--markdown = {dir}/line.json: would replace the input --scenario = {dir}/line.json"},
    {"--initial {dir}/gains_ok.json --export-header {dir}/gains_ok.json", "--export-header = {dir}/gains_ok.json: would replace the input --initial = {dir}/gains_ok.json"},
    // "-": standard output, once, and only for a file written once
    {"--out - --export -", "--export = \"-\": standard output is already taken by --out (one output at most goes there)"},
    {"--checkpoint -", "--checkpoint = \"-\": must be a file (it is rewritten during the run; write ./- for a file named \"-\")"},
    {"--plot -", "--plot = \"-\": must be a folder (standard output cannot hold one; write ./- for a folder named \"-\")"},
    // flags that only change an output that is not asked for
    {"--export-memory 100", "--export-memory = 100: only used with --export or --export-header (it sets the export's memory length); give --export or --export-header too, or leave it out"},
    {"--export-memory 0 --export {dir}/e.json", "--export-memory = 0: must be in [1, 1000000]"},
    {"--export-memory x --export {dir}/e.json", "--export-memory = \"x\": must be a whole number"},
    {"--fractional gl_short --export-memory 100 --export-header {dir}/e.h", "--export-memory = 100: only for full-memory GL (gl, gl_fft) and gl_blocked's blocks; gl_short keeps what it was tuned with"},
    {"--gnuplot gnuplot", "--gnuplot = gnuplot: only used with --plot (it sets the program that draws the figures); give --plot too, or leave it out"},
    // --checkpoint and --resume
    {"--checkpoint {dir}/a_folder", "--checkpoint = {dir}/a_folder: cannot write: is a folder"},
    {"--checkpoint /proc/ck.json", "--checkpoint = /proc/ck.json: cannot write"},
    {"--checkpoint ''", "--checkpoint = \"\": must not be empty"},
    {"--checkpoint {dir}/out.json", "--checkpoint = {dir}/out.json: the same file as --out = {dir}/out.json (every output needs a path of its own)"},
    {"--optimizer crs2 --checkpoint {dir}/ck.json", "--checkpoint with --optimizer crs2: none of these runs can be checkpointed or resumed (only the EA's state can be saved: NLopt keeps its state inside the library, and pagmo's adapted state is not in the checkpoint): --optimizer must include ea"},
    {"--optimizer random --checkpoint {dir}/ck.json", "--checkpoint with --optimizer random: none of these runs can be checkpointed or resumed"},
    {"--optimizer esch --resume {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--resume {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--resume {dir}/a_folder", "{dir}/a_folder: is a directory, not a JSON file"},
    {"--resume {dir}/empty.json", "{dir}/empty.json: file is empty (expected JSON)"},
    {"--resume {dir}/truncated.json", "{dir}/truncated.json: not valid JSON: parse error"},
    {"--resume {dir}/garbage.json", "{dir}/garbage.json: not valid JSON: parse error"},
    {"--resume {dir}/result_like.json", "{dir}/result_like.json: schema = \"fopid-tune/result/1\": not a checkpoint of this program"},
    {"--resume ''", "--resume = \"\": must not be empty"},
    // the thread count, one rule for every command: [0, 1024]
    {"--threads 1025", "--threads = 1025: must be in [0, 1024] (0: all cores)"},
    // model flags, through tune
    {"--scenario cirle", "--scenario = \"cirle\": unknown scenario (expected all, circle, s_shape, lemniscate, line, line_disturbed, or the path of a .json file; ids are lower-case)"},
    {"--scenario Circle", "--scenario = \"Circle\": unknown scenario (expected all, circle, s_shape, lemniscate, line, line_disturbed, or the path of a .json file; ids are lower-case)"},
    {"--scenario ''", "--scenario = \"\": expected all, circle"},
    {"--scenario line,line", "--scenario = \"line,line\": scenario id \"line\" appears twice"},
    {"--scenario line --scenario circle", "--scenario: At Most 1 required but received 2"},
    {"--criterion iaee", "--criterion = \"iaee\": unknown criterion (expected one of: iae, ise, itae, itse)"},
    {"--fractional fft", "--fractional = \"fft\": unknown fractional operator (expected one of: gl, gl_short, gl_blocked, gl_fft, oustaloup)"},
    {"--error-cap nan", "--error-cap = \"nan\": must be a finite number"},
    {"--controller pid", "--controller = \"pid\": unknown controller (expected one of: paper, offset_point)"},
    {"--controller offset_point --lookahead 0", "--lookahead = 0: must be a finite number > 0"},
    // what a real loop adds (docs/model.md section 11), and the channel weights
    {"--derivative-filter -0.1", "--derivative-filter = -0.1: must be a finite number >= 0 (s; 0: no filter)"},
    {"--derivative-filter nan", "--derivative-filter = \"nan\": must be a finite number"},
    {"--derivative-filter ''", "--derivative-filter = \"\": must be a finite number"},
    {"--latency -1", "--latency = -1: must be in [0, 1000] (whole samples)"},
    {"--latency 1001", "--latency = 1001: must be in [0, 1000] (whole samples)"},
    {"--latency 1.5", "--latency = \"1.5\": must be a whole number"},
    {"--latency", "--latency: 1 required INT missing"},
    {"--torque-rate-limit 0", "--torque-rate-limit = 0: must be a finite number > 0 (N m/s per wheel)"},
    {"--torque-rate-limit -2", "--torque-rate-limit = -2: must be a finite number > 0 (N m/s per wheel)"},
    {"--torque-rate-limit inf", "--torque-rate-limit = \"inf\": must be a finite number"},
    {"--channel-weights 1,1", "--channel-weights = \"1,1\": expected three finite numbers x,y,theta (e.g. 1,1,0.5: the weights of the x, y and heading errors in the cost)"},
    {"--channel-weights 1,1,1,1", "--channel-weights = \"1,1,1,1\": expected three finite numbers x,y,theta"},
    {"--channel-weights 1,x,1", "--channel-weights = \"1,x,1\": expected three finite numbers x,y,theta"},
    {"--channel-weights 1,nan,1", "--channel-weights = \"1,nan,1\": expected three finite numbers x,y,theta"},
    {"--channel-weights ''", "--channel-weights = \"\": expected three finite numbers x,y,theta"},
    {"--channel-weights 1,-1,1", "--channel-weights = 1,-1,1: each must be a finite number >= 0"},
    {"--channel-weights 0,0,0", "--channel-weights = 0,0,0: not all may be 0 (every gain set would cost 0)"},
    {"--uncertainty {dir}/u_latency.json", "{dir}/u_latency.json: default.latency_samples.value = 2000: must be in [0, 1000]"},
    {"--uncertainty {dir}/u_filter.json", "{dir}/u_filter.json: default.derivative_filter_s.low = -1: must be >= 0"},
    {"--uncertainty {dir}/u_rate.json", "{dir}/u_rate.json: default.torque_rate_limit_N_m_s.value = 0: must be > 0"},
    // stability constraints (issue 11)
    {"--min-phase-margin 0", "--min-phase-margin = 0: must be in (0, 90] degrees"},
    {"--min-phase-margin 95", "--min-phase-margin = 95: must be in (0, 90] degrees"},
    {"--min-phase-margin nan", "--min-phase-margin = \"nan\": must be a finite number"},
    {"--max-sensitivity 1", "--max-sensitivity = 1: must be in (1, 1000]"},
    {"--max-sensitivity 0.5", "--max-sensitivity = 0.5: must be in (1, 1000]"},
    {"--max-sensitivity 1e999", "--max-sensitivity = \"1e999\": must be a finite number"},
    {"--require-stable --probe-horizon 10", "--probe-horizon = 10: must be a finite number in [100, 100000] s"},
    {"--require-stable --probe-horizon 1e6", "--probe-horizon = 1e+06: must be a finite number in [100, 100000] s"},
    {"--require-stable --probe-horizon 1000.05", "--probe-horizon = 1000.05: must be a whole number of samples of scenario line (T0 = 0.1 s)"},
    {"--probe-horizon 1000", "--probe-horizon = 1000: only used with --require-stable or --deployable (it sets the probes' horizon); give one of them too, or leave it out"},
    // the constraints of item 6 of issue 20, the verdict's thresholds and the --deployable preset
    {"--max-torque 0", "--max-torque = 0: must be > 0"},
    {"--max-torque -0.5", "--max-torque = -0.5: must be > 0"},
    {"--max-torque nan", "--max-torque = \"nan\": must be a finite number"},
    {"--max-torque", "--max-torque: 1 required FLOAT missing"},
    {"--max-steady-error 0", "--max-steady-error = 0: must be > 0"},
    {"--max-steady-error inf", "--max-steady-error = \"inf\": must be a finite number"},
    {"--verdict-thresholds pm=30", "--verdict-thresholds \"pm\": unknown threshold (expected one of: bound_margin, torque_limit_N_m, saturated_fraction, phase_margin_deg, sensitivity, probe_horizon_s, settle_time_s, steady_error_m, integral_time_s, worst_draw_ratio, diverged_fraction)"},
    {"--verdict-thresholds sensitivity=1", "--verdict-thresholds sensitivity = 1: must be in (1, 1000] (Ms >= 1 for every loop of relative degree 2)"},
    {"--verdict-thresholds phase_margin_deg=120", "--verdict-thresholds phase_margin_deg = 120: must be in (0, 90] degrees"},
    {"--verdict-thresholds saturated_fraction=2", "--verdict-thresholds saturated_fraction = 2: must be in [0, 1]"},
    {"--verdict-thresholds torque_limit_N_m=0", "--verdict-thresholds torque_limit_N_m = 0: must be > 0"},
    {"--verdict-thresholds probe_horizon_s=10", "--verdict-thresholds probe_horizon_s = 10: must be in [100, 100000] s"},
    {"--verdict-thresholds steady_error_m=x", "--verdict-thresholds steady_error_m = \"x\""},
    {"--verdict-thresholds sensitivity=2,sensitivity=3", "--verdict-thresholds sensitivity: given twice"},
    {"--verdict-thresholds sensitivity", "--verdict-thresholds item \"sensitivity\": expected NAME=VALUE"},
    {"--verdict-thresholds ''", "--verdict-thresholds = \"\": must not be empty"},
    {"--deployable --controller paper", "--controller = \"paper\" with --deployable: the preset tunes the offset-point law (the paper's law cannot hold a straight line, docs/errata.md E8)"},
    {"--deployable --min-phase-margin 45", "--min-phase-margin = 45 with --deployable: the preset's constraints are the verdict's thresholds; set them with --verdict-thresholds"},
    {"--deployable --max-sensitivity 3", "--max-sensitivity = 3 with --deployable: the preset's constraints are the verdict's thresholds"},
    {"--deployable --max-torque 1", "--max-torque = 1 with --deployable: the preset's constraints are the verdict's thresholds"},
    {"--deployable --max-steady-error 0.2", "--max-steady-error = 0.2 with --deployable: the preset's constraints are the verdict's thresholds"},
    {"--deployable --require-stable", "--require-stable with --deployable: the preset's constraints are the verdict's thresholds"},
    {"--deployable --validate 0", "--validate = 0 with --deployable: the verdict judges the optimum on held-out draws (its worst draw, the diverged ones); give at least one"},
    {"--deployable --verdict-thresholds sensitivity=0.5", "--verdict-thresholds sensitivity = 0.5: must be in (1, 1000]"},
    // --objectives (a Pareto front, with nsga2) and --reference-gains
    {"--objectives iae --optimizer nsga2", "--objectives = \"iae\": needs two objectives, a tracking criterion then effort (e.g. iae,effort)"},
    {"--objectives iae,effort,ise --optimizer nsga2", "--objectives = \"iae,effort,ise\": needs two objectives"},
    {"--objectives iae,energy --optimizer nsga2", "--objectives = \"iae,energy\": unknown objective \"energy\" (expected one of: iae, ise, itae, itse, effort)"},
    {"--objectives IAE,effort --optimizer nsga2", "--objectives = \"IAE,effort\": unknown objective \"IAE\""},
    {"--objectives effort,iae --optimizer nsga2", "--objectives = \"effort,iae\": the first objective must be a tracking criterion (iae, ise, itae, itse) and the second effort"},
    {"--objectives iae,ise --optimizer nsga2", "--objectives = \"iae,ise\": the first objective must be a tracking criterion"},
    {"--objectives ''", "--objectives = \"\": must not be empty"},
    {"--objectives", "--objectives: 1 required TEXT missing"},
    {"--objectives iae,effort", "--objectives = iae,effort with --optimizer ea: needs one multi-objective optimiser (nsga2), last; single-objective ones before it (e.g. ea,nsga2) seed it with their best tracking"},
    {"--objectives iae,effort --optimizer nsga2,ea", "--objectives = iae,effort with --optimizer nsga2,ea: needs one multi-objective optimiser (nsga2), last"},
    {"--objectives iae,effort --optimizer all", "--objectives = iae,effort with --optimizer ea,crs2,isres,esch: needs one multi-objective optimiser (nsga2)"},
    {"--objectives ise,effort --criterion iae --optimizer nsga2", "--objectives = \"ise,effort\": its tracking objective ise differs from --criterion = iae (name the criterion once, in --objectives)"},
    {"--objectives iae,effort --optimizer nsga2 --uncertainty default", "--objectives = iae,effort with --uncertainty: the front is of the nominal robot"},
    {"--objectives iae,effort --optimizer nsga2 --checkpoint {dir}/ck.json", "--checkpoint with --objectives = iae,effort: a multi-objective run (nsga2) cannot be checkpointed or resumed"},
    {"--objectives iae,effort --optimizer nsga2 --resume {dir}/ck.json", "{dir}/ck.json: file not found"},
    {"--reference-gains {dir}/gains_ok.json", "--reference-gains = \"{dir}/gains_ok.json\": only used with --objectives"},
    {"--objectives iae,effort --optimizer nsga2 --reference-gains {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--objectives iae,effort --optimizer nsga2 --reference-gains {dir}/gains_negative.json", "Kp = -2: gains must be >= 0"},
    {"--objectives iae,effort --optimizer nsga2 --reference-gains {dir}/gains_typo.json", "{dir}/gains_typo.json: c = 1: unknown field"},
    {"--objectives iae,effort --optimizer nsga2 --reference-gains ''", "--reference-gains = \"\": must not be empty"},
    {"--objectives iae,effort --optimizer nsga2 --reference-gains {dir}/gains_ok.json --out {dir}/gains_ok.json", "--out = {dir}/gains_ok.json: would replace the input --reference-gains = {dir}/gains_ok.json"},
    // --fix: a value outside its bounds (the box collapses to it), a bad name or value
    {"--fix a=1.5", "--fix a = 1.5: must lie inside the bounds [0, 1]"},
    {"--fix a=3", "--fix a = 3: orders must lie in [0, 2]"},
    {"--fix Kp=25", "--fix Kp = 25: must lie inside the bounds [0, 20]"},
    {"--bounds a=0.5:1 --fix a=0.2", "--fix a = 0.2: must lie inside the bounds [0.5, 1]"},
    {"--fix Kq=1", "--fix: unknown parameter \"Kq\" (expected Kp, Ki, Kd, a, b)"},
    {"--fix a", "--fix item \"a\": expected NAME=VALUE (e.g. a=1)"},
    {"--fix a=1,a=1", "--fix a: given twice"},
    {"--fix a=nan", "--fix a = \"nan\": must be a finite number"},
    {"--fix Kd=-1", "--fix Kd = -1: gains must be >= 0"},
    {"--fix ''", "--fix = \"\": must not be empty"},
    // the command line itself
    {"--frobnicate 3", "The following arguments were not expected: 3 --frobnicate"},
    {"stray", "The following argument was not expected: stray"},
    {"--quiet=maybe", "--quiet = \"maybe\": a flag is true or false (or given alone)"},
    {"--scenario \"$(printf 'li\\nne')\"", "--scenario = \"li\\nne\": unknown scenario"},
    // a misspelt flag, or another command's: the closest flag, or the commands that have it
    {"--budgte 5", "The following arguments were not expected: 5 --budgte (--budgte: did you mean --budget?)"},
    {"--optimiser=ea", "(--optimiser: did you mean --optimizer?)"},
    {"--draws 5", "The following arguments were not expected: 5 --draws (--draws: a flag of simulate, not of tune)"},
    {"--gains paper", "The following arguments were not expected: paper --gains (--gains: a flag of simulate, plot, eval, analyze and export, not of tune)"},
    // bytes that are not UTF-8: refused before any work, shown escaped (\xHH)
    {"--out \"{dir}/$(printf 'r\\377.json')\"", "--out = \"{dir}/r\\xff.json\": must be UTF-8 text (the bytes shown as \\xHH are not; result files record paths and the command as JSON text, which is UTF-8)"},
    {"--markdown \"$(printf '\\376t.md')\"", "--markdown = \"\\xfet.md\": must be UTF-8 text"},
    {"--scenario \"$(printf 'li\\377ne')\"", "--scenario = \"li\\xffne\": must be UTF-8 text"},
    {"--fix \"$(printf 'a=\\300\\200')\"", "--fix = \"a=\\xc0\\x80\": must be UTF-8 text"},
    {"--budget \"$(printf '\\377')\"", "--budget = \"\\xff\": must be a whole number"},
    {"\"$(printf 'str\\377y')\"", "The following argument was not expected: str\\xffy"},
    // input files that are not files: devices, a file above the size cap, a FIFO nobody writes to
    {"--scenario /dev/zero", "/dev/zero: is a character device, not a JSON file (an input must be a regular file or a pipe such as <(cat x.json))"},
    {"--robot /dev/urandom", "/dev/urandom: is a character device, not a JSON file"},
    {"--uncertainty /dev/zero", "/dev/zero: is a character device, not a JSON file"},
    {"--initial /dev/zero", "/dev/zero: is a character device, not a JSON file"},
    {"--resume /dev/zero", "/dev/zero: is a character device, not a JSON file"},
    {"--uncertainty default --validate-gains /dev/urandom", "/dev/urandom: is a character device, not a JSON file"},
    {"--objectives iae,effort --optimizer nsga2 --reference-gains /dev/zero", "/dev/zero: is a character device, not a JSON file"},
    {"--scenario {dir}/huge.json", "{dir}/huge.json: 268435457 bytes, more than an input file may have (268435456 bytes, 256 MiB)"},
    {"--resume {dir}/huge.json", "{dir}/huge.json: 268435457 bytes, more than an input file may have"},
    {"--scenario {dir}/a_fifo", "{dir}/a_fifo: a pipe or FIFO that nothing was written to within 10 s (start its writer first, or give a regular file)"}
};

TEST(TuneFlagCatalogue, OneLineExitTwoOutputsUntouched) {
  run_catalogue(rows<BadInput>(kTuneFlagCases), check_tune_flag);
}

// ---- study -----------------------------------------------------------------------------------

void check_study_flag(const BadInput& bad) {
  TempDir dir;
  make_fixtures(dir);
  const std::string command = with_defaults(
      "study", {{"--quiet", ""}, {"--scenario", "line"}, {"--budget", "20"}, {"--seeds", "2"},
                {"--out", "{dir}/out.json"}},
      bad.arguments);
  expect_refused(dir, command, bad.message);
}

const char* const kStudyFlagCases[][2] = {
    {"--optimizer ea,pso2", "--optimizer = \"pso2\": unknown optimiser (expected one of: ea, crs2, isres, esch, neldermead, sbplx, cmaes, xnes, pso, sade, de1220, gaco, nsga2, random)"},
    {"--optimizer ea,ea", "--optimizer: \"ea\" is given twice"},
    {"--optimizer EA", "--optimizer = \"EA\": unknown optimiser"},
    {"--optimizer ea,", "--optimizer = \"\": unknown optimiser"},
    // The robust objective: its flags without a set, bad values, a bad set, flags that are tune's.
    {"--samples 5", "--samples = \"5\": only used with --uncertainty (robust tuning)"},
    {"--risk mean", "--risk = \"mean\": only used with --uncertainty"},
    {"--draw-seed 5", "--draw-seed = \"5\": only used with --uncertainty"},
    {"--uncertainty default --draw-seed -1", "--draw-seed = \"-1\": must be a whole number in [0, 18446744073709551615]"},
    {"--uncertainty default --draw-seed 18446744073709551616", "--draw-seed = \"18446744073709551616\": must be a whole number in [0, 18446744073709551615]"},
    {"--uncertainty default --draw-seed 2.5", "--draw-seed = \"2.5\": must be a whole number"},
    {"--uncertainty default --samples 0", "--samples = 0: must be in [1, 100000]"},
    {"--uncertainty default --risk cvar:1", "--risk = \"cvar:1\": Q = 1 must be in (0, 1)"},
    {"--uncertainty nominal", "--uncertainty = \"nominal\": unknown uncertainty set"},
    {"--uncertainty {dir}/u_scenario.json", "{dir}/u_scenario.json: scenarios.cirle: no scenario \"cirle\" in this run (the run has: line)"},
    {"--uncertainty default --validate 10", "The following arguments were not expected: 10 --validate"},
    {"--seeds 0", "--seeds = 0: must be in [1, 100000]"},
    {"--seeds -3", "--seeds = -3: must be in [1, 100000]"},
    {"--seeds x", "--seeds = \"x\": must be a whole number"},
    {"--rank-timeout 0", "--rank-timeout = 0: must be a number of seconds > 0"},
    {"--seed-base -1", "--seed-base = \"-1\": must be a whole number in [0, 18446744073709551615]"},
    {"--seed-base 18446744073709551615 --seeds 2", "--seed-base = 18446744073709551615: the last seed"},
    {"--budget 0", "--budget = 0: must be >= 1"},
    {"--fix a=1.5", "--fix a = 1.5: must lie inside the bounds [0, 1]"},
    {"--variants foo", "--variants = \"foo\": unknown variant (expected NAME:FIXES, e.g. foo:a=1, or one of: fopid, pid, pd_b, pi_a)"},
    {"--variants 'pid:a=1;pid:b=1'", "--variants variant \"pid\": given twice"},
    {"--variants 'pid:a=1;;fopid:'", "an empty variant"},
    {"--variants 'Pid:a=1'", "--variants variant \"Pid\": a name must be lower-case letters, digits and _"},
    {"--variants 'big:Kp=30'", "--variants big Kp = 30: must lie inside the bounds [0, 20]"},
    {"--variants 'pid:a=1.5,b=1'", "--variants pid a = 1.5: must lie inside the bounds [0, 1]"},
    {"--bounds a=0.5:1 --variants 'pid:a=0.2'", "--variants pid a = 0.2: must lie inside the bounds [0.5, 1]"},
    {"--bounds a=0.5:1 --fix a=0.2", "--fix a = 0.2: must lie inside the bounds [0.5, 1]"},
    {"--variants 'x:Kq=1'", "--variants"},
    {"--variants 'pid:a=1,b=1' --fix a=1", "--variants pid a: fixed twice"},
    {"--best-known nan", "--best-known = \"nan\": must be a finite number"},
    {"--gnuplot gp", "--gnuplot = gp: only used with --plot"},
    {"--csv {dir}/a_folder", "--csv = {dir}/a_folder: cannot write"},
    {"--out {dir}/out.json --csv {dir}/out.json", "--csv"},
    {"--criterion iaee", "--criterion = \"iaee\": unknown criterion"},
    {"--objectives iae,effort", "--objectives = \"iae,effort\": not for study, whose statistics (ERT, win rates, rank sums) are of one cost; a Pareto front is tune's"},
    {"--objectives iae,energy", "--objectives = \"iae,energy\": not for study"},
    {"--scenario /dev/zero", "/dev/zero: is a character device, not a JSON file"},
    {"--uncertainty /dev/urandom", "/dev/urandom: is a character device, not a JSON file"},
    {"--seeds 99999999999", "--seeds = \"99999999999\": must be a whole number in [1, 100000]"},
    {"--budget 99999999999999999999", "--budget = \"99999999999999999999\": must be a whole number in [1, 10000000]"},
    {"--csv \"$(printf 'r\\377.csv')\"", "--csv = \"r\\xff.csv\": must be UTF-8 text"},
    {"--seeds 0 --objectives iae,effort", "--objectives"},
    {"--stray", "The following argument was not expected: --stray"},
};

TEST(StudyFlagCatalogue, OneLineExitTwoOutputsUntouched) {
  run_catalogue(rows<BadInput>(kStudyFlagCases), check_study_flag);
}

// ---- simulate --------------------------------------------------------------------------------

void check_simulate_flag(const BadInput& bad) {
  TempDir dir;
  make_fixtures(dir);
  const std::string command = with_defaults(
      "simulate", {{"--scenario", "line"}, {"--out", "{dir}/sim"}}, bad.arguments);
  expect_refused(dir, command, bad.message);
}

const char* const kSimulateFlagCases[][2] = {
    {"--verdict-thresholds steady_error_m=0", "--verdict-thresholds steady_error_m = 0: must be > 0"},
    {"--verdict-thresholds phase=30", "--verdict-thresholds \"phase\": unknown threshold"},
    // --draws, --seed, --threads: of the draws of an uncertainty set only
    {"--draws 5", "--draws = \"5\": only used with --uncertainty (the draws are of an uncertainty set)"},
    {"--seed 3", "--seed = \"3\": only used with --uncertainty"},
    {"--threads 2", "--threads = \"2\": only used with --uncertainty"},
    {"--rank-timeout 5", "--rank-timeout = \"5\": only used with --uncertainty"},
    {"--uncertainty default --rank-timeout 0", "--rank-timeout = 0: must be a number of seconds > 0"},
    {"--uncertainty default --draws 0", "--draws = 0: must be in [1, 1000000]"},
    {"--uncertainty default --draws x", "--draws = \"x\": must be a whole number"},
    {"--uncertainty default --threads -1", "--threads = -1: must be in [0, 1024] (0: all cores)"},
    {"--uncertainty {dir}/u_inverted.json", "{dir}/u_inverted.json: default.mass_kg.high = 0.52: must be > low (0.78)"},
    // --gains: any finite gains >= 0 with orders in [0, 2] can be simulated, nothing else
    {"--gains Kp=-1,Ki=1,Kd=1,a=1,b=1", "--gains Kp = -1: gains must be >= 0"},
    {"--gains Kp=1,Ki=1,Kd=1,a=2.5,b=1", "--gains a = 2.5: orders must lie in [0, 2]"},
    {"--gains Kp=1,Ki=1,Kd=1,a=1,b=-0.1", "--gains b = -0.1: orders must lie in [0, 2]"},
    {"--gains Kp=inf,Ki=1,Kd=1,a=1,b=1", "--gains Kp = \"inf\": must be a finite number"},
    {"--gains Kp=1e999,Ki=1,Kd=1,a=1,b=1", "--gains Kp = \"1e999\": must be a finite number"},
    {"--gains Kp=x,Ki=1,Kd=1,a=1,b=1", "--gains Kp = \"x\": must be a number"},
    {"--gains Kp=1,Ki=1,Kd=1,a=1,b=1,Kp=2", "--gains: Kp is given twice"},
    {"--gains Kq=1", "--gains: unknown parameter \"Kq\" (expected Kp, Ki, Kd, a, b)"},
    {"--gains Kp=1,Ki=1", "--gains = \"Kp=1,Ki=1\": Kd is missing"},
    {"--gains ''", "--gains = \"\": expected paper, initial"},
    {"--gains optimum", "optimum: file not found"},
    {"--gains {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--gains {dir}/a_folder", "{dir}/a_folder: is a directory, not a JSON file"},
    {"--gains {dir}/empty.json", "{dir}/empty.json: file is empty (expected JSON)"},
    {"--gains {dir}/blank.json", "{dir}/blank.json: file is empty (expected JSON)"},
    {"--gains {dir}/truncated.json", "{dir}/truncated.json: not valid JSON: parse error"},
    {"--gains {dir}/garbage.json", "{dir}/garbage.json: not valid JSON"},
    {"--gains {dir}/array.json", "{dir}/array.json: top level = [1,2,3]: must be a JSON object, got array"},
    {"--gains {dir}/gains_missing_Kd.json", "{dir}/gains_missing_Kd.json: Kd: missing (a required field)"},
    {"--gains {dir}/gains_typo.json", "{dir}/gains_typo.json: c = 1: unknown field"},
    {"--gains {dir}/gains_nan.json", "{dir}/gains_nan.json: Kp = \"nan\": must be a number, got string"},
    {"--gains {dir}/gains_inf.json", "{dir}/gains_inf.json: not valid JSON: number 1e999 at line 1, column 8 is out of range (numbers must be finite)"},
    {"--gains {dir}/gains_negative.json", "--gains Kp = -2: gains must be >= 0"},
    {"--gains /dev/zero", "/dev/zero: is a character device, not a JSON file (an input must be a regular file or a pipe such as <(cat x.json))"},
    {"--gains {dir}/huge.json", "{dir}/huge.json: 268435457 bytes, more than an input file may have"},
    {"--scenario /dev/urandom", "/dev/urandom: is a character device, not a JSON file"},
    {"--uncertainty default --draws 99999999999999999999", "--draws = \"99999999999999999999\": must be a whole number in [1, 1000000]"},
    {"--out \"{dir}/$(printf 'sim\\377')\"", "--out = \"{dir}/sim\\xff\": must be UTF-8 text"},
    // --out: a regular file, under a regular file, unwritable, empty
    {"--out {dir}/a_file", "--out = {dir}/a_file: cannot write"},
    {"--out {dir}/a_file/sub", "--out = {dir}/a_file/sub: cannot write"},
    {"--out /proc/fopid", "--out = /proc/fopid: cannot write"},
    {"--out ''", "--out = \"\": must not be empty"},
    {"--out {dir}/a_fifo", "--out = {dir}/a_fifo: cannot write: is a FIFO (named pipe), not a folder"},
    {"--out {dir}/fifo_folder", "--out = {dir}/fifo_folder/line.csv: cannot write: is a FIFO (named pipe), not a regular file"},
    {"--out -", "--out = \"-\": must be a folder (standard output cannot hold one; write ./- for a folder named \"-\")"},
    {"--gains {dir}/gains_dup.json", "{dir}/gains_dup.json: Kp: key given twice in one object"},
    {"--scenario {dir}/scenario_dup.json", "{dir}/scenario_dup.json: robot.mass_kg: key given twice in one object"},
    {"--scenario {dir}/segments_dup.json", "{dir}/segments_dup.json: reference.segments[1].v_m_s: key given twice in one object"},
    // model flags: missing, wrong type, empty, not finite, out of range, unknown
    {"--scenario cirle", "--scenario = \"cirle\": unknown scenario"},
    {"--scenario ,,", "--scenario = \"\": unknown scenario"},
    {"--scenario {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--scenario {dir}/a_folder/", "{dir}/a_folder/: is a directory, not a JSON file"},
    {"--scenario {dir}/empty.json", "{dir}/empty.json: file is empty (expected JSON)"},
    {"--scenario {dir}/truncated.json", "{dir}/truncated.json: not valid JSON: parse error"},
    {"--scenario {dir}/garbage.json", "{dir}/garbage.json: not valid JSON: parse error"},
    {"--scenario {dir}/array.json", "{dir}/array.json: top level = [1,2,3]: must be a JSON object, got array"},
    {"--robot {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--robot {dir}/a_folder", "{dir}/a_folder: is a directory, not a JSON file"},
    {"--robot {dir}/robot_bad_mass.json", "{dir}/robot_bad_mass.json: mass_kg = -1: must be > 0"},
    {"--robot ''", "--robot = \"\": must not be empty"},
    {"--substeps 0", "--substeps = 0: must be in [1, 10000]"},
    {"--substeps 10001", "--substeps = 10001: must be in [1, 10000]"},
    {"--substeps ten", "--substeps = \"ten\": must be a whole number"},
    {"--scenario s_shape --substeps 10000", "--substeps = 10000: with scenario s_shape, horizon_s / sample_time_s * substeps = "},
    {"--substeps 2.5", "--substeps = \"2.5\": must be a whole number"},
    {"--substeps", "--substeps: 1 required INT missing"},
    {"--tau-max -1", "--tau-max = -1: must be > 0 (N m)"},
    {"--tau-max 0", "--tau-max = 0: must be > 0 (N m)"},
    {"--tau-max inf", "--tau-max = \"inf\": must be a finite number"},
    {"--tau-max nan", "--tau-max = \"nan\": must be a finite number"},
    {"--tau-max 1e999", "--tau-max = \"1e999\": must be a finite number"},
    {"--tau-max ''", "--tau-max = \"\": must be a finite number"},
    {"--criterion iaee", "--criterion = \"iaee\": unknown criterion (expected one of: iae, ise, itae, itse)"},
    {"--criterion IAE", "--criterion = \"IAE\": unknown criterion"},
    {"--criterion ''", "--criterion = \"\": unknown criterion"},
    {"--fractional fft", "--fractional = \"fft\": unknown fractional operator (expected one of: gl, gl_short, gl_blocked, gl_fft, oustaloup)"},
    {"--fractional ''", "--fractional = \"\": unknown fractional operator"},
    {"--memory-length 0", "--memory-length = 0: must be >= 1"},
    {"--memory-length -3", "--memory-length = -3: must be >= 1"},
    {"--memory-length 1e10", "--memory-length = \"1e10\": must be a whole number"},
    {"--block-length 0", "--block-length = 0: must be >= 1"},
    {"--block-length 2.5", "--block-length = \"2.5\": must be a whole number"},
    {"--oustaloup-order 0", "--oustaloup-order = 0: must be in [1, 20]"},
    {"--oustaloup-order 21", "--oustaloup-order = 21: must be in [1, 20]"},
    {"--band-low 0", "--band-low = 0: must be > 0"},
    {"--band-low -1", "--band-low = -1: must be > 0"},
    {"--band-low nan", "--band-low = \"nan\": must be a finite number"},
    {"--band-high 100", "--band-high = 100: must be > --band-low (0.001) and < the Nyquist frequency pi/T0 = 31.41592653589793 rad/s"},
    {"--band-high 0.0001", "--band-high = 1e-04: must be > --band-low (0.001)"},
    {"--error-cap 0", "--error-cap = 0: must be > 0"},
    {"--error-cap -1", "--error-cap = -1: must be > 0"},
    {"--error-cap inf", "--error-cap = \"inf\": must be a finite number"},
    {"--error-cap 1e999", "--error-cap = \"1e999\": must be a finite number"},
    {"--controller pid", "--controller = \"pid\": unknown controller (expected one of: paper, offset_point)"},
    {"--controller ''", "--controller = \"\": unknown controller"},
    {"--controller Paper", "--controller = \"Paper\": unknown controller"},
    {"--controller offset_point --lookahead 0", "--lookahead = 0: must be a finite number > 0"},
    {"--controller offset_point --lookahead -0.2", "--lookahead = -0.2: must be a finite number > 0"},
    {"--lookahead nan", "--lookahead = \"nan\": must be a finite number"},
    {"--lookahead inf", "--lookahead = \"inf\": must be a finite number"},
    {"--lookahead ''", "--lookahead = \"\": must be a finite number"},
    {"--budget 3", "The following arguments were not expected: 3 --budget"},
    {"--frobnicate", "The following argument was not expected: --frobnicate"}
};

TEST(SimulateFlagCatalogue, OneLineExitTwoOutputsUntouched) {
  run_catalogue(rows<BadInput>(kSimulateFlagCases), check_simulate_flag);
}

// ---- simulate --plant (issue 23): the robot's flags refused with --plant, the plant's without ----

class PlantSimulateFlag : public ::testing::TestWithParam<BadInput> {};

TEST_P(PlantSimulateFlag, OneLineExitTwoOutputsUntouched) {
  TempDir dir;
  make_fixtures(dir);
  write_file(dir.file("plant_typo.json"), R"({"fopdt": {"K": 1, "T": 2, "L": 0.5}, "u_mx": 1})");
  const std::string command = with_defaults(
      "simulate",
      {{"--plant", "'1/(s+1)'"}, {"--gains", "Kp=1,Ki=0.5,Kd=0,a=1,b=1"}, {"--out", "{dir}/sim"}},
      GetParam().arguments);
  expect_refused(dir, command, GetParam().message);
}

const char* const kPlantSimulateFlagCases[][2] = {
    // the robot's flags with --plant
    {"--scenario circle", "--scenario = \"circle\": a flag of the robot, not used with --plant"},
    {"--robot {dir}/missing.json", "--robot = \"{dir}/missing.json\": a flag of the robot, not used with --plant"},
    {"--substeps 4", "--substeps = \"4\": a flag of the robot"},
    {"--tau-max 1", "--tau-max = \"1\": a flag of the robot"},
    {"--fractional oustaloup", "--fractional = \"oustaloup\": a flag of the robot"},
    {"--lookahead 0.3", "--lookahead = \"0.3\": a flag of the robot"},
    {"--uncertainty default", "--uncertainty = \"default\": item \"default\": expected NAME=R, a relative spread"},
    {"--draws 5", "--draws = \"5\": only used with --uncertainty (the draws are of the plant's parameters)"},
    {"--controller paper", "--controller = \"paper\": with --plant the controller is a plant controller's form (expected one of: fopid, fopid_series)"},
    // the plant and its loop
    {"--plant ''", "--plant = \"\": must not be empty"},
    {"--plant '1/(s+1'", "--plant = \"1/(s+1\": column 7: expected an operator or ')' closing the '(' of column 3, got the end"},
    {"--plant 's^2/(s+1)'", "--plant = \"s^2/(s+1)\": numerator exponent 2 > highest denominator exponent 1: the plant must be proper"},
    {"--plant 'exp(0.5*s)/(s+1)'", "column 5: exp(0.5*s): the dead time L of exp(-L*s) must be >= 0"},
    {"--plant {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--plant {dir}/plant_typo.json", "{dir}/plant_typo.json: u_mx"},
    {"--task both2", "--task = \"both2\": unknown task (expected one of: setpoint, load, both)"},
    {"--horizon -1", "--horizon = -1: must be a finite number > 0"},
    {"--horizon nan", "--horizon = \"nan\": must be a finite number"},
    {"--plant 'exp(-1*s)/(s+1)' --sample-time 0.3", "--sample-time = 0.3: the dead time 1 s must be a whole number of steps"},
    {"--horizon 10.01 --sample-time 0.05", "--horizon = 10.01: must be a whole number of steps of --sample-time = 0.05"},
    {"--horizon 1000 --sample-time 0.001", "--horizon = 1000 and --sample-time = 0.001 give 1000000 steps: must be at most 100000"},
    {"--derivative-filter 0", "--derivative-filter = \"0\": must be > 0"},
    {"--controller fopid_series --gains Kp=1,Ti=2,Td=1,nu=1,N=10 --derivative-filter 0.1", "--derivative-filter = \"0.1\": the derivative filter is fopid's"},
    {"--error-cap 0", "--error-cap = 0: must be > 0"},
    {"--criterion foo", "--criterion = \"foo\": unknown criterion"},
    // the gains of the form
    {"--gains paper", "--gains = \"paper\": expected Kp, Ki, Kd, a, b as NAME=VALUE"},
    {"--controller fopid_series", "--gains: Ki is a gain of fopid, not of fopid_series (expected Kp, Ti, Td, nu, N)"},
    {"--gains Kp=1,Ki=1,Kd=1,a=2.5,b=1", "--gains a = 2.5: must be in (0, 2]"},
    {"--controller fopid_series --gains Kp=1,Ti=0,Td=1,nu=1,N=10", "--gains Ti = 0: must be > 0"},
    {"--controller pid", "--controller = \"pid\": with --plant the controller is a plant controller's form"},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, PlantSimulateFlag, ::testing::ValuesIn(rows<BadInput>(kPlantSimulateFlagCases)));

// ---- tune --plant (issue 23, item 6): robust draws, constraints, optimiser lists, start ----------

class PlantTuneFlag : public ::testing::TestWithParam<BadInput> {};

TEST_P(PlantTuneFlag, OneLineExitTwoOutputsUntouched) {
  TempDir dir;
  make_fixtures(dir);
  const std::string command = with_defaults(
      "tune", {{"--plant", "'exp(-0.5*s)/(s+1)'"}, {"--budget", "8"}, {"--out", "{dir}/t.json"}}, GetParam().arguments);
  expect_refused(dir, command, GetParam().message);
}

const char* const kPlantTuneFlagCases[][2] = {
    {"--uncertainty K=1.5", "--uncertainty K = 1.5: the relative spread must be in (0, 1)"},
    {"--uncertainty K=0", "--uncertainty K = 0: the relative spread must be in (0, 1)"},
    {"--uncertainty K=x", "--uncertainty K = \"x\": must be a number"},
    {"--uncertainty Q=0.1", "--uncertainty Q = \"0.1\": unknown parameter (expected K, L, T, alpha, a<i> or b<j>)"},
    {"--uncertainty default", "--uncertainty = \"default\": item \"default\": expected NAME=R, a relative spread"},
    {"--uncertainty K=0.2,,T=0.1", "--uncertainty = \"K=0.2,,T=0.1\": item \"\": expected NAME=R"},
    {"--plant '1/(s+1)^3' --uncertainty T=0.1", "--uncertainty T = \"0.1\": T and alpha name the lag T s^alpha + c of a two-term denominator"},
    {"--plant '1/(s+1)' --uncertainty L=0.1", "--uncertainty L = \"0.1\": the plant has no dead time to vary"},
    {"--uncertainty a5=0.1", "--uncertainty a5 = \"0.1\": the denominator has 2 terms (a0 …)"},
    {"--uncertainty b1=0.1", "--uncertainty b1 = \"0.1\": the numerator has 1 term (b0 …)"},
    {"--uncertainty K=0.2,b0=0.1", "--uncertainty b0 = 0.1: varies the same coefficient as K; name each coefficient once"},
    {"--uncertainty T=0.2,a0=0.1", "--uncertainty a0 = 0.1: varies the same coefficient as T; name each coefficient once"},
    {"--uncertainty L=0.1,L=0.2", "--uncertainty L = 0.2: varies the same coefficient as L"},
    {"--plant '1/(s^3.5+1)' --uncertainty alpha=0.5", "--uncertainty = \"alpha=0.5\": an extreme draw breaks the plant's rules (the drawn plant: denominator[0] exponent = 5.25"},
    {"--samples 4", "--samples = \"4\": only used with --uncertainty (robust tuning)"},
    {"--validate 10", "--validate = \"10\": only used with --uncertainty (robust tuning)"},
    {"--draw-seed 3", "--draw-seed = \"3\": only used with --uncertainty (robust tuning)"},
    {"--uncertainty K=0.2 --risk cvar:1.5", "--risk = \"cvar:1.5\": Q = 1.5 must be in (0, 1)"},
    {"--uncertainty K=0.2 --samples 0", "--samples = 0: must be"},
    {"--validate-gains Kp=1,Ki=1,Kd=0,a=1,b=1", "--validate-gains = \"Kp=1,Ki=1,Kd=0,a=1,b=1\": only used with --uncertainty (robust tuning)"},
    {"--uncertainty K=0.2 --validate-gains Kp=1", "--validate-gains = \"Kp=1\": Ki is missing (give all of Kp, Ki, Kd, a, b)"},
    {"--uncertainty K=0.2 --validate-gains Kp=1,Ti=1,Kd=0,a=1,b=1", "--validate-gains: Ti is a gain of fopid_series, not of fopid"},
    {"--uncertainty K=0.2 --validate-gains {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--uncertainty K=0.2 --validate-gains {dir}/gains_ok.json", "{dir}/gains_ok.json: schema"},
    {"--uncertainty K=0.2 --validate 0 --validate-gains Kp=1,Ki=1,Kd=0,a=1,b=1", "--validate-gains = \"Kp=1,Ki=1,Kd=0,a=1,b=1\": with --validate 0 there are no held-out draws to score it on"},
    {"--min-phase-margin 95", "--min-phase-margin = 95: must be in (0, 90] degrees"},
    {"--min-phase-margin 0", "--min-phase-margin = 0: must be in (0, 90] degrees"},
    {"--initial Kp=1", "--initial = \"Kp=1\": Ki is missing (give all of Kp, Ki, Kd, a, b)"},
    {"--initial Ti=1,Kp=1,Kd=0,a=1,b=1", "--initial: Ti is a gain of fopid_series, not of fopid"},
    {"--optimizer ea,foo", "--optimizer = \"foo\": unknown optimiser"},
    {"--markdown ''", "--markdown = \"\": must not be empty"},
    {"--optimizer crs2 --checkpoint {dir}/c.json", "--checkpoint with --optimizer crs2: none of these runs can be checkpointed or resumed"},
    {"--optimizer sbplx --resume {dir}/c.json", "--resume with --optimizer sbplx: none of these runs can be checkpointed or resumed"},
    {"--objectives iae,effort --checkpoint {dir}/c.json", "--checkpoint with --objectives = iae,effort: a Pareto front's archive is not in the checkpoint"},
    {"--checkpoint -", "--checkpoint = \"-\": must be a file"},
    {"--checkpoint {dir}/t.json", "--checkpoint = {dir}/t.json: the same file as --out = {dir}/t.json"},
    {"--checkpoint {dir}/a_folder", "--checkpoint = {dir}/a_folder: cannot write: is a folder"},
    {"--resume {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--resume {dir}/garbage.json", "{dir}/garbage.json: not valid JSON: parse error"},
    {"--resume {dir}/result_like.json", "{dir}/result_like.json: schema = \"fopid-tune/result/1\": not a checkpoint of this program"},
    {"--probe-horizon 30", "--probe-horizon = \"30\": not used with --plant"},
    {"--objectives iae,effort --max-sensitivity 1.5", "--objectives = \"iae,effort\": with --plant a Pareto front takes one optimiser and neither constraints nor --uncertainty"},
    {"--objectives iae,effort --optimizer ea,nsga2", "--objectives = \"iae,effort\": with --plant a Pareto front takes one optimiser"},
    {"--objectives iae,foo", "--objectives = \"iae,foo\""},
    {"--objectives ise,effort --criterion iae", "--objectives = \"ise,effort\": its tracking objective ise is not --criterion iae"},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, PlantTuneFlag, ::testing::ValuesIn(rows<BadInput>(kPlantTuneFlagCases)));

// ---- study --plant and simulate --plant --uncertainty --draws (issue 23, item 6) -----------------

class PlantStudyFlag : public ::testing::TestWithParam<BadInput> {};

TEST_P(PlantStudyFlag, OneLineExitTwoOutputsUntouched) {
  TempDir dir;
  make_fixtures(dir);
  const std::string command = with_defaults(
      "study", {{"--quiet", ""}, {"--plant", "'exp(-0.5*s)/(s+1)'"}, {"--budget", "8"}, {"--seeds", "2"}, {"--out", "{dir}/out.json"}},
      GetParam().arguments);
  expect_refused(dir, command, GetParam().message);
}

const char* const kPlantStudyFlagCases[][2] = {
    {"--scenario line", "--scenario = \"line\": not used with --plant (study --plant takes --plant, --task"},
    {"--fractional gl_fft", "--fractional = \"gl_fft\": not used with --plant (study --plant takes"},
    {"--robot {dir}/missing.json", "--robot = \"{dir}/missing.json\": not used with --plant"},
    {"--controller paper", "--controller = \"paper\": with --plant the controller is a plant controller's form"},
    {"--controller fopid_series --variants pid", "--variants = pid: with a plant, variants fix fopid's Kp, Ki, Kd, a, b; the controller is fopid_series"},
    {"--variants foo", "--variants = \"foo\": unknown variant"},
    {"--fix Ti=1", "--fix: unknown parameter \"Ti\" of fopid (expected Kp, Ki, Kd, a, b)"},
    {"--fix a=3", "--fix a = 3: must be in (0, 2]"},
    {"--bounds Kp=2:1", "--bounds Kp=2:1: lower bound 2 > upper bound 1"},
    {"--bounds Kp=1", "--bounds Kp = \"1\": expected LOW:HIGH"},
    {"--max-sensitivity 0.5", "--max-sensitivity = 0.5: must be in (1, 1000]"},
    {"--min-phase-margin 95", "--min-phase-margin = 95: must be in (0, 90] degrees"},
    {"--min-phase-margin x", "--min-phase-margin = \"x\": must be a finite number"},
    {"--uncertainty K=1.5", "--uncertainty K = 1.5: the relative spread must be in (0, 1)"},
    {"--uncertainty T=0.1,T=0.2", "--uncertainty T = 0.2: varies the same coefficient as T"},
    {"--samples 4", "--samples = \"4\": only used with --uncertainty (robust tuning)"},
    {"--draw-seed 4", "--draw-seed = \"4\": only used with --uncertainty (robust tuning)"},
    {"--uncertainty K=0.2 --risk cvar:1.5", "--risk = \"cvar:1.5\": Q = 1.5 must be in (0, 1)"},
    {"--uncertainty K=0.2 --samples 0", "--samples = 0: must be in [1, 100000]"},
    {"--initial Kp=1", "--initial = \"Kp=1\": Ki is missing (give all of Kp, Ki, Kd, a, b)"},
    {"--initial Ti=1,Kp=1,Kd=0,a=1,b=1", "--initial: Ti is a gain of fopid_series, not of fopid"},
    {"--task foo", "--task = \"foo\": unknown task (expected one of: setpoint, load, both)"},
    {"--horizon -1", "--horizon = -1: must be a finite number > 0"},
    {"--sample-time 0.3", "--sample-time = 0.3: the dead time 0.5 s must be a whole number of steps"},
    {"--error-cap 0", "--error-cap = 0: must be > 0"},
    {"--optimizer ea,foo", "--optimizer = \"foo\": unknown optimiser"},
    {"--seeds 0", "--seeds = 0: must be in [1, 100000]"},
    {"--objectives iae,effort", "--objectives = \"iae,effort\": not for study"},
    {"--plant '1/(s+1'", "--plant = \"1/(s+1\": column 7: expected"},
    {"--plant {dir}/missing.json", "{dir}/missing.json: file not found"},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, PlantStudyFlag, ::testing::ValuesIn(rows<BadInput>(kPlantStudyFlagCases)));

// The robot's study: a plant's constraints and loop flags refused without --plant.
TEST(PlantStudyFlag, APlantsFlagWithoutPlantIsRefused) {
  TempDir dir;
  make_fixtures(dir);
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {"--max-sensitivity 1.4", "--max-sensitivity: a constraint of study --plant (the robot's study has none"},
           {"--require-stable", "--require-stable: a constraint of study --plant"},
           {"--min-phase-margin 30", "--min-phase-margin: a constraint of study --plant"},
           {"--task load", "--task = \"load\": a flag of a plant's loop, only used with --plant"},
           {"--controller fopid", "--controller = \"fopid\": a plant controller's form, only used with --plant"}}) {
    expect_refused(dir, "study --quiet --scenario line --budget 8 --seeds 2 --out {dir}/out.json " + arguments, message);
  }
}

class PlantDrawsFlag : public ::testing::TestWithParam<BadInput> {};

TEST_P(PlantDrawsFlag, OneLineExitTwoOutputsUntouched) {
  TempDir dir;
  make_fixtures(dir);
  const std::string command = with_defaults(
      "simulate",
      {{"--plant", "'exp(-0.5*s)/(s+1)'"}, {"--gains", "Kp=1,Ki=0.5,Kd=0,a=1,b=1"}, {"--out", "{dir}/sim"}},
      GetParam().arguments);
  expect_refused(dir, command, GetParam().message);
}

const char* const kPlantDrawsFlagCases[][2] = {
    {"--seed 3", "--seed = \"3\": only used with --uncertainty (the draws are of the plant's parameters)"},
    {"--threads 2", "--threads = \"2\": only used with --uncertainty"},
    {"--uncertainty K=1.5 --draws 5", "--uncertainty K = 1.5: the relative spread must be in (0, 1)"},
    {"--uncertainty Q=0.1", "--uncertainty Q = \"0.1\": unknown parameter (expected K, L, T, alpha, a<i> or b<j>)"},
    {"--plant '1/(s+1)' --uncertainty L=0.1", "--uncertainty L = \"0.1\": the plant has no dead time to vary"},
    {"--uncertainty K=0.2 --draws 0", "--draws = 0: must be"},
    {"--uncertainty K=0.2 --draws x", "--draws = \"x\": must be a whole number"},
    {"--uncertainty K=0.2 --seed -1", "--seed = \"-1\": must be a whole number in [0, 18446744073709551615]"},
    {"--uncertainty K=0.2 --threads -1", "--threads = -1"},
    {"--uncertainty K=0.2 --rank-timeout 5", "--rank-timeout = \"5\": a flag of the robot, not used with --plant"},
    {"--uncertainty K=0.2 --out {dir}/a_file", "--out = {dir}/a_file"},
    {"--uncertainty K=0.2 --gains Kp=1,Ki=0.5", "--gains = \"Kp=1,Ki=0.5\": Kd is missing"},
    {"--uncertainty K=0.2 --samples 3", "The following arguments were not expected: 3 --samples"},
};

INSTANTIATE_TEST_SUITE_P(Catalogue, PlantDrawsFlag, ::testing::ValuesIn(rows<BadInput>(kPlantDrawsFlagCases)));

// Without --plant, --gains has the robot's default; a plant's flag or form is refused.
TEST(PlantSimulateFlag, APlantsFlagWithoutPlantIsRefused) {
  TempDir dir;
  make_fixtures(dir);
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {"--task load", "--task = \"load\": a flag of a plant's loop, only used with --plant"},
           {"--horizon 5", "--horizon = \"5\": a flag of a plant's loop, only used with --plant"},
           {"--sample-time 0.1", "--sample-time = \"0.1\": a flag of a plant's loop"},
           {"--controller fopid_series", "--controller = \"fopid_series\": a plant controller's form, only used with --plant"}}) {
    expect_refused(dir, "simulate --scenario line --out {dir}/sim " + arguments, message);
  }
  expect_refused(dir, "simulate --plant '1/(s+1)' --out {dir}/sim", "--gains: with --plant the controller's gains must be given (Kp=..,Ki=..,Kd=..,a=..,b=..)");
}

// ---- plot, export and eval on a plant (issue 23): each new flag and input refused -------------------

const char* const kPlantOutputFlagCases[][2] = {
    {"plot --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --out {dir}/fig --scenario circle",
     "--scenario = \"circle\": a flag of the robot, not used with --plant"},
    {"plot --plant '1/(s+1)' --out {dir}/fig", "--gains: with --plant the controller's gains must be given (Kp=..,Ki=..,Kd=..,a=..,b=..)"},
    {"plot --plant '1/(s+1)' --gains Kp=1,Ti=1,Td=0,nu=1,N=10 --out {dir}/fig", "--gains: Ti is a gain of fopid_series, not of fopid"},
    {"plot --plant '1/(s+' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --out {dir}/fig", "--plant = \"1/(s+\": column 6: expected"},
    {"plot --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --horizon -1 --out {dir}/fig", "--horizon = -1: must be a finite number > 0"},
    {"plot --gains paper --task load --out {dir}/fig", "--task = \"load\": a flag of a plant's loop, only used with --plant"},
    {"plot --gains paper --controller fopid --out {dir}/fig", "--controller = \"fopid\": a plant controller's form, only used with --plant"},
    {"export --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --format c --precision float --out {dir}/c.h",
     "--precision = \"float\": a plant's controller is exported in double only"},
    {"export --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --format c --memory 0 --out {dir}/c.h", "--memory = 0: must be in [1, 1000000]"},
    {"export --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --format yaml --out {dir}/c.h",
     "--format = \"yaml\": unknown format (expected one of: json, c)"},
    {"export --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --format c --fractional gl --out {dir}/c.h",
     "--fractional = \"gl\": a flag of the robot, not used with --plant"},
    {"export --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --format c --sample-time 0 --out {dir}/c.h",
     "--sample-time = 0: must be a finite number > 0"},
    {"export {dir}/gains_ok.json --plant '1/(s+1)' --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --format c --out {dir}/c.h",
     "input = \"{dir}/gains_ok.json\": with --plant the controller is --gains; give a file or --plant, not both"},
    {"export {dir}/gains_ok.json --format c --gains Kp=1,Ki=0.5,Kd=0,a=1,b=1 --out {dir}/c.h",
     "--gains = \"Kp=1,Ki=0.5,Kd=0,a=1,b=1\": only with --plant (the input file holds the robot's gains)"},
    {"export {dir}/gains_ok.json --format c --task load --out {dir}/c.h", "--task = \"load\": a flag of a plant's loop, only used with --plant"},
    {"export --format c --out {dir}/c.h", "input: required (a result file of tune, a gains file or a metrics file of simulate; or --plant with --gains)"},
    {"eval --plant '1/(s+1)' --seed 3", "--seed = \"3\": a flag of the robot, not used with --plant"},
    {"eval --plant '1/(s+1)' --samples 4", "--samples = \"4\": a flag of the robot, not used with --plant"},
    {"eval --plant '1/(s+1)' --gains {dir}/gains_ok.json", "--gains = \"{dir}/gains_ok.json\": a flag of the robot, not used with --plant"},
    {"eval --plant '1/(s+1)' --controller fopid_series --derivative-filter 0.1",
     "--derivative-filter = \"0.1\": the derivative filter is fopid's (fopid_series filters by N)"},
    {"eval --task both", "--task = \"both\": a flag of a plant's loop, only used with --plant"},
};

TEST(PlantOutputFlagCatalogue, OneLineExitTwoOutputsUntouched) {
  TempDir dir;
  make_fixtures(dir);
  for (const BadInput& bad : rows<BadInput>(kPlantOutputFlagCases)) {
    SCOPED_TRACE(bad.arguments);
    expect_refused(dir, bad.arguments, bad.message);
  }
}

// ---- tune --plant's frequency-domain specifications (issue 24) ----------------------------------

TEST(PlantTuneSpecFlag, OneLineExitTwoOutputsUntouched) {
  TempDir dir;
  make_fixtures(dir);
  const std::string base = "tune --plant dc_servo --budget 16 --quiet --out {dir}/t.json ";
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {"--crossover 2.51", "--crossover = 2.51: needs --phase-margin (the phase margin at it, degrees)"},
           {"--phase-margin 60", "--phase-margin: a specification at the crossover; give --crossover too"},
           {"--flat-phase", "--flat-phase: a specification at the crossover; give --crossover too"},
           {"--noise-rejection 10:-20", "--noise-rejection: a specification at the crossover; give --crossover too"},
           {"--crossover 0 --phase-margin 60", "--crossover = 0: must be a finite number > 0 rad/s"},
           {"--crossover -1 --phase-margin 60", "--crossover = -1: must be a finite number > 0 rad/s"},
           {"--crossover nan --phase-margin 60", "--crossover = \"nan\": must be a finite number"},
           {"--crossover 1 --phase-margin 180", "--phase-margin = 180: must lie in (0, 180) degrees"},
           {"--crossover 1 --phase-margin 0", "--phase-margin = 0: must lie in (0, 180) degrees"},
           {"--crossover 1 --phase-margin 60 --noise-rejection 10", "--noise-rejection = \"10\": expected W:A_dB, a frequency in rad/s and a limit in dB (e.g. 10:-20)"},
           {"--crossover 1 --phase-margin 60 --noise-rejection x:-20", "--noise-rejection frequency = \"x\""},
           {"--crossover 1 --phase-margin 60 --noise-rejection 0:-20", "--noise-rejection frequency = 0: must be a finite number > 0 rad/s"},
           {"--crossover 1 --phase-margin 60 --disturbance-rejection 0.1:inf", "--disturbance-rejection limit = \"inf\""},
           {"--crossover 1 --phase-margin 60 --disturbance-rejection 1:2:3", "--disturbance-rejection = \"1:2:3\": expected W:A_dB"},
           {"--crossover 1 --phase-margin 60 --max-sensitivity 1.4", "--max-sensitivity: not used with --crossover"},
           {"--crossover 1 --phase-margin 60 --require-stable",
            "--crossover = 1: a frequency-domain design takes neither --objectives, --uncertainty, --require-stable nor "
            "--min-phase-margin; leave those out"},
           {"--crossover 1 --phase-margin 60 --uncertainty K=0.2",
            "--crossover = 1: a frequency-domain design takes neither --objectives"}}) {
    expect_refused(dir, base + arguments, message);
  }
  expect_refused(dir, "tune --scenario line --budget 16 --out {dir}/t.json --crossover 1 --phase-margin 60",
                 "--crossover: a frequency-domain specification of a plant's loop, only used with --plant");
}

// ---- export ------------------------------------------------------------------------------------

void check_export_flag(const BadInput& bad) {
  TempDir dir;
  make_fixtures(dir);
  // The input first (a positional word), then the case's flags.
  const std::string command = with_defaults(bad.arguments.rfind("{dir}", 0) == 0 ? "export" : "export {dir}/gains_ok.json",
                                            {{"--format", "c"}, {"--out", "{dir}/c.h"}}, bad.arguments);
  expect_refused(dir, command, bad.message);
}

const char* const kExportFlagCases[][2] = {
    {"--format yaml", "--format = \"yaml\": unknown format (expected one of: json, c)"},
    {"--format ''", "--format = \"\": unknown format (expected one of: json, c)"},
    {"--precision half", "--precision = \"half\": unknown precision (expected one of: double, float)"},
    {"--memory 0", "--memory = 0: must be in [1, 1000000]"},
    {"--memory 1000001", "--memory = 1000001: must be in [1, 1000000]"},
    {"--memory x", "--memory = \"x\": must be a whole number"},
    {"--fractional oustaloup --memory 10", "--memory = 10: only for full-memory GL (gl, gl_fft) and gl_blocked's blocks; oustaloup keeps what it was tuned with"},
    {"--latency -2", "--latency = -2: must be in [0, 1000] (whole samples)"},
    {"--channel-weights 0,0,0", "--channel-weights = 0,0,0: not all may be 0"},
    {"--out {dir}/gains_ok.json", "--out = {dir}/gains_ok.json: would replace the input input file = {dir}/gains_ok.json"},
    {"--out {dir}/a_folder", "--out = {dir}/a_folder: cannot write: is a folder"},
    {"--out ''", "--out = \"\": must not be empty"},
    {"{dir}/missing.json", "{dir}/missing.json: file not found"},
    {"{dir}/gains_negative.json", "{dir}/gains_negative.json Kp = -2: gains must be >= 0"},
    {"{dir}/gains_typo.json", "{dir}/gains_typo.json: c = 1: unknown field"},
    {"{dir}/result_like.json", "{dir}/result_like.json: Kp: missing (a required field)"},
    {"{dir}/gains_ok.json --stray", "The following argument was not expected: --stray"},
};

TEST(ExportFlagCatalogue, OneLineExitTwoOutputsUntouched) {
  run_catalogue(rows<BadInput>(kExportFlagCases), check_export_flag);
}

// ---- analyze -----------------------------------------------------------------------------------

void check_analyze_flag(const BadInput& bad) {
  TempDir dir;
  make_fixtures(dir);
  const std::string command = with_defaults(
      "analyze", {{"--scenario", "line"}, {"--out", "{dir}/an.json"}}, bad.arguments);
  expect_refused(dir, command, bad.message);
}

const char* const kAnalyzeFlagCases[][2] = {
    {"--verdict-thresholds worst_draw_ratio=0.5", "--verdict-thresholds worst_draw_ratio = 0.5: must be >= 1"},
    {"--verdict-thresholds bound_margin=1", "--verdict-thresholds bound_margin = 1: must be in [0, 0.5)"},
    {"--probe-horizon 0", "--probe-horizon = 0: must be a finite number in [100, 100000] s"},
    {"--probe-horizon 99.9", "--probe-horizon = 99.9: must be a finite number in [100, 100000] s"},
    {"--probe-horizon 100001", "--probe-horizon = 100001: must be a finite number in [100, 100000] s"},
    {"--probe-horizon nan", "--probe-horizon = \"nan\": must be a finite number"},
    {"--probe-horizon 3600.01", "--probe-horizon = 3600.01: must be a whole number of samples of scenario line (T0 = 0.1 s)"},
    {"--scenario line --substeps 1000 --probe-horizon 20000", "--probe-horizon = 20000: scenario line would take 2e+08 RK4 steps (at most 1e7)"},
    {"--controller offset", "--controller = \"offset\": unknown controller (expected one of: paper, offset_point)"},
    {"--lookahead 0", "--lookahead = 0: must be a finite number > 0"},
    {"--uncertainty default", "--uncertainty = \"default\": analyze studies the nominal loop"},
    {"--gains Kp=-1,Ki=1,Kd=1,a=1,b=1", "--gains Kp = -1: gains must be >= 0"},
    {"--gains {dir}/missing.json", "{dir}/missing.json: file not found"},
    {"--threads -1", "--threads = -1: must be in [0, 1024] (0: all cores)"},
    {"--out {dir}/a_folder", "--out = {dir}/a_folder: cannot write: is a folder"},
    {"--out {dir}/an.json --markdown {dir}/an.json", "--markdown = {dir}/an.json: the same file as --out = {dir}/an.json"},
    {"--robot {dir}/robot.json --out {dir}/robot.json", "--out = {dir}/robot.json: would replace the input --robot = {dir}/robot.json"},
    {"--out ''", "--out = \"\": must not be empty"},
    {"--budget 3", "The following arguments were not expected: 3 --budget"},
    {"--gnuplot gp", "--gnuplot = gp: only used with --plot (it sets the program that draws the figures)"},
    {"--plot {dir}/a_file", "--plot = {dir}/a_file: cannot write: is a regular file, not a folder"},
    {"--plot {dir}/figs --gnuplot /nonexistent/gp", "gnuplot = \"/nonexistent/gp\": not found"},
    {"--gains /dev/urandom", "/dev/urandom: is a character device, not a JSON file"},
    {"--markdown \"$(printf '\\377')\"", "--markdown = \"\\xff\": must be UTF-8 text"},
    {"--probe-horizn 100", "(--probe-horizn: did you mean --probe-horizon?)"},
};

TEST(AnalyzeFlagCatalogue, OneLineExitTwoOutputsUntouched) {
  run_catalogue(rows<BadInput>(kAnalyzeFlagCases), check_analyze_flag);
}

// ---- plot, report and eval: their outputs and input files -------------------------------------

void check_plot_report_flag(const BadInput& bad) {
  TempDir dir;
  make_fixtures(dir);
  expect_refused(dir, bad.arguments, bad.message);
}

const char* const kPlotReportCases[][2] = {
    {"plot {dir}/out.json --out {dir}/a_fifo", "--out = {dir}/a_fifo: cannot write: is a FIFO (named pipe), not a folder"},
    {"plot {dir}/out.json --out {dir}/a_file", "--out = {dir}/a_file: cannot write: is a regular file, not a folder"},
    {"plot {dir}/out.json --out -", "--out = \"-\": must be a folder"},
    {"report {dir}/out.json --out {dir}/a_fifo", "--out = {dir}/a_fifo: cannot write: is a FIFO (named pipe), not a regular file"},
    {"report {dir}/out.json --out {dir}/out_link.json", "--out = {dir}/out_link.json: would replace the input result file = {dir}/out.json"},
    {"report {dir}/gains_dup.json --out {dir}/r.md", "{dir}/gains_dup.json: Kp: key given twice in one object"},
    // input files that are not files
    {"plot /dev/zero --out {dir}/figs", "/dev/zero: is a character device, not a JSON file"},
    {"report /dev/urandom --out {dir}/r.md", "/dev/urandom: is a character device, not a JSON file"},
    {"report {dir}/huge.json --out {dir}/r.md", "{dir}/huge.json: 268435457 bytes, more than an input file may have"},
    {"plot {dir}/a_fifo --out {dir}/figs", "{dir}/a_fifo: a pipe or FIFO that nothing was written to within 10 s"},
    {"plot --gains /dev/zero --out {dir}/figs", "/dev/zero: is a character device, not a JSON file"},
    {"report {dir}/out.json --out \"{dir}/$(printf 'r\\377.md')\"", "--out = \"{dir}/r\\xff.md\": must be UTF-8 text"},
    // eval: its flags and files (its lines are answered, not refused: cli_eval_test.cpp)
    {"eval --scenario /dev/zero", "/dev/zero: is a character device, not a JSON file"},
    {"eval --uncertainty /dev/urandom", "/dev/urandom: is a character device, not a JSON file"},
    {"eval --robot \"$(printf '\\377')\"", "--robot = \"\\xff\": must be UTF-8 text"},
    {"eval --sed 3", "(--sed: did you mean --seed?)"},
};

TEST(PlotReportFlagCatalogue, OneLineExitTwoOutputsUntouched) {
  run_catalogue(rows<BadInput>(kPlotReportCases), check_plot_report_flag);
}

// ---- scenario files: each field class, through `simulate --scenario FILE` ---------------------

struct BadField {
  std::string scenario;  // scenarios/<this>.json is changed
  std::string pointer;   // the JSON pointer of the changed field
  std::string value;     // its new text, written as it is (so 1e999 and NaN can be tried); "" removes it
  std::string message;
};
std::string case_name(const BadField& p) { return p.scenario + p.pointer + " = " + p.value; }

void check_scenario_field(const BadField& bad) {
  TempDir dir;
  make_fixtures(dir);
  nlohmann::json j = nlohmann::json::parse(read_file(source_path("scenarios/" + bad.scenario + ".json")));
  const nlohmann::json::json_pointer pointer(bad.pointer);
  std::string text;
  if (bad.value.empty()) {
    j[pointer.parent_pointer()].erase(pointer.back());
    text = j.dump(2);
  } else {
    j[pointer] = "@VALUE@";
    text = replace_all(j.dump(2), "\"@VALUE@\"", bad.value);
  }
  write_file(dir.file("bad.json"), text);
  expect_refused(dir, "simulate --out {dir}/sim --scenario {dir}/bad.json", "{dir}/bad.json: " + bad.message);
  // The same file is refused by tune too, before any output.
  expect_refused(dir, "--quiet --budget 5 --out {dir}/out.json --scenario {dir}/bad.json",
                 "{dir}/bad.json: " + bad.message);
}

const char* const kScenarioFieldCases[][4] = {
    // missing
    {"circle", "/horizon_s", "", "horizon_s: missing (a required field)"},
    {"circle", "/robot/mass_kg", "", "robot.mass_kg: missing (a required field)"},
    {"circle", "/reference/type", "", "reference.type: missing (a required field)"},
    {"circle", "/start", "", "start: missing (a required field)"},
    {"circle", "/disturbance", "", "disturbance: missing (a required field)"},
    {"s_shape", "/reference/segments/1/duration_s", "", "reference.segments[1].duration_s: missing"},
    // wrong type
    {"circle", "/horizon_s", "\"63\"", "horizon_s = \"63\": must be a number, got string"},
    {"circle", "/robot", "\"robot.json\"", "robot = \"robot.json\": must be a JSON object, got string"},
    {"circle", "/substeps", "true", "substeps = true: must be a whole number, got boolean"},
    {"circle", "/start/x_m", "null", "start.x_m = null: must be a number, got null"},
    {"circle", "/id", "7", "id = 7: must be a string, got number"},
    {"s_shape", "/reference/segments", "{}", "reference.segments = {}: must be a non-empty array of objects"},
    {"s_shape", "/reference/segments/0", "[0.1, 0, 10]", "reference.segments[0] = [0.1,0,10]: must be a JSON object, got array"},
    // empty
    {"circle", "/id", "\"\"", "id = \"\": must be non-empty lower-case letters, digits, '_' or '-'"},
    {"circle", "/robot", "{}", "robot.mass_kg: missing (a required field)"},
    {"s_shape", "/reference/segments", "[]", "reference.segments = []: must be a non-empty array of objects"},
    {"circle", "/reference/type", "\"\"", "reference.type = \"\": unknown reference type"},
    // NaN and infinity (JSON has neither: a literal is a syntax error, 1e999 overflows)
    {"circle", "/horizon_s", "1e999", "not valid JSON: number 1e999 at line"},
    {"circle", "/horizon_s", "-1e999", "not valid JSON: number -1e999 at line"},
    {"circle", "/robot/mass_kg", "NaN", "not valid JSON: parse error"},
    {"circle", "/robot/mass_kg", "Infinity", "not valid JSON: parse error"},
    {"circle", "/robot/mass_kg", "\"nan\"", "robot.mass_kg = \"nan\": must be a number, got string"},
    {"circle", "/start/theta_rad", "\"inf\"", "start.theta_rad = \"inf\": must be a number, got string"},
    // negative, zero or out of range where that is meaningless
    {"circle", "/horizon_s", "-3", "horizon_s = -3: must be > 0"},
    {"circle", "/horizon_s", "0", "horizon_s = 0: must be > 0"},
    {"circle", "/horizon_s", "63.05", "horizon_s = 63.05: must be a whole, non-zero number of sample_time_s (0.1)"},
    {"circle", "/horizon_s", "1e300", "horizon_s = 1e+300: horizon_s / sample_time_s = 1e+301 must be <= "},
    {"circle", "/sample_time_s", "0", "sample_time_s = 0: must be > 0"},
    {"circle", "/substeps", "0", "substeps = 0: must be in [1, 10000]"},
    {"circle", "/substeps", "10001", "substeps = 10001: must be in [1, 10000]"},
    {"circle", "/substeps", "2.5", "substeps = 2.5: must be a whole number in [1, 10000]"},
    {"s_shape", "/substeps", "10000", "substeps = 10000: horizon_s / sample_time_s * substeps = "},
    {"circle", "/robot/mass_kg", "-1", "robot.mass_kg = -1: must be > 0"},
    {"circle", "/robot/wheel_radius_m", "0", "robot.wheel_radius_m = 0: must be > 0"},
    {"circle", "/robot/inertia_kg_m2", "0.000036", "robot.inertia_kg_m2 = 3.6e-05: must be >= m d^2"},
    {"circle", "/robot/tau_max_N_m", "0", "robot.tau_max_N_m = 0: must be > 0"},
    {"circle", "/reference/radius_m", "0", "reference.radius_m = 0: must be > 0"},
    {"circle", "/reference/rate_rad_s", "0", "reference.rate_rad_s = 0: must be non-zero"},
    {"lemniscate", "/reference/period_s", "-1", "reference.period_s = -1: must be > 0"},
    {"s_shape", "/reference/segments/0/duration_s", "0", "reference.segments[0].duration_s = 0: must be > 0"},
    {"s_shape", "/reference/segments/0/v_m_s", "-0.1", "reference.segments[0].v_m_s = -0.1: must be >= 0"},
    {"line_disturbed", "/disturbance/frequency_rad_s", "-2", "disturbance.frequency_rad_s = -2: must be >= 0"},
    // unknown key (a typo) and unknown type
    {"circle", "/horizon", "63", "horizon = 63: unknown field"},
    {"circle", "/robot/mas_kg", "0.65", "robot.mas_kg = 0.65: unknown field"},
    {"circle", "/reference/colour", "\"red\"", "reference.colour = \"red\": unknown field"},
    {"line_disturbed", "/disturbance/phase", "0", "disturbance.phase = 0: unknown field"},
    {"circle", "/reference/type", "\"spiral\"", "reference.type = \"spiral\": unknown reference type (expected one of: circle, lemniscate, segments)"},
    {"circle", "/disturbance/type", "\"gust\"", "disturbance.type = \"gust\": unknown disturbance type (expected one of: none, sinusoid)"}
};

TEST(ScenarioFieldCatalogue, OneLineExitTwoNamingFileFieldValueAndRule) {
  run_catalogue(rows<BadField>(kScenarioFieldCases), check_scenario_field);
}

}  // namespace
}  // namespace fopid
