#pragma once
// The baseline every optimiser has to beat, registered as "random": points uniform in the box.
//
// Evaluation k (0-based) of the run is RunOptions::start_point for k = 0, and otherwise the point
// whose coordinate j is lower_j + u (upper_j - lower_j), u = CounterKey(seed).then(k).then(j)
// .uniform() (counter_random.hpp): a pure function of the seed and k, so the points do not depend
// on the batch size or anything else. The points go to Problem::evaluate in batches of the
// population (RunOptions::population, or 40), the last one cut to the remaining budget: the
// budget is spent exactly. A stop request ends the run before the next batch. Every batch is one
// generation for the observer. The run keeps no state but the problem's, but the checkpoint
// schema holds only the EA's state, so it is not resumed (a cut run is run again on resume).
#include <cstdint>
#include <string>

#include "fopid/support/counter_random.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

// The point of the box whose coordinate j is lower_j + key.then(j).uniform() (upper_j - lower_j)
// (never above upper_j after rounding): how every optimiser here draws a uniform point from a key.
ParameterVector uniform_point(const Bounds& bounds, const CounterKey& key);

class RandomSearch final : public Optimizer {
 public:
  static constexpr std::int64_t kDefaultBatch = 40;

  std::string name() const override { return "random"; }
  // RunOptions::population, or kDefaultBatch: the size of every batch but the last.
  std::int64_t population(const RunOptions& options, const Bounds& bounds) const override;

  // Evaluation `index` (0-based) of a run with this seed, for index >= 1 (0 is the start point):
  // uniform_point(bounds, CounterKey(seed).then(index)).
  static ParameterVector point(const Bounds& bounds, std::uint64_t seed, std::int64_t index);

 private:
  SearchEnd search(Problem& problem, const RunOptions& options, GenerationLog& log) override;
};

}  // namespace fopid
