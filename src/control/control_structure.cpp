#include "fopid/control/control_structure.hpp"

#include "fopid/support/errors.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

std::string_view to_string(ControlStructure structure) {
  switch (structure) {
    case ControlStructure::paper: return "paper";
    case ControlStructure::offset_point: return "offset_point";
  }
  return "unknown";
}

const std::vector<std::string>& control_structure_names() {
  static const std::vector<std::string> names{"paper", "offset_point"};
  return names;
}

ControlStructure control_structure_from_string(const std::string& name, const std::string& where) {
  if (name == "paper") return ControlStructure::paper;
  if (name == "offset_point") return ControlStructure::offset_point;
  throw InputError(where + " = \"" + name + "\": unknown controller (expected one of: paper, offset_point)");
}

void ControllerSettings::validate() const {
  if (!(std::isfinite(lookahead_m) && lookahead_m > 0)) {
    throw InputError("ControllerSettings::lookahead_m = " + format_double(lookahead_m) +
                     ": must be a finite number > 0");
  }
}

nlohmann::json ControllerSettings::to_json() const {
  return {{"type", std::string(to_string(structure))}, {"lookahead_m", lookahead_m}};
}

ControllerSettings ControllerSettings::from_json(const nlohmann::json& j, const std::string& where) {
  const ObjectReader reader(j, where, "");
  ControllerSettings settings;
  settings.structure = control_structure_from_string(reader.string("type"), reader.where("type"));
  settings.lookahead_m = reader.number("lookahead_m", NumberRule::positive());
  reader.finish();
  return settings;
}

}  // namespace fopid
