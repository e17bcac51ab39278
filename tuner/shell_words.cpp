#include "shell_words.hpp"

#include <cstdio>
#include <string_view>

#include "fopid/support/utf8.hpp"

namespace fopid::cli {

namespace {

bool plain(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
}

bool control(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return byte < 0x20 || byte == 0x7f;
}

// $'...': backslash escapes for the quote, the backslash, every control character and every byte
// that is not UTF-8 (\xHH, which bash turns back into the byte).
std::string ansi_c_quote(const std::string& word) {
  std::string out = "$'";
  for (const char c : word) {
    if (c == '\'' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (control(c)) {
      char escaped[8];  // \xHH reads at most two hex digits, so what follows cannot join it
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
      out += escaped;
    } else {
      out += c;
    }
  }
  out = escape_invalid_utf8(out);  // after the backslashes were doubled, so its \xHH are escapes
  out += '\'';
  return out;
}

}  // namespace

std::string shell_quote(const std::string& word) {
  bool is_plain = !word.empty();
  bool has_control = false;
  for (const char c : word) {
    is_plain = is_plain && plain(c);
    has_control = has_control || control(c);
  }
  if (is_plain) return word;
  if (has_control || !is_valid_utf8(word)) return ansi_c_quote(word);
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

std::string shell_command(const std::string& program, const std::vector<std::string>& arguments) {
  std::string line = shell_quote(program);
  for (const std::string& a : arguments) line.append(" ").append(shell_quote(a));
  return line;
}

}  // namespace fopid::cli
