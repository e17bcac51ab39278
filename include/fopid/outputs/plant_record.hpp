#pragma once
// A plant loop as a file of `fopid_tune simulate --plant` (schema fopid-tune/plant-simulation/1)
// or `tune --plant` (fopid-tune/plant-tune/1) records it: the plant, the tasks on their grids, the
// controller's form, filter and gains, the criterion and the error cap. What `plot`, `export` and
// `report` read back to draw, export or describe the loop exactly as it was run.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/siso_controller.hpp"
#include "fopid/sim/siso_simulate.hpp"

namespace fopid {

struct PlantRecord {
  std::string source;                  // the file, for messages and titles
  std::string schema;                  // which of the two kinds
  std::vector<SisoScenario> scenarios; // in the order run (task_ids)
  SisoOptions options;                 // record_trace false
  SisoController controller;
};

// Whether `j` is an object with one of the two schemas (false for anything else).
bool is_plant_record_json(const nlohmann::json& j);

// The loop of a file's JSON. Throws InputError naming `source` and the field for a file that is
// not one of the two kinds, or whose plant, task, grid, controller or gains break their rules.
PlantRecord plant_record_of_json(const nlohmann::json& j, const std::string& source);

}  // namespace fopid
