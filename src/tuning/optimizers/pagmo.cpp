// The only file that sees pagmo.
#include "fopid/tuning/optimizers/pagmo.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <stdexcept>
#include <utility>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include "fopid/support/counter_random.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/multi_objective_problem.hpp"
#include "fopid/tuning/optimizers/random_search.hpp"

namespace fopid {
namespace {

using pagmo::vector_double;

// The words that set apart the random streams of a run (CounterKey(seed).then(word)...).
constexpr std::uint64_t kPopulationWord = 1;  // the points of an initial population
constexpr std::uint64_t kAlgorithmWord = 2;   // pagmo's algorithm seed
constexpr std::uint64_t kPagmoPopulationWord = 3;  // pagmo's population seed (its ids)

// What unwinds pagmo's evolve when the budget is spent or a stop was requested in a generation.
struct Abort {};

unsigned pagmo_seed(std::uint64_t seed, std::uint64_t word, std::int64_t restart) {
  return static_cast<unsigned>(
      CounterKey(seed).then(word).then(static_cast<std::uint64_t>(restart)).bits() >> 32);
}

// The one way from pagmo to the Problem: batches (ours, the bfe's, a rehearsed generation's) and
// lone points, each cut to the remaining budget; a stop request or a spent budget before a batch
// throws Abort. It also rehearses a generation: in `record` mode every point asked for is kept
// and answered with a stand-in; in `serve` mode the points asked for are answered in order from
// the batch evaluated for them.
class Evaluator {
 public:
  // `twice`: the cost is handed to pagmo as two equal objectives (pagmo's nsga2 refuses one;
  // with two equal objectives, non-domination is the order of the cost).
  Evaluator(Problem& problem, const MultiObjectiveProblem* multi, bool twice)
      : problem_(problem), multi_(multi), twice_(twice) {}

  std::size_t objectives() const {
    return multi_ != nullptr ? multi_->objective_count() : twice_ ? 2 : 1;
  }

  // The fitness of the first min(points.size(), remaining) points, evaluated as one batch.
  std::vector<vector_double> evaluate(std::span<const ParameterVector> points) {
    if (problem_.remaining() == 0 || problem_.stop_requested()) throw Abort{};
    const auto count = static_cast<std::size_t>(
        std::min<std::int64_t>(static_cast<std::int64_t>(points.size()), problem_.remaining()));
    std::vector<double> costs(count);
    problem_.evaluate(points.first(count), costs);
    generation_costs_.insert(generation_costs_.end(), costs.begin(), costs.end());
    std::vector<vector_double> fitness(count);
    const std::size_t width = objectives();
    for (std::size_t i = 0; i < count; ++i) {
      if (multi_ == nullptr) {
        fitness[i] = vector_double(width, costs[i]);
      } else {
        const std::span<const double> row = multi_->last_batch_objectives().subspan(i * width, width);
        fitness[i].assign(row.begin(), row.end());
      }
    }
    return fitness;
  }

  // pagmo's one point.
  vector_double fitness(const vector_double& x) {
    const ParameterVector point = to_point(x);
    if (mode_ == Mode::record) {
      recorded_.push_back(point);
      return vector_double(objectives(), 0.0);  // a stand-in: the rehearsal's choices are dropped
    }
    if (mode_ == Mode::serve && next_ < served_.size()) {
      if (point == recorded_[next_]) return served_[next_++];
      // Not the rehearsed point: the rehearsal is no guide any more for this generation.
      mode_ = Mode::direct;
    } else if (mode_ == Mode::serve && served_.size() < recorded_.size()) {
      throw Abort{};  // the rehearsed batch was cut at the budget: the run ends here
    }
    ++unbatched_;
    return evaluate(std::span<const ParameterVector>(&point, 1)).front();
  }

  // pagmo's bfe: the points one after the other in `flat`.
  vector_double batch(const vector_double& flat) {
    std::vector<ParameterVector> points(flat.size() / kParameterCount);
    for (std::size_t i = 0; i < points.size(); ++i) {
      points[i] = to_point(vector_double(flat.begin() + static_cast<std::ptrdiff_t>(i * kParameterCount),
                                         flat.begin() + static_cast<std::ptrdiff_t>((i + 1) * kParameterCount)));
    }
    const std::vector<vector_double> fitness = evaluate(points);
    if (fitness.size() < points.size()) throw Abort{};
    vector_double out;
    for (const vector_double& f : fitness) out.insert(out.end(), f.begin(), f.end());
    return out;
  }

