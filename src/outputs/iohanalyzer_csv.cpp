#include "fopid/outputs/iohanalyzer_csv.hpp"

#include "fopid/support/errors.hpp"
#include "outputs/csv_field.hpp"
#include "support/text.hpp"

namespace fopid {

std::string iohanalyzer_csv(std::span<const StudyRun> runs, const std::string& function_id) {
  if (function_id.empty()) throw InputError("IOHanalyzer export: function_id must not be empty");
  validate_study_runs(runs, "IOHanalyzer export");
  std::string out = "function_id,algorithm_id,dimension,run_id,evaluations,best_y\n";
  const std::string dimension = std::to_string(kParameterCount);
  for (const StudyRun& run : runs) {
    auto line = [&](std::int64_t evaluation, double best_cost) {
      out += csv_field(function_id);
      for (const std::string& field : {csv_field(run.optimizer), dimension, std::to_string(run.seed),
                                       std::to_string(evaluation), format_double(best_cost)}) {
        out += ',';
        out += field;
      }
      out += '\n';
    };
    for (const StudyImprovement& h : run.history) line(h.evaluation, h.best_cost);
    if (run.history.back().evaluation < run.evaluations) line(run.evaluations, run.best_cost);
  }
  return out;
}

}  // namespace fopid
