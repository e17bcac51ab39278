#pragma once
// The JSON files of scenarios/ compiled into the library (see CMakeLists.txt): the paper's
// scenarios, the default robot (robot.json) and the default uncertainty set (uncertainty.json).
#include <string_view>
#include <vector>

namespace fopid::detail {

struct BuiltinFile {
  std::string_view name;  // file name without ".json", e.g. "circle", "robot" or "uncertainty"
  std::string_view text;  // the file's contents
};

const std::vector<BuiltinFile>& builtin_files();

// The contents of scenarios/<name>.json. Throws std::logic_error if it was not compiled in.
std::string_view builtin_text(std::string_view name);

}  // namespace fopid::detail