  void record() {
    mode_ = Mode::record;
    recorded_.clear();
  }
  std::vector<ParameterVector> recorded() const { return recorded_; }
  void serve(std::vector<vector_double> fitness) {
    mode_ = Mode::serve;
    served_ = std::move(fitness);
    next_ = 0;
  }
  void direct() { mode_ = Mode::direct; }

  std::vector<double> take_generation_costs() { return std::exchange(generation_costs_, {}); }
  std::int64_t unbatched() const { return unbatched_; }

 private:
  enum class Mode { direct, record, serve };

  // pagmo keeps its points inside the bounds; the clamp only mends a rounding step outside.
  ParameterVector to_point(const vector_double& x) const {
    if (x.size() != kParameterCount) {
      throw std::logic_error("pagmo passed " + std::to_string(x.size()) + " parameters");
    }
    ParameterVector point{};
    std::copy(x.begin(), x.end(), point.begin());
    return problem_.bounds().clamp(point);
  }

  Problem& problem_;
  const MultiObjectiveProblem* multi_;
  bool twice_;
  Mode mode_ = Mode::direct;
  std::vector<ParameterVector> recorded_;
  std::vector<vector_double> served_;
  std::size_t next_ = 0;
  std::vector<double> generation_costs_;
  std::int64_t unbatched_ = 0;
};

// pagmo's user-defined problem: the box and the Evaluator (default-constructible, as pagmo
// requires; copies share the Evaluator).
struct PagmoProblem {
  Evaluator* evaluator = nullptr;
  std::pair<vector_double, vector_double> box;

  vector_double fitness(const vector_double& x) const { return evaluator->fitness(x); }
  std::pair<vector_double, vector_double> get_bounds() const { return box; }
  vector_double::size_type get_nobj() const { return evaluator->objectives(); }
  std::string get_name() const { return "fopid::Problem"; }
};

// pagmo's user-defined batch fitness evaluator: the whole batch to Problem::evaluate.
struct PagmoBatch {
  Evaluator* evaluator = nullptr;

