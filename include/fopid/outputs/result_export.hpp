#pragma once
// The deployable gains of a tuning result (control/export.hpp), saying where they come from and
// whether the search that made them was complete.
//
// `tune --export FILE` writes the optimum (table1.optimal) as
//   {"Kp": .., "Ki": .., "Kd": .., "a": .., "b": ..,
//    "tuned": {"result": "r.json", "optimizer": "ea", "cost": 12.3, "criterion": "iae",
//              "evaluations": 4000, "budget": 4000, "interrupted": false}}
// with, for an interrupted job, "interrupted": true and "note": interruption_text(). `--gains
// FILE` reads the five gains and ignores "tuned" (control/gains.hpp). `tune --export-header`
// puts tuned_with_line() into the C header's comment.
#include <string>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// The gains JSON text (ends with a newline).
std::string exported_gains_json(const ResultFile& result);

// One line: the command, the best run, its cost, the criterion and the fractional operator, and
// "INTERRUPTED: ..." with interruption_text() for an interrupted job.
std::string tuned_with_line(const ResultFile& result);

}  // namespace fopid
