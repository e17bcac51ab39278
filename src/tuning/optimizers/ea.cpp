#include "fopid/tuning/optimizers/ea.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <span>
#include <sstream>
#include <stdexcept>

namespace fopid {
namespace {

// The distributions below are fixed formulas on the engine's bits, so that a seed means the
// same run with every standard library (std::*_distribution are implementation-defined).

// Uniform in [0, 1) from the top 53 bits.
double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

// Uniform in [0, count): rejecting the lowest 2^64 mod count values removes the bias of `% count`.
std::size_t uniform_index(std::mt19937_64& engine, std::size_t count) {
  const std::uint64_t n = count;
  const std::uint64_t rejected_below = (0 - n) % n;
  while (true) {
    const std::uint64_t bits = engine();
    if (bits >= rejected_below) return static_cast<std::size_t>(bits % n);
  }
}

// Box–Muller, one value per call so that no spare value has to live in the state.
double normal(std::mt19937_64& engine, double mean, double deviation) {
  const double u1 = 1.0 - uniform01(engine);  // in (0, 1]: the logarithm stays finite
  const double u2 = uniform01(engine);
  return mean + deviation * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double cauchy(std::mt19937_64& engine, double location, double scale) {
  return location + scale * std::tan(std::numbers::pi * (uniform01(engine) - 0.5));
}

// Indices of the costs from best to worst; ties in index order, so no sort's tie rule matters.
std::vector<std::size_t> ranking(const std::vector<double>& costs) {
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return costs[a] < costs[b] || (costs[a] == costs[b] && a < b);
  });
  return order;
}

// A mutant coordinate outside [lower, upper] is brought back between the parent and the bound.
// Midway keeps the search from piling up on the edge; the jump onto the bound lets it find an
// optimum that lies exactly on the edge, which is common for this problem (e.g. Ki = 0).
double repair(double value, double parent, double lower, double upper, double edge_probability,
              std::mt19937_64& engine) {
  if (value >= lower && value <= upper) return value;
  const double bound = value > upper ? upper : lower;
  if (uniform01(engine) < edge_probability) return bound;
  return 0.5 * (bound + parent);  // between parent and bound also after rounding
}

struct Successes {
  std::vector<double> F;
  std::vector<double> CR;
  std::vector<double> improvement;  // parent cost - trial cost, > 0
};

// SHADE's memory update: the improvement-weighted Lehmer mean of F (which favours large steps)
// and the weighted arithmetic mean of CR.
void update_memory(EaState& state, const Successes& successes) {
  if (successes.F.empty()) return;
  const double total = std::accumulate(successes.improvement.begin(),
                                       successes.improvement.end(), 0.0);
  double F_squares = 0.0, F_sum = 0.0, CR_sum = 0.0;
  for (std::size_t k = 0; k < successes.F.size(); ++k) {
    const double weight = successes.improvement[k] / total;
    F_squares += weight * successes.F[k] * successes.F[k];
    F_sum += weight * successes.F[k];
    CR_sum += weight * successes.CR[k];
  }
  state.memory_F[state.memory_position] = F_squares / F_sum;
  state.memory_CR[state.memory_position] = CR_sum;
  state.memory_position = (state.memory_position + 1) % state.memory_F.size();
}

// L-SHADE's linear population size reduction, driven by the share of the budget spent since
// the population was drawn.
void reduce_population(EaState& state, const Problem& problem, const EaSettings& settings) {
  const double spent = static_cast<double>(problem.evaluations() - state.restart_evaluation) /
                       static_cast<double>(problem.budget() - state.restart_evaluation);
  const double initial = static_cast<double>(state.initial_population_size);
  const double final = static_cast<double>(settings.final_population);
  const auto planned = static_cast<std::size_t>(std::lround(initial + (final - initial) * spent));
  const std::size_t target = std::max(settings.final_population, planned);
  while (state.population.size() > target) {
    const auto worst = static_cast<std::size_t>(
        std::max_element(state.costs.begin(), state.costs.end()) - state.costs.begin());
    state.population.erase(state.population.begin() + static_cast<std::ptrdiff_t>(worst));
    state.costs.erase(state.costs.begin() + static_cast<std::ptrdiff_t>(worst));
  }
}

void trim_archive(EaState& state, const EaSettings& settings) {
  const auto capacity = static_cast<std::size_t>(
      std::lround(settings.archive_rate * static_cast<double>(state.population.size())));
  while (state.archive.size() > capacity) {
    const std::size_t victim = uniform_index(state.engine, state.archive.size());
    state.archive[victim] = state.archive.back();
    state.archive.pop_back();
  }
}

// One generation after the first: trials for the first min(N, remaining) members, one batch,
// one-to-one reinsertion, then the memory, population and archive updates.
std::vector<double> evolve(EaState& state, Problem& problem, const EaSettings& settings) {
  const Bounds& bounds = problem.bounds();
  const std::size_t size = state.population.size();
  const auto trial_count = static_cast<std::size_t>(
      std::min<std::int64_t>(static_cast<std::int64_t>(size), problem.remaining()));
  const std::vector<std::size_t> order = ranking(state.costs);
  const std::size_t pbest_count = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::lround(settings.pbest_fraction * static_cast<double>(size))),
      2, size);

  std::vector<ParameterVector> trials(trial_count);
  std::vector<double> trial_F(trial_count), trial_CR(trial_count);
  for (std::size_t i = 0; i < trial_count; ++i) {
    const std::size_t slot = uniform_index(state.engine, state.memory_F.size());
    const double CR = std::clamp(normal(state.engine, state.memory_CR[slot], 0.1), 0.0, 1.0);
    double F = 0.0;
    while (F <= 0.0) F = cauchy(state.engine, state.memory_F[slot], 0.1);
    F = std::min(F, 1.0);

    const ParameterVector& x = state.population[i];
    const std::size_t pbest_index = order[uniform_index(state.engine, pbest_count)];
    const ParameterVector& pbest = state.population[pbest_index];
    std::size_t r1 = i;
    while (r1 == i) r1 = uniform_index(state.engine, size);
    std::size_t r2 = i;
    while (r2 == i || r2 == r1) r2 = uniform_index(state.engine, size + state.archive.size());
    const ParameterVector& x1 = state.population[r1];
    const ParameterVector& x2 = r2 < size ? state.population[r2] : state.archive[r2 - size];

    const std::size_t forced = uniform_index(state.engine, kParameterCount);
    for (std::size_t j = 0; j < kParameterCount; ++j) {
      if (j == forced || uniform01(state.engine) < CR) {
        const double mutant = x[j] + F * (pbest[j] - x[j]) + F * (x1[j] - x2[j]);
        trials[i][j] = repair(mutant, x[j], bounds.lower[j], bounds.upper[j],
                              settings.edge_probability, state.engine);
      } else {
        trials[i][j] = x[j];
      }
    }
    trial_F[i] = F;
    trial_CR[i] = CR;
  }

  std::vector<double> trial_costs(trial_count);
  problem.evaluate(trials, trial_costs);

  Successes successes;
  for (std::size_t i = 0; i < trial_count; ++i) {
    if (trial_costs[i] > state.costs[i]) continue;
    if (trial_costs[i] < state.costs[i]) {
      state.archive.push_back(state.population[i]);
      successes.F.push_back(trial_F[i]);
      successes.CR.push_back(trial_CR[i]);
      successes.improvement.push_back(state.costs[i] - trial_costs[i]);
    }
    state.population[i] = trials[i];
    state.costs[i] = trial_costs[i];
  }
  update_memory(state, successes);
  reduce_population(state, problem, settings);
  trim_archive(state, settings);
  return trial_costs;
}

