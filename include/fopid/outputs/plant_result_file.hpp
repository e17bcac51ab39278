#pragma once
// What `fopid_tune tune --plant` writes and prints once its search is done: the result file
// (schema kPlantTuneSchema, docs/plants.md) and the tables with what the gains cannot do (bounds
// hit, constraints broken, held-out draws, unmet specifications). The CLI (tuner/tune_plant.cpp)
// and the Python module (fopid.tune(plant=...)) both build it here, so their files are the same.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/siso_controller.hpp"
#include "fopid/tuning/frequency_specs.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/plant_pareto_problem.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/run_result.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"

namespace fopid {

// A finished tune --plant: the problem searched, its runs (one per optimiser, the result the
// best_run's) and what was searched beside it. Everything is borrowed; nothing is copied.
struct PlantTuneOutcome {
  const PlantTuningProblem& problem;
  const std::vector<SisoScenario>& scenarios;  // the tasks, nominal plant
  const SisoOptions& options;
  const Bounds& bounds;
  const PlantConstraints& constraints;
  const RunOptions& run;                       // the seed and budget every run had
  int threads;
  const std::vector<RunResult>& results;
  std::size_t best_run;
  const std::optional<PlantParetoProblem>& pareto;                // --objectives
  const std::optional<TrackingEffortObjectives>& objectives;      // with pareto
  const std::optional<FrequencySpecs>& specs;                     // --crossover ...
  const std::optional<PlantValidation>& validation;               // robust: the held-out draws
};

struct PlantResultFile {
  nlohmann::json json;     // the --out file (its "command" the given command line)
  std::string tables;      // the metrics and loop tables, then the warnings (terminal, --markdown)
  std::string plant_line;  // "Plant: <label>\n"
};

// The result file and its tables; `command_line` is recorded as "command".
PlantResultFile plant_result_file(const PlantTuneOutcome& outcome, const std::string& command_line);

// The result's "frequency_specs": {crossover_rad_s, phase_margin_deg, flat_phase, noise_rejection,
// disturbance_rejection, residuals: {log_magnitude, phase_rad, phase_slope_rad, noise_excess_db,
// disturbance_excess_db}, cost}.
nlohmann::json frequency_specs_json(const FrequencySpecs& specs, const FrequencySpecResiduals& residuals);

}  // namespace fopid
