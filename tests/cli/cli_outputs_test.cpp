// Where `tune` and `simulate` write, re-run as a new user ran them (issue 9): outputs written
// through symbolic links; devices, FIFOs and two outputs on one path refused before any work;
// any uint64 seed end to end; a recorded command that runs again when pasted into a shell; "-"
// as standard output. (Each refused input is also in the catalogue, cli_bad_input_test.cpp.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/results.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::names_in;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::repeatable_result;
using testing_support::run_cli;
using testing_support::shell_word;
using testing_support::TempDir;
using testing_support::write_file;

// The five gains of an --export file (without its "tuned" record).
// The five gains of an exported file (without what it says of their controller).
nlohmann::json gains_of(const std::string& export_file) {
  nlohmann::json j = nlohmann::json::parse(read_file(export_file));
  for (const char* key : {"schema", "controller_spec", "implementation", "closed_loop", "tuned"}) j.erase(key);
  return j;
}

// ---- defect 1: links are written through, what is not a regular file is refused --------------

TEST(CliOutputs, EveryFileOutputOfTuneIsWrittenThroughItsLink) {
  TempDir dir;
  fs::create_directories(dir.file("real"));
  fs::create_directories(dir.file("links"));
  const std::vector<std::string> names = {"best.json", "ck.json", "h.h", "out.json", "t.md"};
  for (const std::string& name : names) fs::create_symlink("../real/" + name, dir.file("links/" + name));
  write_file(dir.file("real/out.json"), "the previous result\n");  // one target exists already
  const std::string l = dir.file("links/");
  const auto r = run_cli("--scenario line --budget 60 --quiet --out " + l + "out.json --markdown " + l +
                         "t.md --checkpoint " + l + "ck.json --export " + l + "best.json --export-header " + l + "h.h");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string& name : names) EXPECT_TRUE(fs::is_symlink(dir.file("links/" + name))) << name;
  EXPECT_EQ(names_in(dir.file("real")), names);  // the targets, and no temporary left
  const auto result = nlohmann::json::parse(read_file(dir.file("real/out.json")));
  EXPECT_EQ(result["schema"], kResultSchema);
  EXPECT_EQ(read_file(dir.file("real/t.md")), r.out);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("real/ck.json")))["schema"], kCheckpointSchema);
  EXPECT_EQ(gains_of(dir.file("real/best.json")), result["table1"]["optimal"]);
  EXPECT_THAT(read_file(dir.file("real/h.h")), HasSubstr("#define FOPID_KP"));
}

TEST(CliOutputs, SimulateWritesIntoTheFolderALinkNames) {
  TempDir dir;
  fs::create_directories(dir.file("real"));
  fs::create_directory_symlink(dir.file("real"), dir.file("sim_link"));
  const auto r = run_cli("simulate --scenario circle,line --out " + dir.file("sim_link"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir.file("sim_link")));
  EXPECT_EQ(names_in(dir.file("real")),
            (std::vector<std::string>{".fopid_tune-simulate-files", "circle.csv", "line.csv", "metrics.json"}));
}

TEST(CliOutputs, ADeviceIsRefusedBeforeAnyWorkAndStaysADevice) {
  if (::geteuid() != 0) GTEST_SKIP() << "making a device (mknod) needs root";
  TempDir dir;
  const std::string device = dir.file("mynull");
  ASSERT_EQ(::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  // The command, with the progress line on: no line of it may appear.
  const auto r = run_cli("--scenario circle --budget 50 --out " + device);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "fopid_tune: --out = " + device +
                       ": cannot write: is a character device, not a regular file (it is not replaced)\n");
  EXPECT_EQ(fs::status(device).type(), fs::file_type::character);
  const auto simulate = run_cli("simulate --scenario circle --out " + device);
  EXPECT_EQ(simulate.exit_code, 2);
  EXPECT_THAT(simulate.err, HasSubstr("is a character device, not a folder"));
}

TEST(CliOutputs, ASimulateFileThatIsAFifoIsRefusedBeforeTheSimulation) {
  TempDir dir;
  fs::create_directories(dir.file("sim"));
  ASSERT_EQ(::mkfifo(dir.file("sim/line.csv").c_str(), 0644), 0);
  const auto r = run_cli("simulate --scenario circle,line --out " + dir.file("sim"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "fopid_tune: --out = " + dir.file("sim/line.csv") +
                       ": cannot write: is a FIFO (named pipe), not a regular file (it is not replaced)\n");
  EXPECT_EQ(r.out, "");  // not even the table: nothing was simulated
  EXPECT_EQ(names_in(dir.file("sim")), std::vector<std::string>{"line.csv"});
}

// ---- defect 3: two outputs on one path -------------------------------------------------------

TEST(CliOutputs, TwoOutputsOnOnePathAreRefusedBeforeAnyWork) {
  TempDir dir;
  fs::create_symlink(dir.file("x.json"), dir.file("link.json"));
  const std::string x = dir.file("x.json"), y = dir.file("y.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--out " + x + " --export-header " + x, "--export-header = " + x + ": the same file as --out = " + x},
      {"--markdown " + y + " --out " + y, "--markdown = " + y + ": the same file as --out = " + y},
      {"--out " + x + " --export " + dir.file("link.json"),
       "--export = " + dir.file("link.json") + ": the same file as --out = " + x},
      {"--out " + x + " --export " + dir.file("sub/../x.json"),
       "--export = " + dir.file("sub/../x.json") + ": the same file as --out = " + x},
      {"--out " + dir.file("figs/r.json") + " --plot " + dir.file("figs"),
       "--out = " + dir.file("figs/r.json") + ": inside the --plot folder " + dir.file("figs")},
  };
  for (const auto& [arguments, message] : cases) {
    const auto r = run_cli("--scenario circle --budget 50 " + arguments);  // progress on
    EXPECT_TRUE(refused_in_one_line(r, "fopid_tune: " + message)) << arguments;
    EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"link.json"}) << arguments;
  }
}

