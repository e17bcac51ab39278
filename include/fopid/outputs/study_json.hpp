#pragma once
// The JSON pieces of a study file: its runs and its statistics (study_statistics.hpp, where every
// quantity is defined). The `study` command puts them together with its schema and settings.
//
//   study_run_json:  {optimizer, seed, best_cost, best_point {Kp, Ki, Kd, a, b}, evaluations,
//                     budget, history [{evaluation, best_cost}]}
//   study_statistics_json:
//     best_known, best_known_given (false: the best final cost of the study), budget,
//     bootstrap {resamples, seed, generator "counter_random", interval "percentile 2.5 %, 97.5 %"},
//     ert          {optimizer: [{precision, cost, ert, ci95 [lo, hi], successes, runs}]}
//                  (cost: the target; ert null without a success; an end of ci95 null when it
//                  is unbounded),
//     fixed_budget {optimizer: [{budget, runs, q1, median, q3}]} (the best cost so far; null
//                  where no run has a value),
//     win_rate     {A: {B: W(A, B)}},
//     rank_sum     {reference, tests {optimizer: {u, p, method "exact"|"normal", runs,
//                  reference_runs}}} (every optimiser but the reference; empty without it).
// Optimiser keys are written in alphabetical order (JSON objects are unordered).
#include <nlohmann/json.hpp>

#include "fopid/tuning/study_statistics.hpp"

namespace fopid {

nlohmann::json study_run_json(const StudyRun& run);
nlohmann::json study_statistics_json(const StudyStatistics& statistics);

}  // namespace fopid
