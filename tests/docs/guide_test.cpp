// The user guide holds together (issue 21, item 8): a README a newcomer reads through (at most 250
// lines) that links every page of docs/, an index that does too, and no link in README.md or
// docs/ to a file or a section that is not there.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "docs/guide_pages.hpp"

namespace fopid {
namespace {

namespace fs = std::filesystem;
using testing_support::documentation_files;
using testing_support::guide_pages;
using testing_support::read_file;
using testing_support::source_path;

// The text outside fenced code blocks, where a "[x](y)" is Markdown and not code.
std::string prose_of(const std::string& text) {
  std::string out;
  bool fenced = false;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (!fenced) out += line + "\n";
  }
  return out;
}

// The targets of the inline links of a page ("docs/tuning.md#checkpoints", "#bad-input", ...).
std::vector<std::string> link_targets(const std::string& text) {
  std::vector<std::string> out;
  static const std::regex link(R"(\]\(([^)\s]+)\))");
  const std::string prose = prose_of(text);
  for (auto m = std::sregex_iterator(prose.begin(), prose.end(), link); m != std::sregex_iterator(); ++m) {
    out.push_back((*m)[1]);
  }
  return out;
}

// GitHub's anchor of a heading: lower case, spaces as '-', every character dropped that is not a
// letter, a digit, '-', '_' or a space (non-ASCII letters, such as Greek ones, are kept).
std::string slug(const std::string& heading) {
  std::string out;
  for (std::size_t i = 0; i < heading.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(heading[i]);
    if (c < 0x80) {
      if (std::isalnum(c) != 0 || c == '-' || c == '_') out += static_cast<char>(std::tolower(c));
      if (c == ' ') out += '-';
      continue;
    }
    // A multi-byte character: kept if it is a Greek or Latin letter, dropped if punctuation or a
    // symbol (en dash, middle dot, ×, ...).
    std::size_t length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
    const std::string character = heading.substr(i, length);
    const bool letter = (c == 0xC3 && character != "\xC3\x97" && character != "\xC3\xB7") || c == 0xCE || c == 0xCF;
    if (letter) out += character;
    i += length - 1;
  }
  return out;
}

// The anchors of a page: its headings' slugs (a repeated one numbered -1, -2, ... as GitHub does)
// and the ids of its <a id="..."> elements.
std::set<std::string> anchors_of(const std::string& text) {
  std::set<std::string> out;
  std::map<std::string, int> seen;
  const std::string prose = prose_of(text);
  std::istringstream lines(prose);
  static const std::regex id(R"re(<a id="([^"]+)">)re");
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind('#', 0) == 0) {
      const std::size_t start = line.find_first_not_of('#');
      std::string s = slug(line.substr(line.find_first_not_of(' ', start)));
      const int n = seen[s]++;
      out.insert(n == 0 ? s : s + "-" + std::to_string(n));
    }
    for (auto m = std::sregex_iterator(line.begin(), line.end(), id); m != std::sregex_iterator(); ++m) out.insert((*m)[1]);
  }
  return out;
}

TEST(Guide, TheSlugsAreGitHubs) {
  EXPECT_EQ(slug("The tracking–effort Pareto front (`--objectives`)"), "the-trackingeffort-pareto-front---objectives");
  EXPECT_EQ(slug("9. A second controller structure: the offset point"), "9-a-second-controller-structure-the-offset-point");
  EXPECT_EQ(slug("E8 — the computed torque leaves a term"), "e8--the-computed-torque-leaves-a-term");
  EXPECT_EQ(slug("τmax and σ"), "τmax-and-σ");
}

TEST(Guide, EveryLinkOfTheReadmeAndTheGuideLeadsToAFileAndASectionThatAreThere) {
  const std::vector<std::string>& elsewhere = testing_support::pages_written_elsewhere();
  for (const std::string& page : documentation_files()) {
    const std::string text = read_file(source_path(page));
    for (const std::string& target : link_targets(text)) {
      if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 || target.rfind("mailto:", 0) == 0) continue;
      const std::size_t hash = target.find('#');
      const std::string file = target.substr(0, hash);
      const std::string anchor = hash == std::string::npos ? "" : target.substr(hash + 1);
      const fs::path resolved =
          file.empty() ? fs::path(source_path(page)) : (fs::path(source_path(page)).parent_path() / file).lexically_normal();
      const std::string relative = fs::path(resolved).lexically_relative(source_path("")).generic_string();
      if (!fs::exists(resolved)) {
        const bool pending = std::find(elsewhere.begin(), elsewhere.end(), relative) != elsewhere.end();
        EXPECT_TRUE(pending) << page << ": link to " << target << ": " << relative << " is not there";
        continue;
      }
      if (!anchor.empty() && resolved.extension() == ".md") {
        EXPECT_TRUE(anchors_of(read_file(resolved.string())).contains(anchor))
            << page << ": link to " << target << ": no section #" << anchor << " in " << relative;
      }
    }
  }
}

// The pages a page links to, as paths from the repository's root.
std::set<std::string> pages_linked_from(const std::string& page) {
  std::set<std::string> out;
  for (const std::string& target : link_targets(read_file(source_path(page)))) {
    const std::string file = target.substr(0, target.find('#'));
    if (file.empty() || file.find("://") != std::string::npos) continue;
    out.insert((fs::path(page).parent_path() / file).lexically_normal().generic_string());
  }
  return out;
}

TEST(Guide, TheReadmeIsShortAndLinksEveryPageAsTheIndexDoes) {
  const std::string readme = read_file(source_path("README.md"));
  EXPECT_LE(std::count(readme.begin(), readme.end(), '\n'), 250);
  // The two quick-start commands, as they are.
  EXPECT_THAT(readme, ::testing::HasSubstr("scripts/main.sh"));
  EXPECT_THAT(readme, ::testing::HasSubstr("scripts/test.sh"));
  const std::set<std::string> from_readme = pages_linked_from("README.md");
  const std::set<std::string> from_index = pages_linked_from("docs/README.md");
  for (const std::string& page : guide_pages()) {
    EXPECT_TRUE(from_readme.contains(page)) << "README.md does not link " << page;
    if (page != "docs/README.md") {
      EXPECT_TRUE(from_index.contains(page)) << "docs/README.md does not link " << page;
    }
  }
}

}  // namespace
}  // namespace fopid
