#include "flag_checks.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <system_error>
#include <vector>

#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/utf8.hpp"
#include "fopid/tuning/optimizer.hpp"

namespace fopid::cli {

namespace {

std::string in_quotes(const std::string& text) { return "\"" + text + "\""; }

}  // namespace

std::string range_text(long long min, long long max) {
  return "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
}

std::string threads_rule() { return whole_number_rule(0, kMaxThreads, " (0: all cores)"); }

std::string population_rule() {
  return "must be a whole number, 0 (the optimiser's default) or in " + range_text(kMinPopulation, kMaxPopulation);
}

CLI::Validator whole_number(long long min, long long max, const std::string& rule) {
  return CLI::Validator(
      [min, max, rule](std::string& text) -> std::string {
        const char* first = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
        const char* last = text.data() + text.size();
        long long value = 0;
        const auto result = std::from_chars(first, last, value);
        if (first == last || result.ptr != last ||
            (result.ec != std::errc() && result.ec != std::errc::result_out_of_range)) {
          return in_quotes(text) + ": must be a whole number";
        }
        if (result.ec == std::errc::result_out_of_range || value < min || value > max) {
          return in_quotes(text) + ": " + rule;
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
  return escape_invalid_utf8(out);
}

void refuse_non_utf8_values(const CLI::App& app) {
  std::vector<const CLI::App*> commands = {&app};
  for (const CLI::App* sub : app.get_subcommands()) commands.push_back(sub);
  for (const CLI::App* command : commands) {
    for (const CLI::Option* option : command->get_options()) {
      for (const std::string& value : option->results()) {
        if (is_valid_utf8(value)) continue;
        throw InputError(option->get_name() + " = \"" + one_line(value) +
                         "\": must be UTF-8 text (the bytes shown as \\xHH are not; result files record paths "
                         "and the command as JSON text, which is UTF-8)");
      }
    }
  }
}

namespace {

// The optimal string alignment distance: insertions, deletions, substitutions and swaps of two
// neighbours ("--budgte" is 1 from "--budget").
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

std::vector<std::string> long_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  }
  return names;
}

// The hint for one unexpected word, or "".
std::string hint_for(const CLI::App& program, const CLI::App& command, std::string word) {
  if (word.rfind("--", 0) != 0 || word.size() < 3) return "";
  word = word.substr(0, word.find('='));
  const std::vector<std::string> own = long_names(command);
  if (std::find(own.begin(), own.end(), word) != own.end()) return "";
  std::vector<std::string> others;
  for (const CLI::App* sub : program.get_subcommands({})) {
    if (sub == &command) continue;
    const std::vector<std::string> names = long_names(*sub);
    if (std::find(names.begin(), names.end(), word) != names.end()) others.push_back(sub->get_name());
  }
  if (!others.empty()) {
    std::string list;
    for (std::size_t i = 0; i < others.size(); ++i) {
      list += (i == 0 ? "" : i + 1 == others.size() ? " and " : ", ") + others[i];
    }
    return word + ": a flag of " + list + ", not of " + command.get_name();
  }
  // Close enough to be a slip of the fingers: at most 2 edits, and fewer than a third of the word.
  std::string best;
  std::size_t best_distance = 3;
  for (const std::string& name : own) {
    const std::size_t distance = edit_distance(word, name);
    if (distance < best_distance && 3 * distance < word.size()) {
      best = name;
      best_distance = distance;
    }
  }
  return best.empty() ? "" : word + ": did you mean " + best + "?";
}

}  // namespace

std::string unexpected_words_message(const CLI::App& app, const std::string& message) {
  const std::vector<CLI::App*> parsed = app.get_subcommands();
  if (parsed.empty()) return message;
  const CLI::App& command = *parsed.front();
  std::string hints;
  for (const std::string& word : app.remaining(/*recurse=*/true)) {
    const std::string hint = hint_for(app, command, word);
    if (!hint.empty()) hints += (hints.empty() ? "" : "; ") + hint;
  }
  return hints.empty() ? message : message + " (" + hints + ")";
}

}  // namespace fopid::cli
