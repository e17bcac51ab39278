#pragma once
// The runs of a study as a CSV file that IOHanalyzer reads: its "CSV-based data structure"
// (IOHanalyzer 0.1.7 and later; iohprofiler.github.io/IOHanalyzer/data): in the GUI, upload
// with "use custom csv format" and match the columns by name; in R,
//   read_pure_csv("runs.csv", neval_name = "evaluations", fval_name = "best_y",
//                 fname_name = "function_id", algname_name = "algorithm_id",
//                 dim_name = "dimension", run_name = "run_id", maximization = FALSE)
//
// Columns: function_id (the problem's name, given), algorithm_id (the run's optimizer),
// dimension (5: Kp, Ki, Kd, a, b), run_id (the seed), evaluations (1-based), best_y (the best
// cost so far, minimised). One line per history entry, and one more at the run's last evaluation
// with its final best cost when the history ends earlier, so that IOHanalyzer sees how long each
// run was (its ERT counts an unsuccessful run's whole length). Runs in the order given; numbers
// in the shortest form that reads back as the same double; fields with a comma or a quote are
// quoted (RFC 4180).
#include <span>
#include <string>

#include "fopid/tuning/study_statistics.hpp"

namespace fopid {

// Throws InputError for an empty function_id or runs that validate_study_runs refuses.
std::string iohanalyzer_csv(std::span<const StudyRun> runs, const std::string& function_id);

}  // namespace fopid