// ---- defect 2: any seed of the documented range, end to end -----------------------------------

TEST(CliSeeds, TheLargestSeedsAreRecordedExactlyAndReadBack) {
  for (const std::uint64_t seed : {std::uint64_t{18446744073709551615u}, std::uint64_t{9223372036854775807u}}) {
    TempDir dir;
    const auto r = run_cli("--scenario line --budget 60 --quiet --seed " + std::to_string(seed) + " --out " +
                           dir.file("r.json") + " --export " + dir.file("best.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto j = nlohmann::json::parse(read_file(dir.file("r.json")));
    EXPECT_EQ(j["seed"].get<std::uint64_t>(), seed);
    EXPECT_EQ(gains_of(dir.file("best.json")), j["table1"]["optimal"]);
    EXPECT_EQ(read_result_file(dir.file("r.json")).seed, seed);  // what plot and report read
    EXPECT_EQ(run_cli("simulate --scenario line --gains " + dir.file("r.json")).exit_code, 0);
  }
}

TEST(CliSeeds, SeedsBeyondADoublesPrecisionStayDistinct) {
  // 2^53 and 2^53 + 1 are one double: a seed read through a double would run both alike.
  TempDir dir;
  const std::uint64_t seed = std::uint64_t{1} << 53;
  for (const auto& [s, name] : {std::pair{seed, "a.json"}, std::pair{seed + 1, "b.json"}, std::pair{seed + 1, "c.json"}}) {
    const auto r = run_cli("--scenario line --budget 60 --quiet --seed " + std::to_string(s) + " --out " + dir.file(name));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_result_file(dir.file(name)).seed, s);
  }
  EXPECT_NE(repeatable_result(dir.file("a.json")), repeatable_result(dir.file("b.json")));
  EXPECT_EQ(repeatable_result(dir.file("b.json")), repeatable_result(dir.file("c.json")));
}

// ---- defect 9: the recorded command runs again ------------------------------------------------

TEST(CliCommand, TheRecordedCommandRunsAgainWhenPastedIntoAShell) {
  TempDir dir;
  // A space, quotes, $, *, a backslash and a newline: each would break an unquoted command.
  const std::string folder = dir.file("my results $HOME 'q' \"dq\" * \\ x");
  const std::string out = folder + "/r.json";
  const std::string markdown = dir.file("table\n1.md");
  const auto first = run_cli("--scenario line --budget 60 --seed 7 --quiet --out " + shell_word(out) +
                             " --markdown " + shell_word(markdown));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string command = nlohmann::json::parse(read_file(out))["command"].get<std::string>();
  EXPECT_EQ(command.find('\n'), std::string::npos) << command;  // one line
  const std::string expected = repeatable_result(out);
  fs::remove(out);
  fs::remove(markdown);
  // Pasted as it is, with `fopid_tune` standing for the built program.
  write_file(dir.file("again.sh"), std::string("fopid_tune() { '") + FOPID_TUNE_BINARY + "' \"$@\"; }\n" + command + "\n");
  ASSERT_EQ(std::system(("bash " + shell_word(dir.file("again.sh")) + " >/dev/null").c_str()), 0) << command;
  EXPECT_EQ(repeatable_result(out), expected);
  EXPECT_EQ(nlohmann::json::parse(read_file(out))["command"], command);
  EXPECT_EQ(read_file(markdown), first.out);
}

// ---- "-": standard output ----------------------------------------------------------------------

TEST(CliOutputs, OutDashWritesTheResultToStandardOutputAndNothingElse) {
  TempDir dir;
  const auto to_file = run_cli("--scenario line --budget 60 --quiet --out " + dir.file("r.json"));
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  ASSERT_FALSE(fs::exists("-"));
  const auto piped = run_cli("--scenario line --budget 60 --quiet --out -");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  write_file(dir.file("piped.json"), piped.out);
  EXPECT_EQ(repeatable_result(dir.file("piped.json")), repeatable_result(dir.file("r.json")));
  EXPECT_THAT(piped.out, Not(HasSubstr("| Parameter |")));  // no Table 1 in the JSON
  EXPECT_FALSE(fs::exists("-"));  // no file or folder named "-" in the current folder
  // --markdown -: Table 1 once, as the table a run prints.
  const auto table = run_cli("--scenario line --budget 60 --quiet --out " + dir.file("t.json") + " --markdown -");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_EQ(table.out, to_file.out);
}

}  // namespace
}  // namespace fopid
