// What a user reads about the program: --version, --help, the man pages (made by help2man at
// build time) and the bash completion (packaging/fopid_tune.bash): each covers every command
// and exactly the flags the program takes, and `cmake --install` puts the pages and the
// completion where man and bash look for them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "docs/guide_pages.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::read_file;
using testing_support::run_cli;
using testing_support::shell_word;
using testing_support::source_path;
using testing_support::TempDir;
using testing_support::write_file;

const std::vector<std::string> kCommands = {"tune", "simulate", "plot", "eval", "report", "study", "analyze", "export"};

// The flags a command's --help lists ("--budget", ...), without -h/--help.
std::set<std::string> help_flags(const std::string& command) {
  const auto r = run_cli(command + " --help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> flags;
  const std::regex flag(R"(^ +(--[a-z][a-z0-9-]*))");
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, flag) && m[1] != "--help") flags.insert(m[1]);
  }
  return flags;
}

// The words bash completes for `fopid_tune WORDS...` with the cursor on the last word.
std::set<std::string> completions(const std::vector<std::string>& words) {
  TempDir dir;
  std::string array = "fopid_tune";
  for (const std::string& w : words) array.append(" ").append(shell_word(w));
  std::string script = "source ";
  script.append(shell_word(source_path("packaging/fopid_tune.bash")))
      .append("\nCOMP_WORDS=(").append(array).append(")\nCOMP_CWORD=").append(std::to_string(words.size()))
      .append("\n_fopid_tune\nprintf '%s\\n' \"${COMPREPLY[@]}\"\n");
  write_file(dir.file("complete.sh"), script);
  const std::string out = dir.file("out.txt");
  const std::string run = std::string("cd ").append(shell_word(dir.path().string())).append(" && bash complete.sh >out.txt");
  EXPECT_EQ(std::system(run.c_str()), 0);
  std::set<std::string> words_out;
  std::istringstream lines(read_file(out));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) words_out.insert(line);
  }
  return words_out;
}

