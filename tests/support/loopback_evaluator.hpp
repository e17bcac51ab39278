#pragma once
// What an MPI worker does, within one process: a BatchEvaluator that rebuilds every batch on
// another WorkSource from its description, runs the items there (in reverse order: any order
// gives the same results), and carries each item's results back as numbers, until the batch is
// cancelled.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "fopid/engine/batch_evaluator.hpp"

namespace fopid::testing_support {

class LoopbackEvaluator final : public BatchEvaluator {
 public:
  explicit LoopbackEvaluator(const WorkSource& remote) : remote_(remote) {}
  void run(WorkBatch& batch) override {
    const std::unique_ptr<WorkBatch> there = remote_.rebuild(batch.description());
    ASSERT_EQ(there->item_count(), batch.item_count());
    std::vector<std::size_t> order = longest_first(batch);
    std::reverse(order.begin(), order.end());  // any order gives the same results
    for (std::size_t item : order) {
      if (batch.cancelled()) break;  // as the evaluators do: no more items handed out
      there->run(item);
      std::vector<double> numbers(there->result_size(item));
      there->write_result(item, numbers);
      batch.read_result(item, numbers);
      ++items_;
    }
  }
  int threads() const override { return 1; }
  int ranks() const override { return 2; }
  std::size_t items() const { return items_; }

 private:
  const WorkSource& remote_;
  std::size_t items_ = 0;
};

}  // namespace fopid::testing_support
