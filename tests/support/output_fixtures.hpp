#pragma once
// What the outputs tests start from: the committed result files, one of them as an interrupted
// job would have left it, and the names in a folder.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace fopid::testing_support {

// results/<name>.json of the source tree ("table1", "table1_tau_max_0.5").
inline nlohmann::json committed_result(const std::string& name) {
  return nlohmann::json::parse(read_file(source_path("results/" + name + ".json")));
}

// The committed `--optimizer all` result as if Ctrl-C had stopped crs2 after 1421 of its 4000
// evaluations: its history cut there, isres and esch never run.
inline nlohmann::json interrupted_table1() {
  nlohmann::json j = committed_result("table1");
  nlohmann::json& crs2 = j["runs"][1];
  crs2["stop_reason"] = "interrupted";
  crs2["evaluations"] = 1421;
  nlohmann::json history = nlohmann::json::array();
  for (const nlohmann::json& h : crs2["history"]) {
    if (h["evaluation"].get<int>() <= 1421) history.push_back(h);
  }
  crs2["history"] = history;
  j["runs"].erase(3);
  j["runs"].erase(2);
  return j;
}

// The names directly in `dir`, hidden ones included, sorted.
inline std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace fopid::testing_support
