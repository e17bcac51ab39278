#pragma once
// What `fopid_tune simulate --plant` writes and prints: one CSV trace per task, metrics.json and
// a table of the runs' metrics.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/analysis/plant_loop.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/sim/siso_simulate.hpp"

namespace fopid {

inline constexpr const char* kSisoSimulationSchema = "fopid-tune/plant-simulation/1";

// One task as run: its id ("setpoint", "load"), the scenario and the result.
struct SisoRun {
  std::string id;
  SisoScenario scenario;
  SisoResult result;
};

// "fluid_tank: 66.16*exp(-1.93*s)/(12.72*s^0.5+1)", with ", u in [-1, 1]" for limits: the
// plant as the terminal and the figures name it.
std::string siso_plant_label(const SisoPlant& plant);

// "Kp=1.14,Ki=0.454,Kd=0,a=1,b=1" (ten significant digits): what --gains takes back.
std::string siso_gains_text(const SisoController& controller);

// {name: value} in the form's names.
nlohmann::json siso_gains_json(const SisoController& controller);

// Header t,r,y,e,u,d and one row per sample (17 significant digits).
std::string siso_trace_csv(const std::vector<SisoTraceRow>& trace);

// {"schema", "plant" (siso_plant_to_json), "controller": {"form", "derivative_filter_s"},
//  "gains": {name: value} (the form's names), "criterion", "error_cap", "task_ids" (in the order
//  run), "tasks": {id: {"horizon_s", "sample_time_s", "steps", "delay_steps", metrics…}},
//  "total_cost"}: total_cost is the sum of the runs' costs (the criterion).
nlohmann::json siso_metrics_file_json(const SisoController& controller, const SisoOptions& options,
                                      const std::vector<SisoRun>& runs);

// The runs' metrics as a terminal table, the criterion named, the total last; a diverged run and a
// run that did not settle within its horizon are said so under the table.
std::string siso_metrics_table(const SisoController& controller, const SisoOptions& options,
                               const std::vector<SisoRun>& runs);

inline constexpr const char* kPlantTuneSchema = "fopid-tune/plant-tune/1";
inline constexpr const char* kPlantAnalysisSchema = "fopid-tune/plant-analysis/1";

// `analyze --plant`'s terminal table: both domains' crossover, phase margin, upper gain margin,
// Ms, Mt, max |C S|, phase slope and stability; a loop that is not stable, or whose stability is
// not decided, said so under it.
std::string plant_loop_table(const SisoController& controller, const PlantLoopAnalysis& analysis);

}  // namespace fopid
