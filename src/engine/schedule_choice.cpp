#include "engine/schedule_choice.hpp"

#include <algorithm>
#include <bit>

namespace fopid {

namespace {

constexpr double kWeightOfTheLatest = 0.25;

}  // namespace

std::size_t ScheduleChoice::size_class(std::size_t items) {
  return std::min<std::size_t>(std::bit_width(items) - 1, kSizeClasses - 1);  // 1 → 0, 2-3 → 1, ...
}

bool ScheduleChoice::parallel(std::size_t items) {
  const std::lock_guard<std::mutex> lock(mutex_);
  SizeClass& c = classes_[size_class(items)];
  // Each way is measured before the times are compared: all threads first, twice (the first
  // batch also starts the threads, and is not counted), then one thread.
  if (c.batches[1] < 2) return true;
  if (c.batches[0] < 1) return false;
  const bool cheaper_parallel = c.seconds_per_work[1] <= c.seconds_per_work[0];
  if (--c.until_retry > 0) return cheaper_parallel;
  return !cheaper_parallel;  // the other way, to see whether the load changed
}

void ScheduleChoice::record(std::size_t items, bool parallel, double seconds, double work) {
  if (!(work > 0.0) || !(seconds >= 0.0)) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  SizeClass& c = classes_[size_class(items)];
  const std::size_t way = parallel ? 1 : 0;
  const int measured = c.batches[way]++;
  if (parallel && measured == 0) return;  // the threads' start
  double& mean = c.seconds_per_work[way];
  const double rate = seconds / work;
  const bool first = measured == (parallel ? 1 : 0);
  const bool retry = c.until_retry <= 0;  // of the way not taken, whose mean is old: replaced
  mean = first || retry ? rate : (1.0 - kWeightOfTheLatest) * mean + kWeightOfTheLatest * rate;
  if (!retry) return;
  // After a retry of the way not taken: if it is still the dearer, the next waits twice as long.
  const bool now_cheaper = (c.seconds_per_work[1] <= c.seconds_per_work[0]) == parallel;
  c.retry_interval = now_cheaper ? kFirstRetry : std::min(2 * c.retry_interval, kLongestRetry);
  c.until_retry = c.retry_interval;
}

}  // namespace fopid
