// The library names its fields, the program its flags: tuner/flag_names.cpp maps one to the other
// in every message, and knows every field a library message names.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "flag_names.hpp"
#include "support/test_support.hpp"

namespace fopid::cli {
namespace {

TEST(FlagNames, LibraryFieldsBecomeFlags) {
  EXPECT_EQ(in_flag_names("RunOptions::budget = 0: must be >= 1"), "--budget = 0: must be >= 1");
  EXPECT_EQ(in_flag_names("RunOptions::population = 50: must be <= 100000 and <= RunOptions::budget (20)"),
            "--population = 50: must be <= 100000 and <= --budget (20)");
  EXPECT_EQ(in_flag_names("LoopElements::latency_samples = -1: must be in [0, 1000] (whole samples)"),
            "--latency = -1: must be in [0, 1000] (whole samples)");
  EXPECT_EQ(in_flag_names("ControllerExport::memory = 0: must be in [1, 1000000]"),
            "--memory = 0: must be in [1, 1000000]");
  EXPECT_EQ(flag_of_field("TuningProblem::threads"), "--threads");
  EXPECT_EQ(flag_of_field("ControllerExport::gains"), "");
}

TEST(FlagNames, OnlyWholeNamesOutsideQuotesAreMapped) {
  // A value the user typed stays as typed, with its escaped quotes.
  EXPECT_EQ(in_flag_names(R"(--scenario = "RunOptions::budget \" RunOptions::seed": unknown)"),
            R"(--scenario = "RunOptions::budget \" RunOptions::seed": unknown)");
  EXPECT_EQ(in_flag_names("XRunOptions::budget and RunOptions::budgets"),
            "XRunOptions::budget and RunOptions::budgets");
  EXPECT_EQ(in_flag_names("file.json: horizon_s = -3: must be > 0"), "file.json: horizon_s = -3: must be > 0");
  EXPECT_EQ(in_flag_names(""), "");
}

// The string literals of a C++ source (raw strings too), without its comments and characters.
std::vector<std::string> string_literals(const std::string& text) {
  std::vector<std::string> literals;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "//") == 0) {
      i = text.find('\n', i);
      if (i == std::string::npos) break;
    } else if (text.compare(i, 2, "/*") == 0) {
      i = text.find("*/", i + 2);
      if (i == std::string::npos) break;
      i += 2;
    } else if (text[i] == '\'' &&
               (i == 0 || std::isalnum(static_cast<unsigned char>(text[i - 1])) == 0)) {
      // A character literal ('"'), not a digit separator (10'000).
      for (++i; i < text.size() && text[i] != '\''; ++i) i += text[i] == '\\' ? 1 : 0;
      ++i;
    } else if (text.compare(i, 2, "R\"") == 0) {
      const std::size_t open = text.find('(', i);
      std::string close(1, ')');  // ")delimiter\"", built so that g++ 12 sees no -Wrestrict
      close.append(text, i + 2, open - i - 2);
      close += '"';
      const std::size_t end = text.find(close, open);
      literals.push_back(text.substr(open + 1, end - open - 1));
      i = end + close.size();
    } else if (text[i] == '"') {
      std::string literal;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') literal += text[i++];
        literal += text[i];
      }
      literals.push_back(literal);
      ++i;
    } else {
      ++i;
    }
  }
  return literals;
}

std::vector<std::filesystem::path> files_under(const std::string& root) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(testing_support::source_path(root))) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && (extension == ".cpp" || extension == ".hpp")) files.push_back(entry.path());
  }
  return files;
}

// Every "Type::member" in a string of the library is a field some flag sets, or one of these,
// which no flag sets (a library caller's mistake, or an internal error's origin).
const std::set<std::string> kFieldsWithoutFlag = {
    "ControllerExport::gains",       "ControllerExport::sample_time_s", "EvolutionaryOptimizer::resume",
    "DeploymentCase::gains",         "DeploymentCase::scenarios",
    "FopidController::update_parts", "FractionalOperator::step",
    "NloptDetails::of",
    "NloptOptimizer::name",          "NloptOptimizer::population",    "OnlineConvolution::step",
    "OutputFolder::add",             "ParetoArchive::add",
    "OutputFolder::write",           "PlotOptions::png",              "PlotOptions::svg",
    "Problem::evaluate",             "Problem::restore",              "TuningProblem::simulate_draws_all",
    "PlantEvalSession::scenarios",
};

TEST(FlagNames, EveryFieldALibraryMessageNamesIsKnown) {
  const std::regex field(R"(\b[A-Z][A-Za-z]+::[a-z][A-Za-z0-9_]*)");
  std::set<std::string> unknown;
  std::size_t fields = 0;
  for (const auto& path : files_under("src")) {
    for (const std::string& s : string_literals(testing_support::read_file(path.string()))) {
      for (auto f = std::sregex_iterator(s.begin(), s.end(), field); f != std::sregex_iterator(); ++f) {
        ++fields;
        if (flag_of_field(f->str()).empty() && kFieldsWithoutFlag.count(f->str()) == 0) {
          unknown.insert(path.filename().string() + ": " + f->str());
        }
      }
    }
  }
  EXPECT_GT(fields, 20u);
  EXPECT_THAT(unknown, ::testing::IsEmpty()) << "map them in tuner/flag_names.cpp, or list them here";
}

// The library speaks no flag: the few literal flags left in src/ and include/ are these.
TEST(FlagNames, TheLibraryNamesNoFlagButTheseFew) {
  const std::regex flag(R"((^|[^a-z0-9-])--[a-z][a-z-]*)");
  std::multiset<std::string> found;
  for (const char* root : {"src", "include"}) {
    for (const auto& path : files_under(root)) {
      for (const std::string& s : string_literals(testing_support::read_file(path.string()))) {
        if (std::regex_search(s, flag)) found.insert(path.filename().string() + ": " + s);
      }
    }
  }
  // report.cpp tells the user which command draws the missing figures: "fopid_tune plot R --out D",
  // and, in a report without figures, how to add them ("... and give `--figures DIR`").
  // plant_result_file.cpp holds `tune --plant`'s tables and warnings (moved from tuner/ so that the
  // Python module prints what the command prints): they name the flags that change the outcome
  // ("widen --bounds", "--max-sensitivity 1.4 with a stable loop", "--validate 0").
  std::size_t report = 0;
  std::size_t plant_result = 0;
  for (const std::string& s : found) {
    report += s.starts_with("report.cpp: ") ? 1 : 0;
    plant_result += s.starts_with("plant_result_file.cpp: ") ? 1 : 0;
  }
  EXPECT_EQ(report, 2u);
  EXPECT_EQ(plant_result, 10u);
  EXPECT_EQ(found.size(), report + plant_result) << ::testing::PrintToString(found);
}

}  // namespace
}  // namespace fopid::cli
