#pragma once
// Whether a batch runs on one thread or on all of an evaluator's threads, chosen by what each
// has cost lately (internal; ThreadEvaluator's).
//
// Splitting a batch over threads pays on idle cores, and costs on a shared machine: with a busy
// process beside it, a thread that holds one of a lone candidate's five scenarios is put off its
// core for a scheduler slice (milliseconds, many times the item), and the batch waits for it,
// so two threads took 4.2 s where one took 2.8 s (crs2, budget 2000, bench/busy_competitor.sh).
// So each way's wall time per unit of estimated work is measured (an exponentially weighted
// mean; the first parallel batch, which also starts the threads, is not counted), batch sizes
// apart (batches of 1, 2-3, 4-7, ... items), and the cheaper way is taken; the other is tried
// again now and then (after 8 batches, then twice as many each time it loses again, at most 256;
// the retry's time replaces that way's old mean), so that a change of load is followed, at a cost
// below half a per cent once the choice is settled.
//
// Only the schedule depends on the timings: every item runs once and writes its own results, so
// the results are the same bit for bit whichever way a batch ran (work_batch.hpp).
#include <array>
#include <cstddef>
#include <mutex>

namespace fopid {

class ScheduleChoice {
 public:
  // Whether the next batch of `items` items runs on all threads.
  bool parallel(std::size_t items);
  // What that batch cost: `seconds` of wall time for `work` units of estimated cost (> 0).
  void record(std::size_t items, bool parallel, double seconds, double work);

 private:
  static constexpr std::size_t kSizeClasses = 24;  // batches of up to 2^23 items apart
  static constexpr int kFirstRetry = 8;
  static constexpr int kLongestRetry = 256;
  struct SizeClass {
    std::array<double, 2> seconds_per_work{0.0, 0.0};  // [serial, parallel]
    std::array<int, 2> batches{0, 0};                  // measured so far, each way
    int until_retry = kFirstRetry;  // batches before the way not taken is tried again
    int retry_interval = kFirstRetry;
  };
  static std::size_t size_class(std::size_t items);

  std::mutex mutex_;
  std::array<SizeClass, kSizeClasses> classes_;
};

}  // namespace fopid
