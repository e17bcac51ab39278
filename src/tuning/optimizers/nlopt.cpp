// The only file that sees NLopt.
#include "fopid/tuning/optimizers/nlopt.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <limits>
#include <new>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <nlopt.hpp>

#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizers/random_search.hpp"

namespace fopid {
namespace {

nlopt::algorithm to_nlopt(NloptAlgorithm algorithm) {
  switch (algorithm) {
    case NloptAlgorithm::crs2: return nlopt::GN_CRS2_LM;
    case NloptAlgorithm::isres: return nlopt::GN_ISRES;
    case NloptAlgorithm::esch: return nlopt::GN_ESCH;
    case NloptAlgorithm::neldermead: return nlopt::LN_NELDERMEAD;
    case NloptAlgorithm::sbplx: return nlopt::LN_SBPLX;
  }
  throw std::logic_error("to_nlopt: unknown NloptAlgorithm");
}

// What the objective callback works with; NLopt hands it back as its void* data.
struct Objective {
  Objective(Problem& evaluated, GenerationLog& generations)
      : problem(evaluated), log(generations) {}

  Problem& problem;
  GenerationLog& log;               // where each closed block goes
  nlopt::opt* optimizer = nullptr;  // the NLopt call in progress, to stop it
  std::exception_ptr error;         // thrown by the problem; rethrown once NLopt has returned
  std::vector<double> block_costs;  // costs of the evaluations since the last closed block
  std::int64_t blocks = 0;

  void record(double cost) {
    block_costs.push_back(cost);
    if (static_cast<std::int64_t>(block_costs.size()) == NloptOptimizer::kEvaluationsPerBlock) {
      close_block();
    }
  }
  void close_block() {
    if (block_costs.empty()) return;
    log.add(generation_stats(blocks++, problem, std::move(block_costs)), nullptr);
    block_costs.clear();
  }
};

// A value NLopt can compare with, for the calls that are not evaluated.
constexpr double kNotEvaluated = std::numeric_limits<double>::max();

// NLopt's C++ wrapper turns an exception leaving the callback into a bare "nlopt failure" and
// loses it, so the callback catches everything itself, stops NLopt and keeps the exception.
// The budget check is a safety net: Problem throws past the budget, and maxeval should never
// let NLopt get there. The gradient pointer is null for these derivative-free algorithms.
double objective_callback(unsigned count, const double* x, double* /*gradient*/, void* data) {
  auto& objective = *static_cast<Objective*>(data);
  if (objective.problem.remaining() == 0 || objective.problem.stop_requested()) {
    objective.optimizer->force_stop();
    return kNotEvaluated;
  }
  try {
    if (count != kParameterCount) {
      throw std::logic_error("NLopt passed " + std::to_string(count) + " parameters");
    }
    ParameterVector point{};
    std::copy(x, x + kParameterCount, point.begin());
    const double cost = objective.problem.evaluate(objective.problem.bounds().clamp(point));
    objective.record(cost);
    return cost;
  } catch (...) {
    objective.error = std::current_exception();
    objective.optimizer->force_stop();
    return kNotEvaluated;
  }
}

// One inequality constraint g_i(x) <= 0 of the problem (ISRES takes them natively), NLopt's
// void* data of constraint_callback.
struct Constraint {
  const Problem* problem;
  std::size_t index;
  std::size_t count;
};

// ISRES evaluates the objective at a point, then its constraints there: the problem has the
// values of its latest batch. A point it did not evaluate (the budget was spent, or a stop) is
// called feasible; NLopt is being stopped then anyway.
double constraint_callback(unsigned count, const double* x, double* /*gradient*/, void* data) {
  const auto& constraint = *static_cast<const Constraint*>(data);
  if (count != kParameterCount) return 0.0;
  ParameterVector point{};
  std::copy(x, x + kParameterCount, point.begin());
  std::vector<double> values(constraint.count);
  if (!constraint.problem->constraint_values(constraint.problem->bounds().clamp(point), values)) return 0.0;
  return values[constraint.index];
}

// NLopt's results and their names (nlopt.h), lower case without the NLOPT_ prefix.
constexpr std::array<std::pair<nlopt::result, const char*>, 11> kResultNames = {{
    {nlopt::FAILURE, "failure"},
    {nlopt::INVALID_ARGS, "invalid_args"},
    {nlopt::OUT_OF_MEMORY, "out_of_memory"},
    {nlopt::ROUNDOFF_LIMITED, "roundoff_limited"},
    {nlopt::FORCED_STOP, "forced_stop"},
    {nlopt::SUCCESS, "success"},
    {nlopt::STOPVAL_REACHED, "stopval_reached"},
    {nlopt::FTOL_REACHED, "ftol_reached"},
    {nlopt::XTOL_REACHED, "xtol_reached"},
    {nlopt::MAXEVAL_REACHED, "maxeval_reached"},
    {nlopt::MAXTIME_REACHED, "maxtime_reached"},
}};

}  // namespace

SearchEnd nlopt_search_end(int result_code, const std::string& message) {
  const std::string name = NloptDetails{result_code}.result_name();
  if (result_code == nlopt::ROUNDOFF_LIMITED) {
    return {StopReason::roundoff_limited, "NLopt: roundoff errors limited the progress"};
  }
  if (result_code == nlopt::OUT_OF_MEMORY) {
    return {StopReason::out_of_memory, "NLopt: out of memory"};
  }
  if (result_code > 0) {
    return {StopReason::converged, "NLopt returned " + name + " without a new evaluation"};
  }
  return {StopReason::failed, "NLopt: " + (message.empty() ? name : message)};
}

std::optional<int> nlopt_result_code_of(std::string_view name) {
  for (const auto& [code, known] : kResultNames) {
    if (name == known) return static_cast<int>(code);
  }
  return std::nullopt;
}

std::string NloptDetails::result_name() const {
  for (const auto& [code, name] : kResultNames) {
    if (static_cast<int>(code) == result_code) return name;
  }
  return "unknown";
}

nlohmann::json NloptDetails::to_json() const {
  return {{"nlopt_result", result_name()}, {"nlopt_result_code", result_code}};
}

NloptDetails NloptDetails::of(const RunResult& result) {
  const auto code = result.details.find("nlopt_result_code");
  if (code == result.details.end() || !code->is_number_integer()) {
    throw std::logic_error("NloptDetails::of: the " + result.optimizer +
                           " run has no NLopt details");
  }
  return {code->get<int>()};
}

std::string NloptOptimizer::name() const {
  switch (algorithm_) {
    case NloptAlgorithm::crs2: return "crs2";
    case NloptAlgorithm::isres: return "isres";
    case NloptAlgorithm::esch: return "esch";
    case NloptAlgorithm::neldermead: return "neldermead";
    case NloptAlgorithm::sbplx: return "sbplx";
  }
  throw std::logic_error("NloptOptimizer::name: unknown NloptAlgorithm");
}

bool NloptOptimizer::is_local() const {
  return algorithm_ == NloptAlgorithm::neldermead || algorithm_ == NloptAlgorithm::sbplx;
}

std::int64_t NloptOptimizer::population(const RunOptions& options, const Bounds& bounds) const {
  if (options.population > 0 && !is_local()) return options.population;
  std::int64_t free = 0;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (bounds.lower[i] < bounds.upper[i]) ++free;
  }
  // NLopt's defaults for a population of 0 (its crs.c, isres.c and esch.c).
  switch (algorithm_) {
    case NloptAlgorithm::crs2: return 10 * (free + 1);
    case NloptAlgorithm::isres: return 20 * (free + 1);
    case NloptAlgorithm::esch: return 40;
    case NloptAlgorithm::neldermead:
    case NloptAlgorithm::sbplx: return 1;  // a local search from one point
  }
  throw std::logic_error("NloptOptimizer::population: unknown NloptAlgorithm");
}

