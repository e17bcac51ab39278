#pragma once
// The library names what it checks in its own words, "RunOptions::budget = 0: must be >= 1";
// the user typed a flag. This is the one place that maps the library's field names to the
// flags that set them, so that every message on stderr names the flag: "--budget = 0: must be
// >= 1". Texts the program itself passes to the library (the `where` of parse_gains,
// Bounds::apply_overrides, resolve_scenarios, ...) are flag names already.
#include <string>
#include <string_view>

namespace fopid::cli {

// The flag of a library field (e.g. "RunOptions::budget" -> "--budget"); "" for a field no flag
// sets.
std::string_view flag_of_field(std::string_view field);

// `message` with every library field name replaced by its flag; a name only counts as a whole
// word (not inside a longer name), and text in double quotes (a value the user typed) is left
// as it is.
std::string in_flag_names(const std::string& message);

}  // namespace fopid::cli
