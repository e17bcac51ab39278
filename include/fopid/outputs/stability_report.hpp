#pragma once
// The Markdown of `fopid_tune analyze` (and of the report's stability table): the loop margins
// of the idealised channel, continuous and discrete, and the long-horizon probes.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/analysis/stability.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

// The schema of `fopid_tune analyze --out` files.
inline constexpr const char* kAnalysisSchema = "fopid-tune/analysis/1";

// A heading-less section: the gains and controller, a margins table (one row per domain) and a
// probes table (one row per scenario), with what the columns mean.
std::string stability_markdown(const StabilityAnalysis& analysis, const SimOptions& options);

// The report's section on stability (results/README.md): one row per analysis file of
// `fopid_tune analyze` (`analyses[i]` read from `paths[i]`), and what the paper's controller
// cannot do, stated only when the numbers say so (a line probe of the paper's structure
// unstable at m d v / I within 10 %). Throws InputError naming the file for a file that is not
// an analysis (schema kAnalysisSchema) or misses a field the table needs.
std::string stability_section(const std::vector<std::string>& paths, const std::vector<nlohmann::json>& analyses);

}  // namespace fopid