// Fills the population up to `size` with points drawn uniformly in the box.
void draw_uniform_members(EaState& state, const Bounds& bounds, std::size_t size) {
  while (state.population.size() < size) {
    ParameterVector point{};
    for (std::size_t j = 0; j < kParameterCount; ++j) {
      const double span = bounds.upper[j] - bounds.lower[j];
      point[j] = std::min(bounds.lower[j] + uniform01(state.engine) * span, bounds.upper[j]);
    }
    state.population.push_back(point);
  }
}

// The population has converged when its costs span no more than the tolerance times the best.
bool converged(const EaState& state, const EaSettings& settings) {
  const auto [best, worst] = std::minmax_element(state.costs.begin(), state.costs.end());
  return *worst - *best <= settings.restart_tolerance * std::abs(*best);
}

// The population's batch: the first min(N, remaining) members, the rest dropped.
std::vector<double> evaluate_population(EaState& state, Problem& problem) {
  const auto size = static_cast<std::size_t>(std::min<std::int64_t>(
      static_cast<std::int64_t>(state.population.size()), problem.remaining()));
  state.population.resize(size);
  state.costs.resize(size);
  problem.evaluate(state.population, state.costs);
  return state.costs;
}

// The F and CR success history as at the start of a run: every entry 0.5.
void reset_memory(EaState& state, const EaSettings& settings) {
  state.memory_F.assign(settings.memory_size, 0.5);
  state.memory_CR.assign(settings.memory_size, 0.5);
  state.memory_position = 0;
}