TEST(CliDocs, VersionNamesTheProgram) {
  const auto r = run_cli("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "fopid_tune 0.1.0\n");
}

TEST(CliDocs, EveryUsageLineNamesTheProgramAndScenarioIdsAreDocumented) {
  EXPECT_THAT(run_cli("--help").out, HasSubstr("Usage: fopid_tune [OPTIONS] SUBCOMMAND"));
  for (const std::string& command : kCommands) {
    EXPECT_THAT(run_cli(command + " --help").out, HasSubstr("Usage: fopid_tune " + command + " [OPTIONS]"));
  }
  EXPECT_THAT(run_cli("simulate --help").out, HasSubstr("ids are lower-case letters, digits, _ and -"));
}

TEST(CliDocs, TheHelpEpilogueNamesEveryPageOfTheGuide) {
  const std::string help = run_cli("--help").out;
  std::set<std::string> named;
  const std::regex page(R"(docs/[A-Za-z_-]+\.md)");
  for (auto m = std::sregex_iterator(help.begin(), help.end(), page); m != std::sregex_iterator(); ++m) named.insert(m->str());
  const std::vector<std::string> pages = testing_support::guide_pages();
  EXPECT_EQ(named, std::set<std::string>(pages.begin(), pages.end()));
  EXPECT_THAT(help, HasSubstr("README.md"));
}

#ifdef FOPID_MAN_DIR
// The page's text as man shows it: help2man writes '-' as "\-".
std::string man_text(const std::string& page) {
  std::string text = read_file(std::string(FOPID_MAN_DIR) + "/" + page);
  for (auto at = text.find("\\-"); at != std::string::npos; at = text.find("\\-", at + 1)) text.erase(at, 1);
  return text;
}

TEST(CliDocs, TheManPagesCoverEveryCommandAndEveryFlag) {
  const std::string top = man_text("fopid_tune.1");
  EXPECT_THAT(top, HasSubstr(".TH FOPID_TUNE \"1\""));
  EXPECT_THAT(top, HasSubstr("fopid_tune 0.1.0"));
  for (const char* section : {".SH NAME", ".SH SYNOPSIS", ".SH DESCRIPTION", ".SH OPTIONS", ".SH \"EXIT STATUS\"",
                              ".SH EXAMPLES", ".SH \"SEE ALSO\""}) {
    EXPECT_THAT(top, HasSubstr(section));
  }
  for (const std::string& command : kCommands) {
    EXPECT_THAT(top, HasSubstr("fopid_tune-" + command + " (1)")) << "SEE ALSO names each page";
    const std::string page = man_text("fopid_tune-" + command + ".1");
    std::string title = command;
    std::transform(title.begin(), title.end(), title.begin(), [](unsigned char c) { return std::toupper(c); });
    EXPECT_THAT(page, HasSubstr(".TH FOPID_TUNE-" + title + " \"1\"")) << command;  // its own title
    EXPECT_THAT(page, HasSubstr("\nfopid_tune-" + command + " - "));  // NAME
    EXPECT_THAT(page, HasSubstr(".SH SYNOPSIS\n.B fopid_tune\n\\fI\\," + command + " "));
    const std::set<std::string> flags = help_flags(command);
    EXPECT_GE(flags.size(), 3u) << command;
    for (const std::string& flag : flags) EXPECT_THAT(page, HasSubstr("\\fB" + flag + "\\fR")) << command << " " << flag;
  }
}

TEST(CliDocs, TheManPagesRenderWithoutWarnings) {
  if (std::system("command -v groff >/dev/null 2>&1") != 0) FOPID_SKIP_FOR_MISSING("groff (Debian: groff-base)");
  TempDir dir;
  std::vector<std::string> pages = {"fopid_tune.1"};
  for (const std::string& command : kCommands) pages.push_back("fopid_tune-" + command + ".1");
  for (const std::string& page : pages) {
    const std::string err = dir.file(page + ".err");
    const std::string command = "groff -man -Tutf8 -ww -z " + shell_word(std::string(FOPID_MAN_DIR) + "/" + page) +
                                " 2>" + shell_word(err);
    EXPECT_EQ(std::system(command.c_str()), 0) << page;
    EXPECT_EQ(read_file(err), "") << page;
  }
}
#endif

TEST(CliDocs, BashCompletionOffersExactlyTheFlagsOfEachCommand) {
  for (const std::string& command : kCommands) {
    std::set<std::string> expected = help_flags(command);
    expected.insert("--help");
    EXPECT_EQ(completions({command, "--"}), expected) << command;
  }
  // No command typed: tune's flags (the default command), and the top-level --version.
  std::set<std::string> tune = help_flags("tune");
  tune.insert({"--help", "--version"});
  EXPECT_EQ(completions({"--"}), tune);
  EXPECT_EQ(completions({"--bud"}), std::set<std::string>{"--budget"});
  EXPECT_EQ(completions({""}), std::set<std::string>(kCommands.begin(), kCommands.end()));
  EXPECT_EQ(completions({"si"}), std::set<std::string>{"simulate"});
}

TEST(CliDocs, BashCompletionOffersTheNamesAFlagTakes) {
  EXPECT_EQ(completions({"--optimizer", ""}), (std::set<std::string>{"ea", "crs2", "isres", "esch", "neldermead", "sbplx", "cmaes", "xnes", "pso", "sade", "de1220", "gaco", "nsga2", "random", "all", "every"}));
  EXPECT_EQ(completions({"simulate", "--criterion", ""}), (std::set<std::string>{"iae", "ise", "itae", "itse"}));
  EXPECT_EQ(completions({"eval", "--fractional", "gl_"}), (std::set<std::string>{"gl_short", "gl_blocked", "gl_fft"}));
  EXPECT_EQ(completions({"analyze", "--controller", ""}), (std::set<std::string>{"paper", "offset_point"}));
  EXPECT_EQ(completions({"plot", "r.json", "--format", ""}), (std::set<std::string>{"png", "svg", "png,svg"}));
  EXPECT_EQ(completions({"--scenario", "line"}), (std::set<std::string>{"line", "line_disturbed"}));
  EXPECT_EQ(completions({"simulate", "--gains", "pa"}), std::set<std::string>{"paper"});
  EXPECT_EQ(completions({"--budget", ""}), std::set<std::string>{});  // a number: nothing to offer
  EXPECT_EQ(completions({"--max-torque", ""}), std::set<std::string>{});
  EXPECT_EQ(completions({"analyze", "--verdict-thresholds", "s"}),
            (std::set<std::string>{"saturated_fraction=", "sensitivity=", "settle_time_s=", "steady_error_m="}));
}

TEST(CliDocs, InstallPutsTheManPagesAndTheCompletionWhereTheyAreLookedFor) {
  TempDir dir;
  const std::string log = dir.file("install.log");
  const std::string command = std::string(FOPID_CMAKE_COMMAND) + " --install " + shell_word(FOPID_BUILD_DIR) +
                              " --prefix " + shell_word(dir.file("prefix")) + " >" + log + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(log);
  const std::string completion = dir.file("prefix/share/bash-completion/completions/fopid_tune");
  ASSERT_TRUE(fs::is_regular_file(completion));
  EXPECT_EQ(read_file(completion), read_file(source_path("packaging/fopid_tune.bash")));
#ifdef FOPID_MAN_DIR
  EXPECT_TRUE(fs::is_regular_file(dir.file("prefix/share/man/man1/fopid_tune.1")));
  for (const std::string& c : kCommands) {
    EXPECT_TRUE(fs::is_regular_file(dir.file("prefix/share/man/man1/fopid_tune-" + c + ".1"))) << c;
  }
#endif
}

}  // namespace
}  // namespace fopid
