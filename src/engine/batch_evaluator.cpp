#include "fopid/engine/batch_evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <thread>

#include "engine/parallel_for.hpp"
#include "engine/schedule_choice.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {

int resolve_thread_count(int requested, const std::string& field) {
  if (requested < 0 || requested > kMaxThreads) {
    throw InputError(field + " = " + std::to_string(requested) + ": must be in [0, " +
                     std::to_string(kMaxThreads) + "] (0: all cores)");
  }
  if (requested > 0) return requested;
  const auto cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::min(cores, kMaxThreads);
}

std::vector<std::size_t> longest_first(const WorkBatch& batch) {
  std::vector<std::size_t> order(batch.item_count());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return batch.estimated_cost(a) > batch.estimated_cost(b);
  });
  return order;
}

void run_items(WorkBatch& batch, const std::vector<std::size_t>& items, int threads) {
  parallel_for(items.size(), threads, [&](std::size_t i) { batch.run(items[i]); });
}

ThreadEvaluator::ThreadEvaluator(int threads)
    : threads_(resolve_thread_count(threads, "ThreadEvaluator::threads")),
      schedule_(std::make_unique<ScheduleChoice>()) {}

ThreadEvaluator::~ThreadEvaluator() = default;

void ThreadEvaluator::run(WorkBatch& batch) {
  const std::vector<std::size_t> order = longest_first(batch);
  if (threads_ == 1 || order.size() < 2) {
    run_items(batch, order, 1);
    return;
  }
  double work = 0.0;
  for (const std::size_t item : order) work += batch.estimated_cost(item);
  const bool parallel = schedule_->parallel(order.size());
  const auto start = std::chrono::steady_clock::now();
  run_items(batch, order, parallel ? threads_ : 1);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  schedule_->record(order.size(), parallel, seconds, work);
}

}  // namespace fopid
