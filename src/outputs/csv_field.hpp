#pragma once
// One field of a CSV line as RFC 4180 has it (internal to outputs/): as it is, unless it holds a
// comma, a double quote or a line break; then in double quotes, with each double quote doubled.
#include <string>

namespace fopid {

inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace fopid