SearchEnd NloptOptimizer::search(Problem& problem, const RunOptions& options, GenerationLog& log) {
  const Bounds& bounds = problem.bounds();
  const std::vector<double> lower(bounds.lower.begin(), bounds.lower.end());
  const std::vector<double> upper(bounds.upper.begin(), bounds.upper.end());
  ParameterVector start_point = options.start_point(bounds);
  Objective objective{problem, log};
  nlopt::srand(options.seed);
  nlopt::result code = nlopt::FAILURE;
  std::string message;
  std::int64_t restarts = 0;
  // Native constraints for ISRES (the only NLopt algorithm here that takes them); the others, and
  // ISRES as well, see the problem's penalised costs.
  std::vector<Constraint> constraints;
  if (algorithm_ == NloptAlgorithm::isres) {
    for (std::size_t i = 0; i < problem.constraint_count(); ++i) {
      constraints.push_back({&problem, i, problem.constraint_count()});
    }
  }

  while (true) {
    nlopt::opt optimizer(to_nlopt(algorithm_), static_cast<unsigned>(kParameterCount));
    objective.optimizer = &optimizer;
    std::vector<double> x(start_point.begin(), start_point.end());
    double minimum = 0.0;
    const std::int64_t evaluations_before = problem.evaluations();
    code = nlopt::FAILURE;
    message.clear();
    // optimize() reports every ending other than success by an exception.
    try {
      optimizer.set_lower_bounds(lower);
      optimizer.set_upper_bounds(upper);
      optimizer.set_maxeval(static_cast<int>(problem.remaining()));
      if (options.population > 0 && !is_local()) {
        optimizer.set_population(static_cast<unsigned>(options.population));
      }
      optimizer.set_min_objective(objective_callback, &objective);
      for (Constraint& constraint : constraints) {
        optimizer.add_inequality_constraint(constraint_callback, &constraint, 0.0);
      }
      code = optimizer.optimize(x, minimum);
    } catch (const nlopt::roundoff_limited&) {
      code = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
      code = nlopt::FORCED_STOP;
    } catch (const std::invalid_argument& error) {
      code = nlopt::INVALID_ARGS;
      message = error.what();
    } catch (const std::bad_alloc&) {
      code = nlopt::OUT_OF_MEMORY;
    } catch (const std::runtime_error& error) {
      code = nlopt::FAILURE;
      message = error.what();
    }
    if (objective.error) std::rethrow_exception(objective.error);
    if (code == nlopt::INVALID_ARGS) {
      const std::string population =
          options.population > 0 ? "RunOptions::population = " + std::to_string(options.population)
                                 : "its default population";
      throw InputError(name() + ": NLopt rejects the settings (" + population + "): " + message);
    }
    if (problem.remaining() == 0 || problem.stop_requested()) break;
    const bool made_progress = problem.evaluations() > evaluations_before;
    if (is_local() && made_progress &&
        (static_cast<int>(code) > 0 || code == nlopt::ROUNDOFF_LIMITED)) {
      // A local method that converged would converge there again: a new start elsewhere.
      // Restart r starts where random search's evaluation r is (random_search.hpp).
      start_point = RandomSearch::point(bounds, options.seed, ++restarts);
      continue;
    }
    if (static_cast<int>(code) > 0 && made_progress) {
      start_point = problem.best_point();
      continue;
    }
    break;
  }

  objective.close_block();
  SearchEnd end = nlopt_search_end(static_cast<int>(code), message);
  end.details = NloptDetails{static_cast<int>(code)}.to_json();
  if (is_local()) end.details["restarts"] = restarts;
  return end;
}

}  // namespace fopid
