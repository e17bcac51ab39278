// A write that fails loses nothing (issue 21, defect 4): on a full file system Table 1 is on the
// screen first, every output that cannot be written is kept in the temporary folder (named in
// its message), and a checkpoint that cannot be written is a warning while the run goes on.
//
// The full file system is a 16 kB tmpfs, filled, mounted in a mount namespace of the command's
// own (unshare -m: it vanishes with the command and is seen by nobody else). That needs the
// right to mount (root, as CI runs); elsewhere the tests are skipped.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::repeatable_part;
using testing_support::run_cli;
using testing_support::run_command;
using testing_support::shell_word;
using testing_support::TempDir;

bool can_mount_a_full_disk() {
  return run_command("unshare -m sh -c 'mount -t tmpfs -o size=16k tmpfs /mnt'").exit_code == 0;
}

// `arguments` of fopid_tune with `full` a full file system, TMPDIR `tmp`.
testing_support::CommandResult run_on_full_disk(const std::string& full, const std::string& tmp,
                                                const std::string& arguments) {
  const std::string script = "mount -t tmpfs -o size=16k tmpfs " + shell_word(full) + " && head -c 16384 /dev/zero > " +
                             shell_word(full + "/filler") + " 2>/dev/null; TMPDIR=" + shell_word(tmp) + " exec " +
                             FOPID_TUNE_BINARY + " " + arguments;
  return run_command("unshare -m sh -c " + shell_word(script));
}

TEST(CliWriteFailure, AFullDiskKeepsTheResultInTheTemporaryFolderAndTable1IsPrintedFirst) {
  if (!can_mount_a_full_disk()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  TempDir dir;
  fs::create_directory(dir.file("full"));
  fs::create_directory(dir.file("tmp"));
  const std::string job = "--scenario line --budget 40 --seed 3 --quiet";
  const auto r = run_on_full_disk(dir.file("full"), dir.file("tmp"),
                                  job + " --out " + dir.file("full/r.json") + " --markdown " + dir.file("full/t.md"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("| Optimal value (ea) |"));  // Table 1, before the writes
  // One line per output, naming it, the reason and where its content is.
  const std::regex kept("fopid_tune: --out = " + dir.file("full/r.json") +
                        ": cannot write: write failed: No space left on device; its content is kept in (" +
                        dir.file("tmp") + "/fopid_tune-[0-9]+-out-r\\.json) instead\n");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(r.err, match, kept)) << r.err;
  const std::string fallback = match[1];
  EXPECT_THAT(r.err, HasSubstr("fopid_tune: --markdown = " + dir.file("full/t.md") + ": cannot write"));
  // The kept result is the result: the same as a run that could write it.
  const auto good = run_cli(job + " --out " + dir.file("good.json"));
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_EQ(repeatable_part(nlohmann::json::parse(read_file(fallback))).dump(),
            repeatable_part(nlohmann::json::parse(read_file(dir.file("good.json")))).dump());
  bool markdown_kept = false;
  for (const auto& e : fs::directory_iterator(dir.file("tmp"))) {
    if (e.path().filename().string().ends_with("-markdown-t.md")) {
      // The same Table 1 (the verdict after it is a table in Markdown, lines on the terminal).
      markdown_kept = testing_support::before_verdict(read_file(e.path())) == testing_support::before_verdict(good.out);
    }
  }
  EXPECT_TRUE(markdown_kept) << "the kept Table 1 is the printed one";
}

TEST(CliWriteFailure, ACheckpointThatCannotBeWrittenIsAWarningAndTheRunGoesOn) {
  if (!can_mount_a_full_disk()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  TempDir dir;
  fs::create_directory(dir.file("full"));
  const std::string job = "--scenario line --budget 100 --seed 3 --quiet";
  const auto r = run_on_full_disk(dir.file("full"), dir.path().string(),
                                  job + " --out " + dir.file("r.json") + " --checkpoint " + dir.file("full/ck.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "fopid_tune: warning: --checkpoint = " + dir.file("full/ck.json") +
                       ": cannot write: write failed: No space left on device; the run goes on, trying again after "
                       "every generation (the file keeps the last checkpoint written, if any)\n");
  const auto good = run_cli(job + " --out " + dir.file("good.json"));
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_EQ(testing_support::repeatable_result(dir.file("r.json")), testing_support::repeatable_result(dir.file("good.json")));
}

}  // namespace
}  // namespace fopid