// A fresh start for the rest of the budget: the best member and new uniform ones up to the
// initial size (so that the reduction runs from it again), no archive, the memory as at the
// start. The best member keeps what the run has found in play while the others explore.
std::vector<double> restart(EaState& state, Problem& problem, const EaSettings& settings) {
  const auto best = static_cast<std::size_t>(
      std::min_element(state.costs.begin(), state.costs.end()) - state.costs.begin());
  const ParameterVector kept = state.population[best];
  state.population.assign(1, kept);
  draw_uniform_members(state, problem.bounds(), state.initial_population_size);
  state.archive.clear();
  reset_memory(state, settings);
  state.restart_evaluation = problem.evaluations();
  return evaluate_population(state, problem);
}

}  // namespace

EaState ea_initial_state(const Bounds& bounds, const RunOptions& options,
                         const EaSettings& settings) {
  EaState state;
  state.engine.seed(options.seed);
  state.initial_population_size = options.population > 0
                                      ? static_cast<std::size_t>(options.population)
                                      : settings.population_per_parameter * kParameterCount;
  state.population.reserve(state.initial_population_size);
  state.population.push_back(options.start_point(bounds));
  draw_uniform_members(state, bounds, state.initial_population_size);
  reset_memory(state, settings);
  return state;
}

GenerationStats ea_step(EaState& state, Problem& problem, const EaSettings& settings) {
  if (problem.remaining() <= 0) throw std::logic_error("ea_step: the budget is already spent");
  std::vector<double> batch_costs;
  if (state.generation == 0) {
    batch_costs = evaluate_population(state, problem);
  } else if (settings.restart_tolerance > 0.0 && converged(state, settings)) {
    batch_costs = restart(state, problem, settings);
  } else {
    batch_costs = evolve(state, problem, settings);
  }
  const GenerationStats stats = generation_stats(state.generation, problem, std::move(batch_costs));
  ++state.generation;
  return stats;
}

