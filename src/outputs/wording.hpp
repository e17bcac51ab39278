#pragma once
// Wording shared by the outputs (internal): numbers as the tables and the figures print them,
// counts, names.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fopid {

// One double through a printf pattern ("%.6g", "%.4f", ...).
std::string format_number(const char* pattern, double value);
// Six significant digits: the cells of Table 1 and of the report's tables.
std::string six_digits(double value);
// A number for a legend or a title: four significant digits, and 0 for |value| < 1e-6. A
// parameter that small does nothing here (an order a of 4.85e-16, left by the search on its
// lower bound 0, weighs the integral by T0^a = 1 − 1e-15), and "4.85e-16" reads as noise.
std::string legend_number(double value);
// "1 scenario", "5 scenarios", "0 evaluations".
std::string count_of(std::size_t count, std::string_view noun);
// "IAE" from "iae".
std::string upper(std::string_view text);
// "a", "a and b", "a, b and c".
std::string list_text(const std::vector<std::string>& items);

}  // namespace fopid
