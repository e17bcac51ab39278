#pragma once
// The robust section of `fopid_tune report` (internal to src/outputs/): for a robust result,
// what it was tuned on and the held-out comparison of every gain set it validated.
#include <functional>
#include <string>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// "" for a result that is not robust. `image(name, alt)` gives the Markdown of a figure of the
// result's figure folder (and throws if it is missing).
std::string robust_report_section(const ResultFile& result,
                                  const std::function<std::string(const std::string&, const std::string&)>& image);

}  // namespace fopid