std::string ea_state_problem(const EaState& state, const Bounds& bounds, std::int64_t evaluations,
                             std::int64_t budget, const EaSettings& settings) {
  const std::size_t size = state.population.size();
  const auto text = [](std::size_t n) { return std::to_string(n); };
  if (state.generation < 1) {
    return "generation " + std::to_string(state.generation) + " is not >= 1";
  }
  if (size < 1 || size > state.initial_population_size) {
    return "a population of " + text(size) + " does not lie in [1, the initial population " +
           text(state.initial_population_size) + "]";
  }
  // Differential evolution needs a member and three others: only a run whose budget is spent
  // (the first batch cut to a small budget) has fewer than final_population members.
  if (evaluations < budget && size < settings.final_population) {
    return "a population of " + text(size) + " is smaller than " + text(settings.final_population);
  }
  if (state.restart_evaluation < 0 || state.restart_evaluation >= evaluations) {
    return "restart_evaluation " + std::to_string(state.restart_evaluation) +
           " does not lie in [0, the evaluations " + std::to_string(evaluations) + ")";
  }
  if (static_cast<std::int64_t>(size) > evaluations - state.restart_evaluation) {
    return "a population of " + text(size) + " after " +
           std::to_string(evaluations - state.restart_evaluation) + " evaluations since it was drawn";
  }
  if (state.costs.size() != size) {
    return "costs has " + text(state.costs.size()) + " entries for a population of " + text(size);
  }
  for (std::size_t i = 0; i < size; ++i) {
    if (!bounds.contains(state.population[i])) {
      return "population[" + text(i) + "] lies outside the bounds";
    }
    if (!std::isfinite(state.costs[i])) return "costs[" + text(i) + "] is not finite";
  }
  const auto capacity = static_cast<std::size_t>(
      std::lround(settings.archive_rate * static_cast<double>(size)));
  if (state.archive.size() > capacity) {
    return "the archive holds " + text(state.archive.size()) + " points, more than its capacity " +
           text(capacity);
  }
  for (std::size_t i = 0; i < state.archive.size(); ++i) {
    if (!bounds.contains(state.archive[i])) {
      return "archive[" + text(i) + "] lies outside the bounds";
    }
  }
  if (state.memory_F.size() != settings.memory_size ||
      state.memory_CR.size() != settings.memory_size) {
    return "memory_F and memory_CR must have " + text(settings.memory_size) + " entries";
  }
  for (std::size_t i = 0; i < settings.memory_size; ++i) {
    if (!(state.memory_F[i] > 0.0 && state.memory_F[i] <= 1.0)) {
      return "memory_F[" + text(i) + "] does not lie in (0, 1]";
    }
    if (!(state.memory_CR[i] >= 0.0 && state.memory_CR[i] <= 1.0)) {
      return "memory_CR[" + text(i) + "] does not lie in [0, 1]";
    }
  }
  if (state.memory_position >= settings.memory_size) {
    return "memory_position " + text(state.memory_position) + " is not below " +
           text(settings.memory_size);
  }
  // The one state outside the Mersenne Twister's cycle: it gives zeros for ever, and the
  // rejection loops of uniform_index would never end. Its words are all zero but for the low
  // 31 bits of the first (std::mt19937_64's r = 31), which the recurrence ignores.
  std::stringstream words;
  words << state.engine;
  std::uint64_t first = 0, word = 0;
  words >> first;
  bool degenerate = (first >> 31) == 0;
  for (std::size_t i = 1; i < std::mt19937_64::state_size && degenerate; ++i) {
    words >> word;
    degenerate = word == 0;
  }
  if (degenerate) return "the engine's state is all zeros";
  return "";
}

std::int64_t EvolutionaryOptimizer::population(const RunOptions& options, const Bounds&) const {
  if (options.population > 0) return options.population;
  return static_cast<std::int64_t>(settings_.population_per_parameter * kParameterCount);
}

SearchEnd EvolutionaryOptimizer::search(Problem& problem, const RunOptions& options,
                                        GenerationLog& log) {
  return run_generations(problem, ea_initial_state(problem.bounds(), options, settings_), log);
}

SearchEnd EvolutionaryOptimizer::resume_search(Problem& problem, const RunOptions&,
                                               const SearchState& saved, GenerationLog& log) {
  const auto* state = dynamic_cast<const EaState*>(&saved);
  if (state == nullptr) {
    throw std::logic_error("EvolutionaryOptimizer::resume: the state is not an EaState");
  }
  std::string problem_text = ea_state_problem(*state, problem.bounds(), problem.evaluations(),
                                              problem.budget(), settings_);
  if (problem_text.empty() &&
      log.generations().size() != static_cast<std::size_t>(state->generation)) {
    problem_text = std::to_string(log.generations().size()) +
                   " generation statistics for generation " + std::to_string(state->generation);
  }
  if (!problem_text.empty()) {
    throw std::logic_error("EvolutionaryOptimizer::resume: " + problem_text);
  }
  return run_generations(problem, *state, log);
}

SearchEnd EvolutionaryOptimizer::run_generations(Problem& problem, EaState state,
                                                 GenerationLog& log) const {
  while (problem.remaining() > 0 && !problem.stop_requested()) {
    log.add(ea_step(state, problem, settings_), &state);
  }
  return {};  // the budget is spent or a stop was requested: the EA never ends on its own
}

}  // namespace fopid
