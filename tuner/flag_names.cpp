#include "flag_names.hpp"

#include <array>
#include <cctype>
#include <utility>

namespace fopid::cli {

namespace {

// Every library field a flag sets, with that flag. The library's messages name these fields
// (and only these) with their "Type::member" names.
constexpr std::array<std::pair<std::string_view, std::string_view>, 74> kFlagOfField = {{
    {"RunOptions::budget", "--budget"},
    {"RunOptions::population", "--population"},
    {"RunOptions::initial", "--initial"},
    {"TuneJob::bounds", "--bounds"},
    {"TuneJob::optimizers", "--optimizer"},
    {"TuneJob::threads", "--threads"},
    {"TuneJob::checkpoint_file", "--checkpoint"},
    {"TuneJob::resume_from", "--resume"},
    {"TuningProblem::threads", "--threads"},
    {"PlantEvalSession::threads", "--threads"},
    {"ThreadEvaluator::threads", "--threads"},
    {"MpiEvaluator::threads", "--threads"},
    {"MpiEvaluator::answer_timeout_s", "--rank-timeout"},
    {"SimOptions::error_cap", "--error-cap"},
    {"SisoOptions::error_cap", "--error-cap"},
    {"PlantTuning::bounds", "--bounds"},
    {"PlantTuning::fixed", "--fix"},
    {"SisoTiming::horizon_s", "--horizon"},
    {"SisoTiming::sample_time_s", "--sample-time"},
    {"ControllerSettings::lookahead_m", "--lookahead"},
    {"ProbeSettings::horizon_s", "--probe-horizon"},
    {"StabilityConstraints::min_phase_margin_deg", "--min-phase-margin"},
    {"StabilityConstraints::max_sensitivity", "--max-sensitivity"},
    {"FrequencySpecs::crossover_rad_s", "--crossover"},
    {"FrequencySpecs::phase_margin_deg", "--phase-margin"},
    {"FrequencySpecs::noise_rejection", "--noise-rejection"},
    {"FrequencySpecs::disturbance_rejection", "--disturbance-rejection"},
    {"StabilityConstraints::probe_horizon_s", "--probe-horizon"},
    {"StabilityConstraints::max_torque_N_m", "--max-torque"},
    {"StabilityConstraints::max_steady_error_m", "--max-steady-error"},
    {"StabilityConstraints::max_saturated_fraction", "--verdict-thresholds saturated_fraction"},
    {"StabilityConstraints::max_integral_time_s", "--verdict-thresholds integral_time_s"},
    {"StabilityConstraints::settle_time_s", "--verdict-thresholds settle_time_s"},
    {"DeploymentThresholds::bound_margin", "--verdict-thresholds bound_margin"},
    {"DeploymentThresholds::torque_limit_N_m", "--verdict-thresholds torque_limit_N_m"},
    {"DeploymentThresholds::saturated_fraction", "--verdict-thresholds saturated_fraction"},
    {"DeploymentThresholds::phase_margin_deg", "--verdict-thresholds phase_margin_deg"},
    {"DeploymentThresholds::sensitivity", "--verdict-thresholds sensitivity"},
    {"DeploymentThresholds::probe_horizon_s", "--verdict-thresholds probe_horizon_s"},
    {"DeploymentThresholds::settle_time_s", "--verdict-thresholds settle_time_s"},
    {"DeploymentThresholds::steady_error_m", "--verdict-thresholds steady_error_m"},
    {"DeploymentThresholds::integral_time_s", "--verdict-thresholds integral_time_s"},
    {"DeploymentThresholds::worst_draw_ratio", "--verdict-thresholds worst_draw_ratio"},
    {"DeploymentThresholds::diverged_fraction", "--verdict-thresholds diverged_fraction"},
    {"SimOptions::criterion", "--criterion"},
    {"FractionalSettings::memory_length", "--memory-length"},
    {"FractionalSettings::block_length", "--block-length"},
    {"FractionalSettings::oustaloup_order", "--oustaloup-order"},
    {"FractionalSettings::band_low_rad_s", "--band-low"},
    {"FractionalSettings::band_high_rad_s", "--band-high"},
    {"ScenarioOverrides::substeps", "--substeps"},
    {"ScenarioOverrides::tau_max_N_m", "--tau-max"},
    {"ControllerExport::memory", "--memory"},
    {"LoopElements::derivative_filter_s", "--derivative-filter"},
    {"LoopElements::latency_samples", "--latency"},
    {"LoopElements::torque_rate_limit_N_m_s", "--torque-rate-limit"},
    {"SimOptions::channel_weights", "--channel-weights"},
    {"PlotOptions::gnuplot", "--gnuplot"},
    {"ReportOptions::settle_time_s", "--settle"},
    {"ReportOptions::figures_dir", "--figures"},
    {"RobustSettings::samples", "--samples"},
    {"RobustSettings::validation_draws", "--validate"},
    {"RobustSettings::risk", "--risk"},
    {"TuneJob::validate_gains", "--validate-gains"},
    {"TuneJob::robust", "--uncertainty"},
    {"TuneJob::objectives", "--objectives"},
    {"TuneJob::reference_gains", "--reference-gains"},
    {"StudyJob::seeds", "--seeds"},
    {"StudyJob::seed_base", "--seed-base"},
    {"StudyJob::optimizers", "--optimizer"},
    {"StudyJob::threads", "--threads"},
    {"StudyJob::fixed", "--fix"},
    {"StudyJob::variants", "--variants"},
    {"StudyOptions::best_known", "--best-known"},
}};

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == ':';
}

}  // namespace

std::string_view flag_of_field(std::string_view field) {
  for (const auto& [name, flag] : kFlagOfField) {
    if (name == field) return flag;
  }
  return "";
}

std::string in_flag_names(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  bool quoted = false;
  std::size_t i = 0;
  while (i < message.size()) {
    const char c = message[i];
    if (quoted) {
      out += c;
      if (c == '\\' && i + 1 < message.size()) {
        out += message[++i];  // an escaped character, e.g. \" inside the value
      } else if (c == '"') {
        quoted = false;
      }
      ++i;
      continue;
    }
    if (c == '"') {
      quoted = true;
      out += c;
      ++i;
      continue;
    }
    if (!is_name_char(c) || (i > 0 && is_name_char(message[i - 1]))) {
      out += c;
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < message.size() && is_name_char(message[end])) ++end;
    while (end > i + 1 && message[end - 1] == ':') --end;  // "TuneJob::bounds: ..." ends the name
    const std::string_view word(message.data() + i, end - i);
    const std::string_view flag = flag_of_field(word);
    out += flag.empty() ? word : flag;
    i = end;
  }
  return out;
}

}  // namespace fopid::cli
