#pragma once
// The Markdown section of an optimiser study for `fopid_tune report`: a "## Optimiser study"
// heading, the setting (best known cost, budget, runs), then four tables, each with the sentence
// that defines it (study_statistics.hpp has the definitions):
//   ERT            optimisers x precisions: "ERT [lo, hi] s/n" (evaluations; "—" without a
//                  success, "∞" an unbounded end of the interval)
//   fixed budget   budgets x optimisers: "median (q1–q3)" of the best cost so far
//   win rate       optimisers x optimisers: W(row, column)
//   rank sum       each optimiser against the reference: runs, U, p, method, median final cost
// Every number comes from the statistics; nothing is fixed text but the explanations.
#include <string>

#include "fopid/tuning/study_statistics.hpp"

namespace fopid {

std::string study_report_markdown(const StudyStatistics& statistics);

}  // namespace fopid
