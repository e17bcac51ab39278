#pragma once
// What `fopid_tune export` writes (and its shorthands `tune --export`, `tune --export-header`):
// gains with their controller spec, as the JSON export or the C header of control/export.hpp,
// with the closed-loop check of the export (docs/export.md).
//
// The export of gains run on `scenarios` with `options` (a command's restored run): the
// scenarios' common T0 and robot (with its torque limit), the law, the operator, the loop
// elements, and a memory of `memory` samples (the longest run tuned on). The closed-loop check
// runs the exported controller (ExportedController in the export's precision) on every scenario
// against the simulator's plant (controller_loop.hpp), beside the tool's own run (simulate): in
// double the two agree to rounding, in float the difference is the float loss.
//
// The JSON export (schema kExportSchema):
//   {"schema", "Kp", "Ki", "Kd", "a", "b",
//    "controller_spec": ControllerSpec::to_json(),
//    "implementation": implementation_json(),
//    "closed_loop": {"precision", "criterion", "scenarios": [{"id", "tool_cost", "exported_cost"}],
//                    "tool_cost", "exported_cost", "relative_difference"},
//    "tuned": the result's "tuned" (result_export.hpp), or null}
// `--gains FILE` reads the gains and the spec back (recorded_controller.hpp).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/export.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/controller_spec.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

// Throws InputError if the scenarios differ in T0 or robot ("export: scenarios circle and line
// have different robots: one exported controller is for one robot"), or for a bad implementation
// (implement_controller).
ControllerImplementation implementation_for(const Gains& gains, const std::vector<Scenario>& scenarios,
                                            const SimOptions& options, std::size_t memory, Precision precision,
                                            const std::string& tuned_with);

struct ClosedLoopScenario {
  std::string id;
  double tool_cost = 0.0;      // simulate(): the tool's run
  double exported_cost = 0.0;  // the exported controller's, in its precision
};

struct ClosedLoopCheck {
  Precision precision = Precision::double_precision;
  std::vector<ClosedLoopScenario> scenarios;
  double tool_cost = 0.0, exported_cost = 0.0;  // summed over the scenarios
  double relative_difference = 0.0;             // |exported − tool| / tool

  nlohmann::json to_json(Criterion criterion) const;
  // "exported controller in float: cost 10.4132 on 5 scenarios against the tool's 10.4131
  // (relative difference 3.2e-07: the float loss)"
  std::string summary() const;
};

ClosedLoopCheck closed_loop_check(const Gains& gains, const ControllerImplementation& implementation,
                                  const std::vector<Scenario>& scenarios, const SimOptions& options);

// The JSON export's text (ends with a newline). `tuned`: null or the "tuned" object.
std::string export_json(const Gains& gains, const ControllerSpec& spec, const ControllerImplementation& implementation,
                        const ClosedLoopCheck& check, const nlohmann::json& tuned);

}  // namespace fopid
