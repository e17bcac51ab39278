#pragma once
// The multi-objective section of `fopid_tune report` (internal to src/outputs/): for a result with
// a Pareto front, what the front is, a handful of its points with the knee, where the paper's
// gains and the --reference-gains sets lie against it, and the figure.
#include <functional>
#include <string>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// Who searched the front, in words: "nsga2", or "nsga2, started from the best tracking of ea"
// when single-objective runs came first (their candidates are on the front too).
std::string front_search_text(const ResultFile& result);

// "" for a result that is not multi-objective. `image(name, alt)` gives the Markdown of a figure
// of the result's figure folder (and throws if it is missing); empty: a report without figures.
std::string pareto_report_section(const ResultFile& result,
                                  const std::function<std::string(const std::string&, const std::string&)>& image);

}  // namespace fopid
