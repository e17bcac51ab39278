#pragma once
// Whether a tuning result is complete, in words for every output that shows it (Table 1, the
// report, the figures, the exported gains and C header).
//
// A run stops before its budget only when the job was interrupted (Ctrl-C, SIGTERM: its
// stop_reason "interrupted"); the optimisers asked for after it then never ran, and the result
// file lists fewer runs than optimizers. Its best point is the best found so far, not the
// result of the search that was asked for. A robust job stopped during its held-out validation
// (after its runs) records the draws scored until then, fewer than it asked for.
#include <string>
#include <vector>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// The run was stopped before its budget was spent.
bool run_interrupted(const ResultRun& run);
// The held-out validation scored fewer draws than asked for.
bool validation_interrupted(const ResultFile& result);
// A run was interrupted, an optimiser asked for did not run, or the validation was cut short.
bool result_interrupted(const ResultFile& result);
// The optimisers asked for that have no run, in the order asked.
std::vector<std::string> runs_not_started(const ResultFile& result);

// "interrupted after 1421 of 4000 evaluations"; "" for a run that was not interrupted.
std::string run_stop_text(const ResultRun& run, std::int64_t budget);
// "crs2 stopped after 1421 of 4000 evaluations; isres and esch did not run", "the held-out
// validation stopped after 1280 of 15000 draws"; "" for a complete result.
std::string interruption_details(const ResultFile& result);
// "Interrupted: " + interruption_details + "."; "" for a complete result.
std::string interruption_text(const ResultFile& result);

}  // namespace fopid
