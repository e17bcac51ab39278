#include "fopid/tuning/optimizers/random_search.hpp"

#include <algorithm>
#include <vector>


namespace fopid {

std::int64_t RandomSearch::population(const RunOptions& options, const Bounds&) const {
  return options.population > 0 ? options.population : kDefaultBatch;
}

ParameterVector uniform_point(const Bounds& bounds, const CounterKey& key) {
  ParameterVector p{};
  for (std::size_t j = 0; j < kParameterCount; ++j) {
    const double span = bounds.upper[j] - bounds.lower[j];
    p[j] = std::min(bounds.lower[j] + key.then(j).uniform() * span, bounds.upper[j]);
  }
  return p;
}

ParameterVector RandomSearch::point(const Bounds& bounds, std::uint64_t seed, std::int64_t index) {
  return uniform_point(bounds, CounterKey(seed).then(static_cast<std::uint64_t>(index)));
}

SearchEnd RandomSearch::search(Problem& problem, const RunOptions& options, GenerationLog& log) {
  const std::int64_t batch = population(options, problem.bounds());
  std::int64_t generation = 0;
  while (problem.remaining() > 0 && !problem.stop_requested()) {
    const std::int64_t first = problem.evaluations();
    const std::int64_t count = std::min(batch, problem.remaining());
    std::vector<ParameterVector> points(static_cast<std::size_t>(count));
    for (std::int64_t i = 0; i < count; ++i) {
      const std::int64_t index = first + i;
      points[static_cast<std::size_t>(i)] = index == 0 ? options.start_point(problem.bounds())
                                                       : point(problem.bounds(), options.seed, index);
    }
    std::vector<double> costs(points.size());
    problem.evaluate(points, costs);
    log.add(generation_stats(generation++, problem, std::move(costs)), nullptr);
  }
  return {};  // the budget is spent or a stop was requested
}

}  // namespace fopid
