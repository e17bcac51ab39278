#pragma once
// The robust section of `fopid_tune report` (internal to src/outputs/): for a robust result,
// what it was tuned on and the held-out comparison of every gain set it validated; that
// comparison is also what `tune` prints after Table 1.
#include <functional>
#include <string>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// The held-out validation of a robust result, as `tune` prints it after Table 1 and writes it to
// --markdown: the draws, a table of every gain set's held-out mean, p50, p90, CVaR90, worst and
// diverged share, and the robust optimum's CVaR90 against each other set's; for a robust result
// that was not validated, a line saying so. "" for a result that is not robust.
std::string heldout_validation_markdown(const ResultFile& result);

// "" for a result that is not robust. `image(name, alt)` gives the Markdown of a figure of the
// result's figure folder (and throws if it is missing); empty: a report without figures.
std::string robust_report_section(const ResultFile& result,
                                  const std::function<std::string(const std::string&, const std::string&)>& image);

}  // namespace fopid
