#include "optimizer_list.hpp"

namespace fopid::cli {

std::vector<std::string> optimizer_list(const std::string& text,
                                        const std::map<std::string, std::vector<std::string>>& aliases) {
  if (const auto alias = aliases.find(text); alias != aliases.end()) return alias->second;
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    names.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}

}  // namespace fopid::cli
