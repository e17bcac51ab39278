#pragma once
// The Markdown of `fopid_tune analyze` (and of the report's stability table): the loop margins
// of the idealised channel, continuous and discrete, and the long-horizon probes.
#include <string>

#include "fopid/analysis/stability.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

// The schema of `fopid_tune analyze --out` files.
inline constexpr const char* kAnalysisSchema = "fopid-tune/analysis/1";

// A heading-less section: the gains and controller, a margins table (one row per domain) and a
// probes table (one row per scenario), with what the columns mean.
std::string stability_markdown(const StabilityAnalysis& analysis, const SimOptions& options);

// One row of a comparison table: "| label | discrete PM | Ms | line σ | predicted | stable |".
std::string stability_summary_header();
std::string stability_summary_row(const std::string& label, const StabilityAnalysis& analysis);

}  // namespace fopid
