#pragma once
// A Problem with more than one objective per candidate, for a multi-objective optimiser
// (NSGA-II, "nsga2" in optimizers/pagmo.hpp), e.g. the tracking cost and the control effort.
//
// The shape: Problem::evaluate still returns one cost per candidate, the first objective, so that
// the budget, the best point and the history mean what they mean for every other optimiser;
// after every batch the subclass also has all its objectives. A single-objective optimiser run
// on such a problem minimises the first objective only; nsga2 minimises them all.
#include <cstddef>
#include <span>

#include "fopid/tuning/problem.hpp"

namespace fopid {

class MultiObjectiveProblem : public Problem {
 public:
  using Problem::Problem;

  // The objectives each candidate has, >= 2; constant for the problem's life.
  virtual std::size_t objective_count() const = 0;
  // The objectives of every candidate of the batch Problem::evaluate evaluated last, row by row:
  // objective k of candidate i at [i * objective_count() + k], objective 0 being the cost that
  // evaluate returned for it. Every value is finite. Empty before the first batch.
  virtual std::span<const double> last_batch_objectives() const = 0;
};

}  // namespace fopid
