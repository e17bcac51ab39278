#include "fopid/outputs/controller_export.hpp"

#include <cmath>

#include "fopid/control/exported_controller.hpp"
#include "fopid/sim/controller_loop.hpp"
#include "fopid/support/errors.hpp"
#include "outputs/wording.hpp"

namespace fopid {

ControllerImplementation implementation_for(const Gains& gains, const std::vector<Scenario>& scenarios,
                                            const SimOptions& options, std::size_t memory, Precision precision,
                                            const std::string& tuned_with) {
  if (scenarios.empty()) throw InputError("export: no scenario given");
  const Scenario& first = scenarios.front();
  for (const Scenario& s : scenarios) {
    if (s.sample_time_s != first.sample_time_s) {
      throw InputError("export: scenarios " + first.id + " and " + s.id +
                       " have different sample times (" + six_digits(first.sample_time_s) + " s, " +
                       six_digits(s.sample_time_s) + " s): one exported controller runs at one T0");
    }
    if (!(s.robot == first.robot)) {
      throw InputError("export: scenarios " + first.id + " and " + s.id +
                       " have different robots: one exported controller is for one robot");
    }
  }
  return implement_controller(gains, first.robot, first.sample_time_s, options.controller, options.fractional,
                              options.loop, memory, precision, tuned_with);
}

namespace {

template <class Real>
double exported_run_cost(const CompiledScenario& compiled, const ControllerImplementation& implementation,
                         const SimOptions& options) {
  ExportedController<Real> controller(implementation);
  return simulate_controller(
             compiled,
             [&controller](const ReferencePoint& ref, const RobotState& state) {
               const std::array<Real, 2> tau = controller.control(ref, state);
               return WheelTorques{static_cast<double>(tau[0]), static_cast<double>(tau[1])};
             },
             options)
      .cost;
}

}  // namespace

ClosedLoopCheck closed_loop_check(const Gains& gains, const ControllerImplementation& implementation,
                                  const std::vector<Scenario>& scenarios, const SimOptions& options) {
  ClosedLoopCheck check;
  check.precision = implementation.precision;
  for (const Scenario& s : scenarios) {
    const CompiledScenario compiled(s);
    ClosedLoopScenario row;
    row.id = s.id;
    row.tool_cost = simulate(compiled, gains, options).cost;
    row.exported_cost = implementation.precision == Precision::single_precision
                            ? exported_run_cost<float>(compiled, implementation, options)
                            : exported_run_cost<double>(compiled, implementation, options);
    check.tool_cost += row.tool_cost;
    check.exported_cost += row.exported_cost;
    check.scenarios.push_back(row);
  }
  check.relative_difference = std::abs(check.exported_cost - check.tool_cost) / check.tool_cost;
  return check;
}

nlohmann::json ClosedLoopCheck::to_json(Criterion criterion) const {
  nlohmann::json rows = nlohmann::json::array();
  for (const ClosedLoopScenario& s : scenarios) {
    rows.push_back({{"id", s.id}, {"tool_cost", s.tool_cost}, {"exported_cost", s.exported_cost}});
  }
  return {{"precision", std::string(to_string(precision))},
          {"criterion", std::string(to_string(criterion))},
          {"scenarios", rows},
          {"tool_cost", tool_cost},
          {"exported_cost", exported_cost},
          {"relative_difference", relative_difference}};
}

std::string ClosedLoopCheck::summary() const {
  const bool single = precision == Precision::single_precision;
  return std::string("exported controller in ") + (single ? "float" : "double") + ": cost " + six_digits(exported_cost) +
         " on " + count_of(scenarios.size(), "scenario") + " against the tool's " + six_digits(tool_cost) +
         " (relative difference " + format_number("%.2g", relative_difference) +
         (single ? ": the float loss)" : ")");
}

std::string export_json(const Gains& gains, const ControllerSpec& spec, const ControllerImplementation& implementation,
                        const ClosedLoopCheck& check, const nlohmann::json& tuned) {
  nlohmann::json j = gains_to_json(gains);
  j["schema"] = kExportSchema;
  j["controller_spec"] = spec.to_json();
  j["implementation"] = implementation_json(implementation);
  j["closed_loop"] = check.to_json(spec.options.criterion);
  j["tuned"] = tuned;
  return j.dump(2) + "\n";
}

}  // namespace fopid
