#include "fopid/tuning/optimizer.hpp"

#include <cmath>
#include <stdexcept>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

void RunOptions::validate() const {
  const std::string where_budget = "RunOptions::budget = " + std::to_string(budget);
  if (budget < 1) throw InputError(where_budget + ": must be >= 1");
  if (budget > kMaxBudget) {
    throw InputError(where_budget + ": must be <= " + std::to_string(kMaxBudget));
  }
  const std::string where_population = "RunOptions::population = " + std::to_string(population);
  if (population != 0 && population < kMinPopulation) {
    throw InputError(where_population + ": must be 0 (the optimiser's default) or >= " +
                     std::to_string(kMinPopulation));
  }
  if (population > kMaxPopulation || population > budget) {
    throw InputError(where_population + ": must be <= " + std::to_string(kMaxPopulation) +
                     " and <= RunOptions::budget (" + std::to_string(budget) + ")");
  }
  if (!initial) return;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!std::isfinite((*initial)[i])) {
      throw InputError("RunOptions::initial " + std::string(kParameterNames[i]) + " = " +
                       format_double((*initial)[i]) + ": must be a finite number");
    }
  }
}

ParameterVector RunOptions::start_point(const Bounds& bounds) const {
  if (initial) return bounds.clamp(*initial);
  ParameterVector centre{};
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    centre[i] = 0.5 * (bounds.lower[i] + bounds.upper[i]);
  }
  return centre;
}

GenerationLog::GenerationLog(std::string optimizer, const Problem& problem, RunObserver* observer,
                             std::vector<GenerationStats> earlier, double seconds_before)
    : optimizer_(std::move(optimizer)),
      problem_(problem),
      observer_(observer),
      generations_(std::move(earlier)),
      seconds_before_(seconds_before),
      start_(std::chrono::steady_clock::now()) {}

void GenerationLog::add(const GenerationStats& stats, const SearchState* state) {
  generations_.push_back(stats);
  if (observer_ == nullptr) return;
  observer_->generation_finished({optimizer_, problem_, generations_, wall_seconds(), state});
}

double GenerationLog::wall_seconds() const {
  return seconds_before_ +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

RunResult Optimizer::run(Problem& problem, const RunOptions& options, RunObserver* observer) {
  options.validate();
  check_options(options, problem.bounds());
  check_fresh(problem, options);
  return execute(problem, options, observer, nullptr, {});
}

RunResult Optimizer::resume(Problem& problem, const RunOptions& options, const SearchState& state,
                            const RunSnapshot& from, RunObserver* observer) {
  if (!can_resume()) throw std::logic_error(name() + ": this optimiser cannot resume a run");
  options.validate();
  check_options(options, problem.bounds());
  check_fresh(problem, options);
  if (from.problem.budget != options.budget) {
    throw std::logic_error(name() + ": the snapshot's budget differs from options.budget");
  }
  problem.restore(from.problem);
  return execute(problem, options, observer, &state, from);
}

SearchEnd Optimizer::resume_search(Problem&, const RunOptions&, const SearchState&,
                                   GenerationLog&) {
  throw std::logic_error(name() + ": this optimiser cannot resume a run");
}

void Optimizer::check_fresh(const Problem& problem, const RunOptions& options) const {
  if (problem.evaluations() != 0 || problem.budget() != options.budget) {
    throw std::logic_error(name() + ": the problem must be fresh, reset to options.budget");
  }
}

RunResult Optimizer::execute(Problem& problem, const RunOptions& options, RunObserver* observer,
                             const SearchState* state, const RunSnapshot& from) {
  // The run's observer is on the problem for as long as the run lasts, also when it throws.
  // (A local class has the access of its function: Problem befriends Optimizer.)
  struct Installed {
    Problem& problem;
    Installed(Problem& p, RunObserver* o) : problem(p) { problem.set_observer(o); }
    ~Installed() { problem.set_observer(nullptr); }
    Installed(const Installed&) = delete;
    Installed& operator=(const Installed&) = delete;
  } const installed(problem, observer);
  RunResult result;
  result.optimizer = name();
  result.population = population(options, problem.bounds());
  GenerationLog log(result.optimizer, problem, observer, from.generations, from.wall_seconds);
  if (observer != nullptr) {
    observer->run_started({result.optimizer, problem.budget(), problem.evaluations()});
  }
  SearchEnd end = state != nullptr ? resume_search(problem, options, *state, log)
                                   : search(problem, options, log);
  // The budget and a stop request come first; only a search that ended otherwise has a reason
  // (and a message) of its own.
  const bool own_ending =
      end.reason != StopReason::budget_spent && end.reason != StopReason::interrupted;
  if (problem.remaining() == 0) {
    result.stop_reason = StopReason::budget_spent;
  } else if (problem.stop_requested()) {
    result.stop_reason = StopReason::interrupted;
  } else if (own_ending) {
    result.stop_reason = end.reason;
  } else {
    throw std::logic_error(name() + ": the search ended early without a reason of its own");
  }
  result.stop_message = own_ending && result.stop_reason == end.reason
                            ? end.message
                            : stop_message_of(result.stop_reason, problem.evaluations(),
                                              problem.budget());
  result.details = std::move(end.details);
  result.best_point = problem.best_point();
  result.best_cost = problem.best_cost();
  result.evaluations = problem.evaluations();
  result.history = problem.history();
  if (result.evaluations > 0 && result.history.back().evaluation != result.evaluations) {
    result.history.push_back({result.evaluations, result.best_cost, result.best_point});
  }
  result.wall_seconds = log.wall_seconds();
  result.generations = log.release();
  if (observer != nullptr) observer->run_finished(result);
  return result;
}

}  // namespace fopid
