#pragma once
// Our own evolutionary algorithm, registered as "ea": L-SHADE-style differential evolution.
//
// Each generation is one batch for Problem::evaluate. Generation 0 is the initial population:
// RunOptions::initial (clamped to the bounds) followed by points drawn uniformly in the box.
// Every later generation makes one trial per population member:
//   selection  a pbest among the best p·N members, r1 from the population, r2 from the
//              population and the archive (all distinct from the member);
//   mutation   v = x + F (x_pbest - x) + F (x_r1 - x_r2)  ("current-to-pbest/1");
//   crossover  binomial with rate CR, at least one coordinate taken from v;
//   repair     a coordinate outside the box goes onto the violated bound with probability
//              `edge_probability`, otherwise midway between the parent's value and that bound;
//              a parent on the bound therefore stays on it, and edge optima are reached exactly;
//   reinsertion one-to-one: the trial replaces its parent if its cost is not larger; a replaced
//              parent that was strictly worse goes into the archive.
// F and CR of each trial are drawn (Cauchy and normal, scale 0.1) around an entry of a
// success-history memory, which each generation updates with the weighted means of the
// successful values (SHADE, Tanabe & Fukunaga 2013). The population shrinks linearly with the
// evaluations spent from its initial size to `final_population` at the budget (L-SHADE, 2014),
// by dropping the worst members, and the archive with it.
//
// Restarts: once the population has converged (its costs span no more than
// `restart_tolerance` times the best one's magnitude), its further generations could only
// polish one basin. The run then keeps its best member, draws the others afresh uniformly in
// the box up to the initial size, empties the archive and resets the memory; the linear
// reduction runs from there to the budget. The new members explore while the best one keeps
// the basin found so far in play (and its polishing going). Each restart's batch (the kept
// member evaluated again) is one generation of its own.
//
// The run spends exactly the problem's budget: the last generation (or the initial population,
// if the budget is smaller) is truncated to Problem::remaining() candidates. It stops earlier
// only when Problem::stop_requested() (StopReason::interrupted); it never ends on its own. All
// randomness comes from one std::mt19937_64 seeded with RunOptions::seed, through the fixed
// formulas of ea.cpp rather than std::*_distribution (which differ between standard
// libraries): the same seed gives the same run bit for bit. After every generation the run's
// observer gets the EaState, from which Optimizer::resume goes on bit for bit (checkpoints).
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/run_observer.hpp"

namespace fopid {

// The algorithm's constants. Version 3 of the EA (checkpoint schema /4): an initial population
// of 15 (3 per parameter), an archive twice the population, and restarts at a cost spread of
// 1e-6. Measured on the paper's problem (seeds 1-45, budget 4000; bench/README.md, "A faster
// EA"): the median best cost after 500 evaluations fell from 12.47 to 12.34 (seeds 1-15), and
// 31 of the 45 runs end in the best known basin (12.32467) instead of 23; most others end at
// 12.32650 (Kd = 9.99), a basin that a converged population cannot leave. Version 2 had 4 per
// parameter, an archive as large as the population and no restarts; version 1 had 8 per
// parameter and an edge probability of 0.25. RunOptions::population, when > 0, replaces the
// initial population size.
struct EaSettings {
  std::size_t population_per_parameter = 3;   // initial population = this * kParameterCount
  std::size_t final_population = 4;           // population size when the budget is spent, >= 4
  std::size_t memory_size = 6;                // entries of the F and CR success history, >= 1
  double archive_rate = 2.0;                  // archive capacity = rate * population size
  double pbest_fraction = 0.11;               // pbest from the best max(2, p*N) members
  double edge_probability = 0.5;              // repair onto the violated bound, in [0, 1]
  double restart_tolerance = 1e-6;            // restart at a cost spread <= this * |best|; 0: never
};

// The whole state of a run between two generations. A checkpoint that stores these fields
// (the engine through its standard text form) and the problem's counters resumes the run bit
// for bit by calling ea_step again.
struct EaState final : SearchState {
  std::int64_t generation = 0;              // batches evaluated so far; 0: none yet
  std::size_t initial_population_size = 0;  // N at generation 0, the start of the reduction
  std::vector<ParameterVector> population;  // inside the bounds
  std::vector<double> costs;                // costs[i] of population[i]; empty before batch 0
  std::vector<ParameterVector> archive;     // parents replaced by strictly better trials
  std::vector<double> memory_F;             // success history of the scale factor, in (0, 1]
  std::vector<double> memory_CR;            // success history of the crossover rate, in [0, 1]
  std::size_t memory_position = 0;          // the memory entry that the next update overwrites
  std::int64_t restart_evaluation = 0;      // evaluations before the population was drawn
  std::mt19937_64 engine;
};

// The state before generation 0: the initial population drawn, nothing evaluated.
EaState ea_initial_state(const Bounds& bounds, const RunOptions& options,
                         const EaSettings& settings);

// "" if `state` can continue a run on a problem with these bounds that has done `evaluations`
// of its `budget` evaluations (the state was saved after a generation), otherwise what is
// wrong with it, e.g. "costs has 3 entries for a population of 40". For checkpoints, which a
// user could edit: a state that passes cannot make ea_step loop forever or index out of range.
std::string ea_state_problem(const EaState& state, const Bounds& bounds, std::int64_t evaluations,
                             std::int64_t budget, const EaSettings& settings);

// Evaluates the next generation as one batch (at most problem.remaining() candidates) and
// returns its statistics. Throws std::logic_error if the budget is already spent; whatever
// Problem::evaluate throws passes through (the state is then not to be stepped again).
GenerationStats ea_step(EaState& state, Problem& problem, const EaSettings& settings);

class EvolutionaryOptimizer final : public Optimizer {
 public:
  explicit EvolutionaryOptimizer(EaSettings settings = {}) : settings_(settings) {}
  std::string name() const override { return "ea"; }
  // RunOptions::population, or population_per_parameter * kParameterCount (15).
  std::int64_t population(const RunOptions& options, const Bounds& bounds) const override;
  // From an EaState: Optimizer::resume also throws std::logic_error if the state is not an
  // EaState, does not fit the problem (ea_state_problem) or its generation count differs from
  // the snapshot's statistics.
  bool can_resume() const override { return true; }

 private:
  SearchEnd search(Problem& problem, const RunOptions& options, GenerationLog& log) override;
  SearchEnd resume_search(Problem& problem, const RunOptions& options, const SearchState& state,
                          GenerationLog& log) override;
  // ea_step until the budget is spent or a stop is requested, every state reported to `log`.
  SearchEnd run_generations(Problem& problem, EaState state, GenerationLog& log) const;

  EaSettings settings_;
};

}  // namespace fopid