  vector_double operator()(const pagmo::problem&, const vector_double& flat) const {
    return evaluator->batch(flat);
  }
  std::string get_name() const { return "fopid::Problem::evaluate"; }
};

bool has_bfe(PagmoAlgorithm algorithm) {
  return algorithm == PagmoAlgorithm::pso || algorithm == PagmoAlgorithm::gaco ||
         algorithm == PagmoAlgorithm::nsga2;
}

// pagmo's tolerances of the algorithms that have them (their defaults).
constexpr double kFtol = 1e-6;
constexpr double kXtol = 1e-6;

pagmo::algorithm make_algorithm(PagmoAlgorithm algorithm, unsigned seed, std::size_t size,
                                Evaluator& evaluator) {
  const pagmo::bfe batch{PagmoBatch{&evaluator}};
  constexpr bool memory = true;  // one generation a call, as one uninterrupted run
  switch (algorithm) {
    case PagmoAlgorithm::cmaes:
      // force_bounds: every point is clamped into the box before evaluation.
      return pagmo::algorithm{
          pagmo::cmaes(1u, -1, -1, -1, -1, 0.5, kFtol, kXtol, memory, true, seed)};
    case PagmoAlgorithm::xnes:
      return pagmo::algorithm{pagmo::xnes(1u, -1, -1, -1, -1, kFtol, kXtol, memory, true, seed)};
    case PagmoAlgorithm::pso: {
      pagmo::pso_gen pso(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, memory, seed);
      pso.set_bfe(batch);
      return pagmo::algorithm{pso};
    }
    case PagmoAlgorithm::sade:
      return pagmo::algorithm{pagmo::sade(1u, 2u, 1u, kFtol, kXtol, memory, seed)};
    case PagmoAlgorithm::de1220:
      return pagmo::algorithm{pagmo::de1220(1u, pagmo::de1220_statics<void>::allowed_variants, 1u,
                                            kFtol, kXtol, memory, seed)};
    case PagmoAlgorithm::gaco: {
      const auto kernel = static_cast<unsigned>(std::min<std::size_t>(size, 63));
      pagmo::gaco gaco(1u, kernel, 1.0, 0.0, 0.01, 1u, 7u, 100000u, 100000u, 0.0, memory, seed);
      gaco.set_bfe(batch);
      return pagmo::algorithm{gaco};
    }
    case PagmoAlgorithm::nsga2: {
      pagmo::nsga2 nsga2(1u, 0.95, 10.0, 0.01, 50.0, seed);
      nsga2.set_bfe(batch);
      return pagmo::algorithm{nsga2};
    }
  }
  throw std::logic_error("make_algorithm: unknown PagmoAlgorithm");
}

// A population's points: restart 0 starts from RunOptions::start_point; the rest are uniform in
// the box, from keys of the seed, the restart and the point (so independent of anything else).
std::vector<ParameterVector> initial_points(const Bounds& bounds, const RunOptions& options,
                                            std::int64_t restart, std::size_t size) {
  std::vector<ParameterVector> points;
  if (restart == 0) points.push_back(options.start_point(bounds));
  const CounterKey key =
      CounterKey(options.seed).then(kPopulationWord).then(static_cast<std::uint64_t>(restart));
  for (std::uint64_t i = points.size(); points.size() < size; ++i) {
    points.push_back(uniform_point(bounds, key.then(i)));
  }
  return points;
}

vector_double to_pagmo(const ParameterVector& p) { return vector_double(p.begin(), p.end()); }

// One run: the population and the algorithm of its current start (0, then each restart).
class PagmoRun {
 public:
  PagmoRun(PagmoAlgorithm algorithm, Problem& problem, const RunOptions& options,
           std::size_t size)
      : algorithm_(algorithm),
        problem_(problem),
        options_(options),
        size_(size),
        evaluator_(problem, nsga2() ? dynamic_cast<const MultiObjectiveProblem*>(&problem) : nullptr,
                   nsga2()) {
    const Bounds& b = problem.bounds();
    vector_double upper = to_pagmo(b.upper);
    if (nsga2()) {
      // pagmo's nsga2 refuses a fixed parameter (lower == upper): its box is widened by a
      // rounding's width there, and every point it proposes is clamped back (Evaluator).
      for (std::size_t j = 0; j < kParameterCount; ++j) {
        if (b.lower[j] == b.upper[j]) upper[j] = b.upper[j] + std::max(1e-12, std::abs(b.upper[j]) * 1e-12);
      }
    }
    pagmo_problem_ = {&evaluator_, {to_pagmo(b.lower), upper}};
  }

  bool nsga2() const { return algorithm_ == PagmoAlgorithm::nsga2; }
  Evaluator& evaluator() { return evaluator_; }
  std::int64_t restarts() const { return restarts_; }

  // Generation 0 of start `restart_`: the population drawn and evaluated, a fresh algorithm.
  void start() {
    const std::vector<ParameterVector> points =
        initial_points(problem_.bounds(), options_, restarts_, size_);
    const std::vector<vector_double> fitness = evaluator_.evaluate(points);
    population_.emplace(pagmo::problem{pagmo_problem_}, 0u,
                        pagmo_seed(options_.seed, kPagmoPopulationWord, restarts_));
    for (std::size_t i = 0; i < fitness.size(); ++i) {
      population_->push_back(to_pagmo(points[i]), fitness[i]);
    }
    algorithm_object_.emplace(make_algorithm(
        algorithm_, pagmo_seed(options_.seed, kAlgorithmWord, restarts_), size_, evaluator_));
  }

  // One generation; if it ends on the algorithm's own test without an evaluation, a restart
  // (whose initial population is then the generation).
  void next_generation() {
    const std::int64_t before = problem_.evaluations();
    if (has_bfe(algorithm_)) {
      *population_ = algorithm_object_->evolve(*population_);
    } else {
      rehearsed_generation();
    }
    if (problem_.evaluations() == before) {
      ++restarts_;
      start();
    }
  }

