#pragma once
// A batch of independent work items, as an evaluator (batch_evaluator.hpp) runs it.
//
// A batch is cut into items 0 … item_count()−1 that can run in any order and on any thread or
// process: each item computes its own slice of the batch's results and touches nothing else, so
// the results do not depend on who ran which item or when. For an evaluator over several
// processes, a batch describes itself as numbers (description(): e.g. the candidates'
// parameters) from which a WorkSource on another process rebuilds the same batch, and each
// item's results travel as numbers (write_result / read_result), bit for bit.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace fopid {

class WorkBatch {
 public:
  virtual ~WorkBatch() = default;

  virtual std::size_t item_count() const = 0;
  // A relative estimate of an item's run time (e.g. samples × candidates): evaluators start the
  // longest items first, so that no thread or rank is left with a long one at the end.
  virtual double estimated_cost(std::size_t item) const = 0;
  // Computes item `item` and keeps its results. Distinct items may run at the same time on
  // different threads. May throw (InputError for bad options).
  virtual void run(std::size_t item) = 0;

  // How many numbers an item's results take once run(item) ran on this process, and their
  // transport: write_result after run(item) on one process, read_result of those numbers into
  // the same item of the same batch on another, and the results are as if run(item) had run
  // there. (The size may depend on the run, e.g. a history's length: the evaluator carries it.)
  virtual std::size_t result_size(std::size_t item) const = 0;
  virtual void write_result(std::size_t item, std::span<double> out) const = 0;
  virtual void read_result(std::size_t item, std::span<const double> in) = 0;

  // The numbers a WorkSource needs to rebuild this batch on another process.
  virtual std::vector<double> description() const = 0;

  // True once the batch wants no more items run (e.g. its job was asked to stop): an evaluator
  // then hands out no more, and waits only for the items already running. The items not run
  // keep no results, which the batch must allow for. Never true for a tuning problem's batches.
  virtual bool cancelled() const { return false; }
};

// What builds, on another process, the batch that description() described: the problem that
// both processes built from the same command line.
class WorkSource {
 public:
  virtual ~WorkSource() = default;
  // Throws std::invalid_argument if `description` cannot be one of this source's batches.
  virtual std::unique_ptr<WorkBatch> rebuild(std::span<const double> description) const = 0;
};

}  // namespace fopid
