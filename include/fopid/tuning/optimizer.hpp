#pragma once
// The optimiser interface (the registry by name: optimizer_registry.hpp).
//
// Optimizer::run is a template method (Drake's SolverBase::Solve and DoSolve): it checks the
// options and the problem, installs the run's observer (run_observer.hpp), times the run, and
// records its outcome from the problem once for every optimiser; an optimiser implements only
// its search. Every optimiser therefore meets the same contract:
//   * it evaluates only points inside problem.bounds(), through Problem::evaluate;
//   * it spends exactly the budget, unless the observer asks for a stop (checked before every
//     batch) or the optimiser ends its search on its own (StopReason, run_result.hpp);
//   * the same options (seed included) on the same problem give the same run bit for bit,
//     whatever the observer and the problem's thread count;
//   * the result's best point, cost, evaluations and history are the problem's, with a history
//     entry for the last evaluation; its generations are those the search reported;
//   * a bad option is an InputError (nothing evaluated); a problem that is not fresh, or any
//     other misuse, a std::logic_error; what Problem::evaluate throws passes through unchanged.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/run_observer.hpp"
#include "fopid/tuning/run_result.hpp"

namespace fopid {

// The ranges RunOptions::validate enforces (a flag's message beyond its type quotes them too).
inline constexpr std::int64_t kMaxBudget = 10'000'000;
inline constexpr int kMinPopulation = 4;  // differential evolution needs a member and three others
inline constexpr int kMaxPopulation = 100'000;

struct RunOptions {
  std::int64_t budget = 4000;  // evaluations; the run uses exactly this many
  std::uint64_t seed = 1;      // every random choice of the run derives from it
  // The search's start: first in the EA's initial population, NLopt's starting point. It is
  // clamped into the box; none: the centre of the box.
  std::optional<ParameterVector> initial;
  int population = 0;          // 0: the optimiser's own default; else in [4, budget]

  // Throws InputError naming the field, e.g. "RunOptions::budget = 0: must be >= 1": a budget
  // outside [1, 10^7], a population of 1 to 3 or above 10^5 or the budget, an initial point
  // that is not finite.
  void validate() const;
  // The initial point clamped into `bounds`, or their centre.
  ParameterVector start_point(const Bounds& bounds) const;
};

// Where a resumed run goes on from: what a GenerationReport showed, as a checkpoint keeps it.
struct RunSnapshot {
  ProblemState problem;
  std::vector<GenerationStats> generations;
  double wall_seconds = 0.0;  // spent on the run before
};

// What a search hands back when it returns: if the budget is spent or a stop was requested,
// Optimizer::run says so itself; otherwise the search ended on its own and `reason` says why
// (anything but budget_spent and interrupted), with `message`. `details` are the optimiser's
// own (RunResult::details).
struct SearchEnd {
  StopReason reason = StopReason::budget_spent;
  std::string message;
  nlohmann::json details = nlohmann::json::object();
};

// What Optimizer::run hands a search to report its generations with: each is kept for the
// result and passed on to the run's observer.
class GenerationLog {
 public:
  GenerationLog(std::string optimizer, const Problem& problem, RunObserver* observer,
                std::vector<GenerationStats> earlier, double seconds_before);

  // Keeps the statistics of the generation just evaluated and reports them, with the
  // optimiser's whole state after it (null if it cannot be resumed from it).
  void add(const GenerationStats& stats, const SearchState* state);
  // Every generation of the run so far, those before a resume included.
  const std::vector<GenerationStats>& generations() const { return generations_; }
  // Seconds spent on the run so far, those before a resume included.
  double wall_seconds() const;
  std::vector<GenerationStats> release() { return std::move(generations_); }

 private:
  std::string optimizer_;
  const Problem& problem_;
  RunObserver* observer_;
  std::vector<GenerationStats> generations_;
  double seconds_before_;
  std::chrono::steady_clock::time_point start_;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;

  // The population size a run with these options on this box starts from (its first
  // generation, before the budget may cut it).
  virtual std::int64_t population(const RunOptions& options, const Bounds& bounds) const = 0;

  // Whether resume() can go on from a SearchState this optimiser reported.
  virtual bool can_resume() const { return false; }

  // Whether it minimises every objective of a MultiObjectiveProblem (multi_objective_problem.hpp);
  // the others minimise the first objective only.
  virtual bool multi_objective() const { return false; }

  // Throws InputError naming the field if this optimiser cannot run with these (valid) options on
  // this box, e.g. "RunOptions::population = 6: cmaes needs at least 5"; nothing by default.
  // run() and resume() call it before any evaluation, and a job for each of its optimisers
  // before its first run.
  virtual void check_options(const RunOptions& /*options*/, const Bounds& /*bounds*/) const {}

  // Runs a search from its start. `problem` must be fresh: no evaluation yet and a budget of
  // options.budget (Problem::reset). `observer` (may be null) watches the run. Throws
  // InputError for bad options, std::logic_error if the problem is not fresh.
  RunResult run(Problem& problem, const RunOptions& options, RunObserver* observer = nullptr);

  // Goes on with a run from the state a GenerationReport showed (a checkpoint): `problem` must
  // be fresh, and is restored to `from.problem` first. The result is the one the uninterrupted
  // run gives, bit for bit, but for wall_seconds (from.wall_seconds plus this call's time).
  // Throws InputError for bad options, std::logic_error if the optimiser cannot resume, the
  // problem is not fresh, or the state and snapshot do not fit the problem.
  RunResult resume(Problem& problem, const RunOptions& options, const SearchState& state,
                   const RunSnapshot& from, RunObserver* observer = nullptr);

 private:
  // The search alone: evaluate through `problem` until its budget is spent, it asks for a stop
  // (Problem::stop_requested before every batch), or the optimiser ends on its own; report
  // every generation to `log`.
  virtual SearchEnd search(Problem& problem, const RunOptions& options, GenerationLog& log) = 0;
  // The search going on from `state` on a restored problem; `log` holds the earlier
  // generations. Only optimisers that can_resume() implement it.
  virtual SearchEnd resume_search(Problem& problem, const RunOptions& options,
                                  const SearchState& state, GenerationLog& log);

  void check_fresh(const Problem& problem, const RunOptions& options) const;
  RunResult execute(Problem& problem, const RunOptions& options, RunObserver* observer,
                    const SearchState* state, const RunSnapshot& from);
};

}  // namespace fopid
