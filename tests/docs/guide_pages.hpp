#pragma once
// The pages of the user guide (README.md and docs/), for the tests of the documentation.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace fopid::testing_support {

// Pages of the guide that other branches write (the export command, the deployability verdict):
// linked from the README, the index and --help already, and checked like every page once they
// are there. Until then a link to one is not a broken link.
inline const std::vector<std::string>& pages_written_elsewhere() {
  static const std::vector<std::string> pages = {"docs/export.md", "docs/deploying.md"};
  return pages;
}

// "docs/tuning.md", ...: every Markdown page of docs/, and the pages written elsewhere; sorted.
inline std::vector<std::string> guide_pages() {
  std::vector<std::string> pages = pages_written_elsewhere();
  for (const auto& entry : std::filesystem::directory_iterator(source_path("docs"))) {
    if (entry.path().extension() != ".md") continue;
    const std::string page = "docs/" + entry.path().filename().string();
    if (std::find(pages.begin(), pages.end(), page) == pages.end()) pages.push_back(page);
  }
  std::sort(pages.begin(), pages.end());
  return pages;
}

// README.md and every page of docs/ that is there.
inline std::vector<std::string> documentation_files() {
  std::vector<std::string> files = {"README.md"};
  for (const std::string& page : guide_pages()) {
    if (std::filesystem::exists(source_path(page))) files.push_back(page);
  }
  return files;
}

}  // namespace fopid::testing_support
