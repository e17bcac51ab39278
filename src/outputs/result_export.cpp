#include "fopid/outputs/result_export.hpp"

#include "fopid/outputs/result_status.hpp"
#include "outputs/wording.hpp"

namespace fopid {

namespace {

const ResultRun& best_run(const ResultFile& r) {
  for (const ResultRun& run : r.runs) {
    if (run.optimizer == r.optimal_optimizer && run.best_cost == r.optimal_cost) return run;
  }
  return r.runs.front();  // a file whose optimum names no run: the first one
}

}  // namespace

nlohmann::json tuned_json(const ResultFile& r) {
  const ResultRun& run = best_run(r);
  nlohmann::json tuned = {{"result", r.source},
                          {"optimizer", r.optimal_optimizer},
                          {"cost", r.optimal_cost},
                          {"criterion", std::string(to_string(r.options.criterion))},
                          {"evaluations", run.evaluations},
                          {"budget", r.budget},
                          {"interrupted", result_interrupted(r)},
                          {"controller", r.options.controller.to_json()},
                          {"tuned_with", tuned_with_line(r)}};
  if (result_interrupted(r)) tuned["note"] = interruption_text(r);
  return tuned;
}

std::string tuned_with_line(const ResultFile& r) {
  std::string line = r.command + " (best run " + r.optimal_optimizer + ", cost " + six_digits(r.optimal_cost) +
                     ", criterion " + std::string(to_string(r.options.criterion)) + ", operator " +
                     std::string(to_string(r.options.fractional.method)) + ", controller " +
                     std::string(to_string(r.options.controller.structure)) +
                     (r.options.controller.structure == ControlStructure::offset_point
                          ? " l=" + six_digits(r.options.controller.lookahead_m) + " m"
                          : std::string()) +
                     ")";
  if (result_interrupted(r)) {
    line += "; INTERRUPTED: " + interruption_details(r) + "; these gains are the best found so far";
  }
  return line;
}

}  // namespace fopid
