#include "fopid/optimizer.hpp"

#include <cmath>
#include <cstdio>

#include "fopid/errors.hpp"
#include "fopid/optimizers/ea.hpp"
#include "fopid/optimizers/nlopt.hpp"
#include "text.hpp"

namespace fopid {

namespace {
constexpr std::int64_t kMaxBudget = 10'000'000;
constexpr int kMinPopulation = 4;  // differential evolution needs a member and three others
constexpr int kMaxPopulation = 100'000;
}  // namespace

void RunOptions::validate() const {
  if (budget < 1) throw InputError("--budget = " + std::to_string(budget) + ": must be >= 1");
  if (budget > kMaxBudget) {
    throw InputError("--budget = " + std::to_string(budget) + ": must be <= " +
                     std::to_string(kMaxBudget));
  }
  if (population != 0 && population < kMinPopulation) {
    throw InputError("--population = " + std::to_string(population) +
                     ": must be 0 (the optimiser's default) or >= " +
                     std::to_string(kMinPopulation));
  }
  if (population > kMaxPopulation || population > budget) {
    throw InputError("--population = " + std::to_string(population) + ": must be <= " +
                     std::to_string(kMaxPopulation) + " and <= --budget (" +
                     std::to_string(budget) + ")");
  }
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!std::isfinite(initial[i])) {
      throw InputError("--initial " + std::string(kParameterNames[i]) + " = " +
                       format_double(initial[i]) + ": must be a finite number");
    }
  }
}

std::string RunResult::brief_report() const {
  char numbers[128];
  std::snprintf(numbers, sizeof numbers, "best cost %.6g after %lld evaluations in %.3g s",
                best_cost, static_cast<long long>(evaluations), wall_seconds);
  return optimizer + ": " + numbers + " (" + stop_reason + ")";
}

void record_run_outcome(RunResult& result, const Problem& problem,
                        std::chrono::steady_clock::time_point start) {
  result.best_point = problem.best_point();
  result.best_cost = problem.best_cost();
  result.evaluations = problem.evaluations();
  result.history = problem.history();
  if (result.evaluations > 0 && result.history.back().evaluation != result.evaluations) {
    result.history.push_back({result.evaluations, result.best_cost, result.best_point});
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const std::vector<std::string>& optimizer_names() {
  static const std::vector<std::string> names = {"ea", "crs2", "isres", "esch"};
  return names;
}

std::unique_ptr<Optimizer> make_optimizer(std::string_view name) {
  if (name == "ea") return std::make_unique<EvolutionaryOptimizer>();
  if (name == "crs2") return std::make_unique<NloptOptimizer>(NloptAlgorithm::crs2);
  if (name == "isres") return std::make_unique<NloptOptimizer>(NloptAlgorithm::isres);
  if (name == "esch") return std::make_unique<NloptOptimizer>(NloptAlgorithm::esch);
  std::string expected;
  for (const std::string& valid : optimizer_names()) {
    expected += (expected.empty() ? "" : ", ") + valid;
  }
  throw InputError("--optimizer = \"" + std::string(name) +
                   "\": unknown optimiser (expected one of: " + expected + ")");
}

}  // namespace fopid