 private:
  // The generation played first on copies with stand-in costs gives its points; evaluated as
  // one batch, they answer the real generation.
  void rehearsed_generation() {
    evaluator_.record();
    {
      pagmo::algorithm rehearsal = *algorithm_object_;
      rehearsal.evolve(*population_);  // evolve takes the population by value: ours is unchanged
    }
    const std::vector<ParameterVector> points = evaluator_.recorded();
    evaluator_.direct();
    if (points.empty()) return;  // the algorithm's own stopping test: nothing to evaluate
    evaluator_.serve(evaluator_.evaluate(points));
    *population_ = algorithm_object_->evolve(*population_);
    evaluator_.direct();
  }

  PagmoAlgorithm algorithm_;
  Problem& problem_;
  const RunOptions& options_;
  std::size_t size_;
  Evaluator evaluator_;
  PagmoProblem pagmo_problem_;
  std::optional<pagmo::population> population_;
  std::optional<pagmo::algorithm> algorithm_object_;
  std::int64_t restarts_ = 0;
};

struct PagmoName {
  PagmoAlgorithm algorithm;
  const char* name;
  std::int64_t default_population;
};

constexpr PagmoName kPagmoNames[] = {
    {PagmoAlgorithm::cmaes, "cmaes", 8},  {PagmoAlgorithm::xnes, "xnes", 8},
    {PagmoAlgorithm::pso, "pso", 20},     {PagmoAlgorithm::sade, "sade", 20},
    {PagmoAlgorithm::de1220, "de1220", 20}, {PagmoAlgorithm::gaco, "gaco", 40},
    {PagmoAlgorithm::nsga2, "nsga2", 40},
};

const PagmoName& entry_of(PagmoAlgorithm algorithm) {
  for (const PagmoName& entry : kPagmoNames) {
    if (entry.algorithm == algorithm) return entry;
  }
  throw std::logic_error("PagmoOptimizer: unknown PagmoAlgorithm");
}

}  // namespace

const std::vector<std::string>& pagmo_optimizer_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const PagmoName& entry : kPagmoNames) out.emplace_back(entry.name);
    return out;
  }();
  return names;
}

std::string PagmoOptimizer::name() const { return entry_of(algorithm_).name; }

std::int64_t PagmoOptimizer::population(const RunOptions& options, const Bounds&) const {
  return options.population > 0 ? options.population : entry_of(algorithm_).default_population;
}

void PagmoOptimizer::check_options(const RunOptions& options, const Bounds& bounds) const {
  const std::int64_t size = population(options, bounds);
  std::string rule;
  switch (algorithm_) {
    case PagmoAlgorithm::cmaes:
    case PagmoAlgorithm::xnes:
      if (size < 5) rule = "needs at least 5";
      break;
    case PagmoAlgorithm::sade:
    case PagmoAlgorithm::de1220:
      if (size < 7) rule = "needs at least 7";
      break;
    case PagmoAlgorithm::pso:
    case PagmoAlgorithm::gaco:
      break;  // RunOptions' own minimum, 4, is enough
    case PagmoAlgorithm::nsga2:
      if (size < 8 || size % 4 != 0) rule = "needs a multiple of 4 of at least 8";
      break;
  }
  if (!rule.empty()) {
    throw InputError("RunOptions::population = " + std::to_string(size) + ": " + name() + " " +
                     rule);
  }
}

SearchEnd PagmoOptimizer::search(Problem& problem, const RunOptions& options, GenerationLog& log) {
  PagmoRun run(algorithm_, problem, options,
               static_cast<std::size_t>(population(options, problem.bounds())));
  std::int64_t generation = 0;
  const auto log_generation = [&] {
    std::vector<double> costs = run.evaluator().take_generation_costs();
    if (!costs.empty()) log.add(generation_stats(generation++, problem, std::move(costs)), nullptr);
  };
  try {
    if (problem.remaining() > 0 && !problem.stop_requested()) {
      run.start();
      log_generation();
    }
    while (problem.remaining() > 0 && !problem.stop_requested()) {
      run.next_generation();
      log_generation();
    }
  } catch (const Abort&) {
    log_generation();  // the generation cut at the budget or a stop request
  }
  SearchEnd end;
  end.details = {{"restarts", run.restarts()}, {"unbatched", run.evaluator().unbatched()}};
  return end;
}

}  // namespace fopid
