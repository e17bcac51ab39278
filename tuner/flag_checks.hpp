#pragma once
// Checks of flag values as typed, run by CLI11 before it converts them: CLI11 alone would read
// "--seed -1" as 2^64 - 1 and "--seed 99999999999999999999" as 2^64 - 1 too, and say only
// "Could not convert" for "--budget 1e3". Each message is "\"VALUE\": RULE"; CLI11 puts the
// flag's name in front ("--seed: ...") and main() prints it as "--seed = \"-1\": RULE".
// Whether a value makes sense (a budget >= 1, ...) is the library's check, after conversion.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <string>

namespace fopid::cli {

// "[min, max]", the range of a whole-number flag as its messages say it.
std::string range_text(long long min, long long max);

// A whole number in [min, max] (the range of the option's type), written in decimal digits
// with an optional sign. A number beyond the type is refused with `rule`, the flag's own rule
// (e.g. "must be a whole number in [1, 10000000]" for --budget: the library checks a value
// within the type and says the same, while the type's range would mean nothing to the user).
CLI::Validator whole_number(long long min, long long max, const std::string& rule);

// The same for the option's type `Integer`; `rule` defaults to its range.
template <typename Integer>
CLI::Validator whole_number_of(const std::string& rule = "") {
  const auto min = static_cast<long long>(std::numeric_limits<Integer>::min());
  const auto max = static_cast<long long>(std::numeric_limits<Integer>::max());
  return whole_number(min, max, rule.empty() ? "must be a whole number in " + range_text(min, max) : rule);
}

// The rule "must be a whole number in [min, max]" of a flag whose range is narrower than its
// type's, for whole_number_of.
inline std::string whole_number_rule(long long min, long long max, const std::string& note = "") {
  return "must be a whole number in " + range_text(min, max) + note;
}
// --threads' rule (resolve_thread_count's) and --population's (RunOptions::validate's).
std::string threads_rule();
std::string population_rule();

// A whole number in [0, 2^64 - 1], digits only.
CLI::Validator unsigned_whole_number();

// A finite decimal number ("1e999", "nan" and "inf" are refused).
CLI::Validator finite_number();

// Any text but the empty one: for flags whose empty value would otherwise mean "not given".
CLI::Validator not_empty();

// CLI11's message for a refused value, "--seed: \"-1\": RULE", as "--seed = \"-1\": RULE", and
// for a flag given a value, "Could not convert: --quiet = maybe", with the rule; every other
// message as it is.
std::string flag_error_message(const std::string& message);

// The message on one line: a value typed with a newline or another control character in it
// (e.g. --scenario $'a\nb') is shown escaped ("\n", "\x01"), as is every byte that is not
// UTF-8 ("\xff"), and a trailing newline dropped.
std::string one_line(const std::string& message);

// Throws InputError for the first value given to a flag of the parsed command (`app`'s
// subcommand) that is not UTF-8 text, naming the flag and showing the value escaped:
//   --out = "r\xff.json": must be UTF-8 text (...)
// Result files record paths and the command line as JSON text, which is UTF-8; such a value is
// refused before any work rather than written and recorded some other way.
void refuse_non_utf8_values(const CLI::App& app);

// CLI11's message for words it did not expect, with a hint for each flag among them: the
// command's flag it is closest to ("--budgte": did you mean --budget?), or the commands that
// have it ("--gains": a flag of simulate, plot and analyze, not of tune). `app` is the program,
// after the failed parse.
std::string unexpected_words_message(const CLI::App& app, const std::string& message);

}  // namespace fopid::cli
