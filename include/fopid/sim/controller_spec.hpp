#pragma once
// The controller spec: everything besides the five gains that decides what a tuned controller
// does and what it costs, as one value, so that gains never travel without it (issue 20, item 1).
//
//  * the simulation settings (SimOptions): the control law and its look-ahead, the fractional
//    operator with all its parameters, the derivative filter, the latency and the torque-rate
//    limit (docs/model.md §11), the criterion, the channel weights and the error cap;
//  * the sample time T0 and the robot the law is computed for, with its torque limit (each: that
//    of every scenario the gains were tuned on; none when those scenarios differ in it, as a
//    tuning on several robots may);
//  * the samples of the longest run it was tuned on (the history a full-memory GL controller
//    needs to reproduce those runs exactly: an export's memory);
//  * for a robust tuning, the objective it minimised: the uncertainty set, the training draws M,
//    the risk measure and the draw seed (docs/model.md §7).
//
// A result file records it in its settings, scenario definitions and robust object (results.hpp;
// result_spec in result_file.hpp reads it back), an exported gains file as the object
// "controller_spec" (to_json). Commands that take such a file restore it whole, and a model flag
// given beside the file overrides the recorded value with one warning (tuner/model_flags.cpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/robot.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

inline constexpr const char* kControllerSpecSchema = "fopid-tune/controller-spec/1";

// What a robust tuning minimised: `risk` of a candidate's costs on the training draws
// DrawKey{draw_seed, training, 0 … samples − 1} of `uncertainty`.
struct RobustObjective {
  UncertaintySet uncertainty;
  std::int64_t samples = 16;
  RiskMeasure risk;
  std::uint64_t draw_seed = 0;
  bool operator==(const RobustObjective&) const = default;
};

struct ControllerSpec {
  SimOptions options;                   // record_trace false
  std::optional<double> sample_time_s;  // T0, s; none: the scenarios differ
  std::optional<Robot> robot;           // with its torque limit; none: the scenarios differ
  std::size_t longest_run_samples = 0;  // N of the longest scenario run
  std::optional<RobustObjective> robust;

  // {"schema", "settings" (SimOptions::to_json with every loop element and the channel weights
  // written out), "sample_time_s", "robot" (a scenario's robot object, tau_max_N_m included),
  // "longest_run_samples", "robust": null | {"uncertainty", "samples", "risk", "draw_seed"}};
  // null where a value is none.
  nlohmann::json to_json() const;
  // The inverse of to_json. Throws InputError naming `file` and the field under `path`.
  static ControllerSpec from_json(const nlohmann::json& j, const std::string& file, const std::string& path);
  bool operator==(const ControllerSpec&) const = default;
};

// The spec of gains tuned on `scenarios` (at least one) with `options`: their common T0 and
// robot (none where they differ), the longest one's samples, and `robust` as given.
ControllerSpec controller_spec_of(const std::vector<Scenario>& scenarios, const SimOptions& options,
                                  std::optional<RobustObjective> robust = std::nullopt);

}  // namespace fopid
