#pragma once
// The result of one optimiser run: a closed set of stop reasons with a message, the optimiser's
// own details apart (Drake's SolutionResult beside its NloptSolverDetails), the statistics of
// every generation and the history of improvements.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

// Why a run ended. Optimizer::run decides `budget_spent` and `interrupted` itself; the other
// reasons are an optimiser ending its search on its own before the budget (only NLopt does).
enum class StopReason {
  budget_spent,      // every evaluation of the budget was made (the normal end)
  interrupted,       // the run's observer asked for a stop (Ctrl-C, SIGTERM, a caller)
  converged,         // the optimiser's own stopping test ended it with nothing left to restart
  roundoff_limited,  // rounding errors kept the optimiser from progressing
  out_of_memory,     // the optimiser could not allocate its memory
  failed,            // the optimiser failed; RunResult::stop_message says how
};

// The names the result and checkpoint files use: "budget", "interrupted", "converged",
// "roundoff_limited", "out_of_memory", "failure".
std::string_view to_string(StopReason reason);
// The inverse of to_string; nullopt for any other text.
std::optional<StopReason> stop_reason_from_string(std::string_view name);
// Every name of to_string, for messages: "budget, interrupted, converged, ...".
std::string stop_reason_names();

// The message of a run that ended for `reason` after `evaluations` of its `budget`, as
// Optimizer::run writes it for budget_spent and interrupted ("spent the budget of 4000
// evaluations", "stopped on request after 1421 of 4000 evaluations"); "" for other reasons,
// whose message is the optimiser's.
std::string stop_message_of(StopReason reason, std::int64_t evaluations, std::int64_t budget);

// Statistics of one batch (a generation of the EA; a block of points for NLopt).
struct GenerationStats {
  std::int64_t generation = 0;   // 0-based, in the order the batches were evaluated
  std::int64_t evaluations = 0;  // evaluations done after this generation
  double best = 0.0;             // best cost so far
  double median = 0.0;           // median cost of this generation's candidates
  double worst = 0.0;            // worst cost of this generation's candidates
};

// The statistics of generation number `generation`, whose candidates cost `costs` (not empty)
// and which `problem` has just evaluated: its evaluations and best cost so far come from there.
// The median of an even count is the mean of the two middle costs.
GenerationStats generation_stats(std::int64_t generation, const Problem& problem,
                                 std::vector<double> costs);

struct RunResult {
  std::string optimizer;
  ParameterVector best_point{};
  double best_cost = 0.0;          // infinite only for a run stopped before its first batch
  std::int64_t evaluations = 0;
  std::int64_t population = 0;     // the population size the optimiser started from
  double wall_seconds = 0.0;       // with the time before a resume
  StopReason stop_reason = StopReason::budget_spent;
  std::string stop_message;        // one line: why the run ended, with the numbers
  // What only this optimiser knows about the run, as it writes it into the result and
  // checkpoint files: an empty object for the EA; NLopt's result code (nlopt.hpp, NloptDetails).
  nlohmann::json details = nlohmann::json::object();
  std::vector<HistoryEntry> history;  // every improvement, plus the last evaluation
  std::vector<GenerationStats> generations;

  // One line: optimiser, best cost, evaluations, time and to_string(stop_reason).
  std::string brief_report() const;
};

}  // namespace fopid
