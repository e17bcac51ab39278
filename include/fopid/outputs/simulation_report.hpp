#pragma once
// What `fopid_tune simulate` writes: one CSV trace per scenario, metrics.json, and a table; and
// metrics.json read back, for `plot` and `--gains`.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

struct ScenarioRun {
  std::string id;
  SimResult result;
};

// Header t,x_d,y_d,theta_d,x,y,theta,e_x,e_y,e_theta,v,omega,tau_R,tau_L and one row per sample.
std::string trace_csv(const std::vector<TraceRow>& trace);

// /2 names the channels of every metric ({"x": .., "y": .., "theta": ..}, metrics_to_json) and
// gives their units ("metric_units"); /1 wrote [x, y, theta] arrays. Both are read.
inline constexpr const char* kSimulationSchema = "fopid-tune/simulation/2";
inline constexpr const char* kSimulationSchemaV1 = "fopid-tune/simulation/1";

// {"schema", "gains", "settings", "scenario_ids" (in the order run), "scenarios": {id: metrics},
// "metric_units",
// "total_cost"}; `settings` is SimOptions::to_json() with "scenario_definitions" (every scenario
// as run, by id) and may hold other keys ("scenario_selector"). `simulate` adds the gains'
// "deployability" (tuning/deployability.hpp), which the reader below accepts and leaves.
nlohmann::json simulation_metrics_json(const Gains& gains, const nlohmann::json& settings,
                                       const std::vector<ScenarioRun>& runs);

// What a metrics file says was simulated.
struct SimulationRecord {
  Gains gains;
  std::vector<Scenario> scenarios;  // in the order run
  SimOptions options;               // record_trace false
};
// Throws InputError naming `source` and the field (wrong schema, missing or bad field).
SimulationRecord simulation_record_from_json(const nlohmann::json& j, const std::string& source);

// A Markdown table: one row per scenario with the criterion per channel, the cost, the largest
// errors and the divergence flag, then the total.
std::string metrics_table(const std::vector<ScenarioRun>& runs, Criterion criterion);

}  // namespace fopid
