#pragma once
// pagmo2's population-based optimisers behind the Optimizer interface (pagmo 2.18, Debian
// libpagmo-dev; only src/tuning/optimizers/pagmo.cpp sees pagmo):
//   "cmaes"   covariance matrix adaptation evolution strategy (Hansen);
//   "xnes"    exponential natural evolution strategy (Glasmachers et al. 2010);
//   "pso"     particle swarm optimisation, pagmo's pso_gen (generational: the swarm moves at once);
//   "sade"    self-adaptive differential evolution (jDE adaptation, DE/rand/1/exp);
//   "de1220"  pagmo's DE 1220, self-adaptive over 18 DE variants;
//   "gaco"    extended ant colony optimisation (Schlueter et al.);
//   "nsga2"   the non-dominated sorting GA II; single-objective on a Problem (pagmo's nsga2 needs
//             two objectives: it gets the cost twice, so non-domination is the cost's order),
//             multi-objective on a MultiObjectiveProblem (multi_objective_problem.hpp), where it
//             minimises every objective (Problem::evaluate's history is still that of the first).
//             It refuses a fixed parameter, so its box is widened there by 1e-12 (relative) and
//             its points are clamped back onto the fixed value.
//
// Evaluation. Generation 0, the initial population, is ours: RunOptions::start_point first, then
// points uniform in the box from counter_random keys of RunOptions::seed, evaluated as one batch
// and handed to pagmo with their costs. Each later generation is one call of pagmo's evolve with
// gen = 1 and the algorithm's memory on, so that a run is the uninterrupted pagmo run cut into
// generations. pso, gaco and nsga2 evaluate a generation through a bfe of ours, which sends the
// whole batch to Problem::evaluate. cmaes, xnes, sade and de1220 ask for one point at a time, but
// draw every point of a generation before its first cost is known: the generation is first
// played on a copy of the algorithm and population with a stand-in cost, which yields its points;
// these go to Problem::evaluate as one batch; the real generation then takes its costs from them
// (RunResult::details "unbatched" counts the points asked for that the copy did not foresee,
// evaluated alone; 0 in every test).
//
// The budget is spent exactly: a batch larger than Problem::remaining() is cut to it, and the
// run stops there, inside pagmo's generation (the population is not updated with the cut
// generation; the problem's best point and history have every evaluation). A stop request
// (Problem::stop_requested, checked before every batch) ends the run before the next batch.
// cmaes, xnes, sade and de1220 have their own stopping tests (pagmo's ftol and xtol, 1e-6):
// when a generation ends on them without a new evaluation, the run restarts from a fresh
// uniform population (keys of the seed and the restart's number) with a fresh algorithm, so the
// budget is still spent; details "restarts" counts them.
//
// Determinism. Every pagmo seed is set from RunOptions::seed (no clock, no random_device):
// the same seed gives the same run bit for bit with one build and standard library (pagmo draws
// through std:: distributions, whose algorithms differ between standard libraries). These runs
// cannot be resumed: pagmo's population could be saved, but the algorithm's adapted state and its
// random engine are only reachable through Boost serialization of pagmo's own classes, which the
// checkpoint schema does not hold; with --checkpoint the job re-runs a cut pagmo run from its
// start on resume, as it does an NLopt run.
//
// Population (RunOptions::population; 0: the default here): cmaes and xnes 8 (4 + 3 ln 5, CMA-ES's
// default for 5 parameters), pso 20, sade and de1220 20, gaco 40 (its kernel the population, at
// most 63), nsga2 40. pagmo's rules: cmaes and xnes need at least 5, sade and de1220 at least 7,
// pso at least 2, gaco at least 2, nsga2 a multiple of 4 of at least 8 (check_options).
#include <cstdint>
#include <string>
#include <vector>

#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

enum class PagmoAlgorithm { cmaes, xnes, pso, sade, de1220, gaco, nsga2 };

class PagmoOptimizer final : public Optimizer {
 public:
  explicit PagmoOptimizer(PagmoAlgorithm algorithm) : algorithm_(algorithm) {}
  std::string name() const override;  // "cmaes", "xnes", "pso", "sade", "de1220", "gaco", "nsga2"
  std::int64_t population(const RunOptions& options, const Bounds& bounds) const override;
  bool multi_objective() const override { return algorithm_ == PagmoAlgorithm::nsga2; }
  // Throws InputError "RunOptions::population = N: <name> needs ..." for a population pagmo's
  // algorithm refuses.
  void check_options(const RunOptions& options, const Bounds& bounds) const override;

 private:
  // Rethrows whatever Problem::evaluate throws, unchanged.
  SearchEnd search(Problem& problem, const RunOptions& options, GenerationLog& log) override;

  PagmoAlgorithm algorithm_;
};

// The names of the pagmo optimisers, in the registry's order.
const std::vector<std::string>& pagmo_optimizer_names();

}  // namespace fopid
