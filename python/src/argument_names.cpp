// The library's messages in the module's words: a message that begins with a library field the
// module's arguments set ("StabilityConstraints::max_sensitivity = 0.5: must be in (1, 1000]")
// begins with the argument instead ("max_sensitivity = 0.5: ..."), as the command's begin with
// its flag (tuner/flag_names.cpp); the rule after it is the command's word for word.
#include <string_view>
#include <utility>

#include "bindings.hpp"

namespace fopid::python {

namespace {

constexpr std::pair<std::string_view, std::string_view> kArgumentOfField[] = {
    {"RunOptions::budget", "budget"},
    {"RunOptions::population", "population"},
    {"RunOptions::initial", "initial"},
    {"TuneJob::bounds", "bounds"},
    {"TuneJob::optimizers", "optimizer"},
    {"TuneJob::threads", "threads"},
    {"TuningProblem::threads", "threads"},
    {"PlantEvalSession::threads", "threads"},
    {"ThreadEvaluator::threads", "threads"},
    {"SimOptions::error_cap", "error_cap"},
    {"SisoOptions::error_cap", "error_cap"},
    {"SimOptions::criterion", "criterion"},
    {"PlantTuning::bounds", "bounds"},
    {"PlantTuning::fixed", "fix"},
    {"SisoTiming::horizon_s", "horizon"},
    {"SisoTiming::sample_time_s", "sample_time"},
    {"ControllerSettings::lookahead_m", "lookahead"},
    {"ProbeSettings::horizon_s", "probe_horizon"},
    {"LoopElements::derivative_filter_s", "derivative_filter"},
    {"LoopElements::latency_samples", "latency"},
    {"StabilityConstraints::min_phase_margin_deg", "min_phase_margin"},
    {"StabilityConstraints::max_sensitivity", "max_sensitivity"},
    {"RobustSettings::samples", "samples"},
    {"RobustSettings::validation_draws", "validate"},
    {"RobustSettings::risk", "risk"},
    {"TuneJob::robust", "uncertainty"},
    {"DeploymentThresholds::", "verdict_thresholds "},
};

}  // namespace

std::string in_argument_names(const std::string& message) {
  for (const auto& [field, argument] : kArgumentOfField) {
    if (message.starts_with(field)) return std::string(argument) + message.substr(field.size());
  }
  return message;
}

}  // namespace fopid::python
