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

// A whole number in [min, max] (the range of the option's type), written in decimal digits
// with an optional sign.
CLI::Validator whole_number(long long min, long long max);

template <typename Integer>
CLI::Validator whole_number_of() {
  return whole_number(static_cast<long long>(std::numeric_limits<Integer>::min()),
                      static_cast<long long>(std::numeric_limits<Integer>::max()));
}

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
// (e.g. --scenario $'a\nb') is shown escaped ("\n", "\x01"), and a trailing newline dropped.
std::string one_line(const std::string& message);

}  // namespace fopid::cli
