#pragma once
// The evaluator behind TuningProblem's batch: it runs every item of a WorkBatch
// (work_batch.hpp), on the threads of this process or spread over MPI ranks (mpi_evaluator.hpp).
//
// Whatever the evaluator, every item runs exactly once and writes its own results, so a batch's
// results are the same bit for bit for any thread or rank count. The optimisers, a study and
// `eval` see only TuningProblem, never which evaluator it has.
#include <memory>
#include <string>
#include <vector>

#include "fopid/engine/work_batch.hpp"

namespace fopid {

// More threads than this are refused: far more than any machine has cores, and OpenMP crashes
// when asked for millions.
inline constexpr int kMaxThreads = 1024;

// The one rule for a thread count of the library: `requested` in [0, kMaxThreads], where 0
// means one thread per core (std::thread::hardware_concurrency(), at least 1, at most
// kMaxThreads). Returns the count to run with, in [1, kMaxThreads]. Throws InputError naming
// `field`, e.g. "TuneJob::threads = -1: must be in [0, 1024] (0: all cores)".
int resolve_thread_count(int requested, const std::string& field);

class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  // Runs every item of `batch`; rethrows the first exception an item threw once the rest are
  // done.
  virtual void run(WorkBatch& batch) = 0;
  virtual int threads() const = 0;  // this process's threads, in [1, kMaxThreads]
  virtual int ranks() const = 0;    // processes that evaluate, >= 1
};

// Item indices by decreasing estimated cost (ties in index order): the order every evaluator
// hands items out in.
std::vector<std::size_t> longest_first(const WorkBatch& batch);

// The items of `batch` at `items`, on `threads` OpenMP threads with a dynamic schedule; rethrows
// the first exception an item threw once all threads are done.
void run_items(WorkBatch& batch, const std::vector<std::size_t>& items, int threads);

class ScheduleChoice;  // engine/schedule_choice.hpp (internal)

// Every item on this process's OpenMP threads, longest first. A batch runs on all of them or on
// one, whichever has been the faster lately for batches of its size (schedule_choice.hpp): on a
// machine shared with busy processes, splitting a small batch costs more than it saves. The
// results are the same either way, bit for bit.
class ThreadEvaluator final : public BatchEvaluator {
 public:
  // `threads` as resolve_thread_count takes it (0: one per core); throws its InputError.
  explicit ThreadEvaluator(int threads);
  ~ThreadEvaluator() override;
  void run(WorkBatch& batch) override;
  int threads() const override { return threads_; }
  int ranks() const override { return 1; }

 private:
  int threads_;
  std::unique_ptr<ScheduleChoice> schedule_;
};

}  // namespace fopid
