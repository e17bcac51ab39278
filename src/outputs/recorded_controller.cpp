#include "fopid/outputs/recorded_controller.hpp"

#include <filesystem>

#include "fopid/control/export.hpp"
#include "fopid/outputs/result_export.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// What an export before the controller spec recorded: the law and the criterion in "tuned".
ControllerSpec spec_of_older_export(const nlohmann::json& tuned, const std::string& source) {
  const ObjectReader reader(tuned, source, "tuned");
  ControllerSpec spec;
  if (const auto criterion = reader.optional_string("criterion")) {
    spec.options.criterion = criterion_from_string(*criterion, reader.where("criterion"));
  }
  if (reader.has("controller")) {
    spec.options.controller = ControllerSettings::from_json(reader.field("controller"), reader.where("controller"));
  }
  return spec;  // the other fields of "tuned" document where the gains come from
}

}  // namespace

RecordedController read_recorded_controller(const std::string& text, const std::string& where,
                                            std::span<const NamedGains> named) {
  RecordedController recorded;
  recorded.tuned = nullptr;
  if (!names_a_gains_file(text, named)) {
    recorded.gains = parse_gains(text, where, named);  // a name or a list: the gains alone
    return recorded;
  }
  // Read once: the file may be a pipe (--gains <(cat r.json)).
  const std::string path = trim(text);
  const nlohmann::json j = read_json_file(path);
  recorded.gains = gains_in_json(j, path);  // every form, and every check of the gains
  recorded.source = path;
  if (!j.is_object()) return recorded;
  if (j.contains("table1")) {
    RecordedController of_result = recorded_controller_of(result_file_from_json(j, path));
    of_result.gains = recorded.gains;
    return of_result;
  }
  if (j.contains("total_cost")) {
    const SimulationRecord record = simulation_record_from_json(j, path);
    recorded.spec = controller_spec_of(record.scenarios, record.options);
    recorded.scenarios = record.scenarios;
  } else if (j.contains("controller_spec")) {
    recorded.spec = ControllerSpec::from_json(j.at("controller_spec"), path, "controller_spec");
    if (j.contains("tuned")) recorded.tuned = j.at("tuned");
  } else if (j.contains("tuned")) {
    recorded.spec = spec_of_older_export(j.at("tuned"), path);
    recorded.tuned = j.at("tuned");
  }
  return recorded;
}

RecordedController recorded_controller_of(const ResultFile& result) {
  RecordedController recorded;
  recorded.gains = result.optimal;
  recorded.source = result.source;
  recorded.spec = result_spec(result);
  recorded.scenarios = result.scenarios;
  recorded.tuned = tuned_json(result);
  recorded.bounds = result.bounds;
  return recorded;
}

std::optional<Bounds> tuned_box(const std::string& gains_text, const RecordedController& recorded) {
  if (gains_text == "paper") return paper_bounds();  // the paper's Table 1 was tuned in its box
  return recorded.bounds;
}

}  // namespace fopid
