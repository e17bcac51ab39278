#pragma once
// What `fopid_tune simulate --uncertainty U --draws N` writes: every draw's cost as CSV, and the
// summary (docs/model.md §7's risk measures, sim/risk.hpp) as JSON and as a Markdown table.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/model/uncertainty.hpp"
#include "fopid/tuning/validation.hpp"

namespace fopid {

inline constexpr const char* kDrawsSchema = "fopid-tune/draws/1";

// Header "draw,cost,diverged", one row per draw (index in the validation stream, cost summed over
// the scenarios with 17 significant digits, 0 or 1).
std::string draw_costs_csv(const GainSetValidation& scored);

// {"schema", "gains", "uncertainty" (the set as run), "seed", "stream": "validation", "draws",
//  "mean", "p50", "p90", "cvar90", "worst", "worst_draw", "diverged_fraction", "settings"};
// "draws" is the number scored. When fewer than `requested` were (an interrupted run), also
// "interrupted": true and "requested_draws".
nlohmann::json draw_summary_json(const GainSetValidation& scored, const UncertaintySet& set,
                                 std::uint64_t seed, const nlohmann::json& settings, std::size_t requested);

// One Markdown table of the summary.
std::string draw_summary_table(const GainSetValidation& scored);

}  // namespace fopid
