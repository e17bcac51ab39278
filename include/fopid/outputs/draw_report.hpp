#pragma once
// What `fopid_tune simulate --uncertainty U --draws N` writes: every draw's cost as CSV, and the
// summary (docs/model.md §7's risk measures, sim/risk.hpp) as JSON and as a Markdown table.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/control/siso_controller.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/tuning/plant_robust.hpp"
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

inline constexpr const char* kPlantDrawsSchema = "fopid-tune/plant-draws/1";

// `simulate --plant --uncertainty U --draws N` (draws.csv is draw_costs_csv's): {"schema",
//  "plant" (the nominal plant), "controller": {"form", "derivative_filter_s"}, "gains" (the form's
//  names), "criterion", "error_cap", "task_ids", "uncertainty" {name: r}, "horizon_s",
//  "sample_time_s" (the draws' grid: null for the default), "seed", "stream": "validation",
//  "draws", "mean", "p50", "p90", "cvar90", "worst", "worst_draw", "diverged_fraction"}, and
//  "interrupted", "requested_draws" as above. `scored.gains` is unused (the controller's are).
nlohmann::json plant_draw_summary_json(const GainSetValidation& scored, const SisoController& controller,
                                       SisoOptions options, const std::vector<SisoScenario>& scenarios,
                                       const PlantRobustSettings& settings, std::size_t requested);
// The held-out judgement of plant gains (plant_robust.hpp) in the robot's record, for the CSV,
// the table and the JSON above (its gains left at zero).
GainSetValidation gain_set_validation_of(const PlantValidation& validation, const std::string& label);

// One Markdown table of the summary.
std::string draw_summary_table(const GainSetValidation& scored);

}  // namespace fopid
