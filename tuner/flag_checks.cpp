#include "flag_checks.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace fopid::cli {

namespace {

std::string in_quotes(const std::string& text) { return "\"" + text + "\""; }

}  // namespace

CLI::Validator whole_number(long long min, long long max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        const char* first = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
        const char* last = text.data() + text.size();
        long long value = 0;
        const auto result = std::from_chars(first, last, value);
        if (first == last || result.ptr != last ||
            (result.ec != std::errc() && result.ec != std::errc::result_out_of_range)) {
          return in_quotes(text) + ": must be a whole number";
        }
        if (result.ec == std::errc::result_out_of_range || value < min || value > max) {
          return in_quotes(text) + ": must be a whole number in " + range;
        }
        return "";
      },
      "");
}

CLI::Validator unsigned_whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const char* first = text.data();
        const char* last = text.data() + text.size();
        std::uint64_t value = 0;
        const auto result = std::from_chars(first, last, value);
        if (first == last || text[0] == '-' || result.ptr != last || result.ec != std::errc()) {
          return in_quotes(text) + ": must be a whole number in [0, " +
                 std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]";
        }
        return "";
      },
      "");
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const char* first = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
        const char* last = text.data() + text.size();
        double value = 0.0;
        const auto result = std::from_chars(first, last, value);
        if (first == last || result.ptr != last ||
            (result.ec != std::errc() && result.ec != std::errc::result_out_of_range)) {
          return in_quotes(text) + ": must be a finite number";
        }
        // Out of range is an overflow (refused) or an underflow to a tiny number or zero.
        if (result.ec == std::errc::result_out_of_range) value = std::strtod(first, nullptr);
        if (!std::isfinite(value)) return in_quotes(text) + ": must be a finite number";
        return "";
      },
      "");
}

CLI::Validator not_empty() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? std::string("\"\": must not be empty") : std::string();
      },
      "");
}

std::string flag_error_message(const std::string& message) {
  // Every option that takes a value is checked above, so only a flag given a value ends here.
  const std::string conversion = "Could not convert: ";
  const auto equals = message.find(" = ");
  if (message.rfind(conversion, 0) == 0 && equals != std::string::npos) {
    return message.substr(conversion.size(), equals - conversion.size()) + " = \"" +
           message.substr(equals + 3) + "\": a flag is true or false (or given alone)";
  }
  const auto separator = message.find(": \"");
  if (separator == std::string::npos || message.rfind("--", 0) != 0 ||
      message.find(' ') < separator) {
    return message;
  }
  return message.substr(0, separator) + " = " + message.substr(separator + 2);
}

std::string one_line(const std::string& message) {
  std::string text = message;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace fopid::cli
