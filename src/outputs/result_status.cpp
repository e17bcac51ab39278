#include "fopid/outputs/result_status.hpp"

#include <algorithm>

#include "outputs/wording.hpp"

namespace fopid {

bool run_interrupted(const ResultRun& run) { return run.stop_reason == StopReason::interrupted; }

std::vector<std::string> runs_not_started(const ResultFile& result) {
  // The runs are the first optimisers asked for, in order: the rest never started.
  std::vector<std::string> missing;
  for (std::size_t i = result.runs.size(); i < result.optimizers.size(); ++i) {
    missing.push_back(result.optimizers[i]);
  }
  return missing;
}

bool validation_interrupted(const ResultFile& result) {
  return result.robust && result.robust->validation_requested > result.robust->validation_draws;
}

bool result_interrupted(const ResultFile& result) {
  return !runs_not_started(result).empty() || validation_interrupted(result) ||
         std::any_of(result.runs.begin(), result.runs.end(), run_interrupted);
}

std::string run_stop_text(const ResultRun& run, std::int64_t budget) {
  if (!run_interrupted(run)) return "";
  return "interrupted after " + std::to_string(run.evaluations) + " of " + count_of(static_cast<std::size_t>(budget), "evaluation");
}

std::string interruption_details(const ResultFile& result) {
  std::vector<std::string> parts;
  for (const ResultRun& run : result.runs) {
    if (run_interrupted(run)) {
      parts.push_back(run.optimizer + " stopped after " + std::to_string(run.evaluations) + " of " +
                      count_of(static_cast<std::size_t>(result.budget), "evaluation"));
    }
  }
  const std::vector<std::string> missing = runs_not_started(result);
  if (!missing.empty()) parts.push_back(list_text(missing) + " did not run");
  if (validation_interrupted(result)) {
    parts.push_back("the held-out validation stopped after " + std::to_string(result.robust->validation_draws) +
                    " of " + count_of(static_cast<std::size_t>(result.robust->validation_requested), "draw"));
  }
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i > 0 ? "; " : "") + parts[i];
  return text;
}

std::string interruption_text(const ResultFile& result) {
  const std::string details = interruption_details(result);
  return details.empty() ? "" : "Interrupted: " + details + ".";
}

}  // namespace fopid
