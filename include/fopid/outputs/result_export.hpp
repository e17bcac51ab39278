#pragma once
// Where exported gains come from (outputs/controller_export.hpp): the result they were tuned in,
// and whether the search that made them was complete.
//
//   "tuned": {"result": "r.json", "optimizer": "ea", "cost": 12.3, "criterion": "iae",
//             "evaluations": 4000, "budget": 4000, "interrupted": false,
//             "controller": {"type", "lookahead_m"}, "tuned_with": tuned_with_line()}
// with, for an interrupted job, "interrupted": true and "note": interruption_text(). The C header
// puts tuned_with_line() into its comment.
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// The "tuned" object of an export of the result's optimum.
nlohmann::json tuned_json(const ResultFile& result);

// One line: the command, the best run, its cost, the criterion and the fractional operator, and
// "INTERRUPTED: ..." with interruption_text() for an interrupted job.
std::string tuned_with_line(const ResultFile& result);

}  // namespace fopid
