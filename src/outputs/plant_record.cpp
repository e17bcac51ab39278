#include "fopid/outputs/plant_record.hpp"

#include "fopid/model/siso_plant.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "support/json_reader.hpp"

namespace fopid {

bool is_plant_record_json(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("schema")) return false;
  const nlohmann::json& schema = j["schema"];
  return schema == kSisoSimulationSchema || schema == kPlantTuneSchema;
}

PlantRecord plant_record_of_json(const nlohmann::json& j, const std::string& source) {
  const ObjectReader top(j, source, "");
  PlantRecord record;
  record.source = source;
  record.schema = top.string("schema");
  if (record.schema != kSisoSimulationSchema && record.schema != kPlantTuneSchema) {
    top.fail("schema", " = \"" + record.schema + "\": not a plant file (expected \"" + kSisoSimulationSchema +
                           "\" or \"" + kPlantTuneSchema + "\")");
  }
  const SisoPlant plant = siso_plant_from_json(top.field("plant"), source + ": plant");
  const ObjectReader controller = top.object("controller");
  record.options.controller.form = siso_controller_form_from_string(controller.string("form"), controller.where("form"));
  record.options.controller.derivative_filter_s = controller.optional_number("derivative_filter_s", NumberRule::positive());
  record.options.controller.validate(top.where("controller"));
  record.options.criterion = criterion_from_string(top.string("criterion"), top.where("criterion"));
  record.options.error_cap = top.number("error_cap", NumberRule::positive());
  record.options.validate();
  const ObjectReader gains = top.object("gains");
  record.controller.spec = record.options.controller;
  const auto& names = siso_parameter_names(record.options.controller.form);
  for (std::size_t i = 0; i < names.size(); ++i) record.controller.gains[i] = gains.number(std::string(names[i]), NumberRule::any());
  record.controller.validate(top.where("gains"));
  const nlohmann::json& ids = top.field("task_ids");
  if (!ids.is_array() || ids.empty()) top.fail("task_ids", ": must be a non-empty array of task names");
  const ObjectReader tasks = top.object("tasks");
  for (const nlohmann::json& id : ids) {
    if (!id.is_string()) top.fail("task_ids", ": must be a non-empty array of task names");
    const std::string name = id.get<std::string>();
    const ObjectReader task = tasks.object(name);
    SisoScenario scenario;
    scenario.plant = plant;
    scenario.task = siso_task_from_string(name, top.where("task_ids"));
    scenario.timing.sample_time_s = task.number("sample_time_s", NumberRule::positive());
    scenario.timing.steps = static_cast<std::size_t>(task.integer("steps", 1, static_cast<long long>(kMaxSisoSteps)));
    scenario.validate(tasks.where(name));
    record.scenarios.push_back(std::move(scenario));
  }
  return record;
}

}  // namespace fopid
