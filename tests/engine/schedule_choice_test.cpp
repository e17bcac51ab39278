// The choice between one thread and all of them for a batch (src/engine/schedule_choice.cpp), on
// made-up timings: each way measured first, the cheaper taken, the other retried after 8, 16, 32
// ... batches while it stays dearer, and taken again once it is cheaper; sizes kept apart.
#include <gtest/gtest.h>

#include <vector>

#include "engine/schedule_choice.hpp"

namespace fopid {
namespace {

// Runs `batches` batches of `items` items whose wall time is `serial_s` on one thread and
// `parallel_s` on all; returns the ways taken (true: all threads).
std::vector<bool> run(ScheduleChoice& choice, std::size_t items, int batches, double serial_s, double parallel_s) {
  std::vector<bool> ways;
  for (int i = 0; i < batches; ++i) {
    const bool parallel = choice.parallel(items);
    choice.record(items, parallel, parallel ? parallel_s : serial_s, 1.0);
    ways.push_back(parallel);
  }
  return ways;
}

TEST(ScheduleChoice, MeasuresBothWaysThenTakesTheCheaperAndRetriesTheOtherEverLessOften) {
  ScheduleChoice choice;
  // A busy machine: one thread 2.8 ms, all threads 4.2 ms.
  const std::vector<bool> ways = run(choice, 5, 3 + 8 + 16 + 32 + 1, 2.8e-3, 4.2e-3);
  // All threads twice (the first also starts them), then one thread.
  EXPECT_EQ(std::vector<bool>(ways.begin(), ways.begin() + 3), (std::vector<bool>{true, true, false}));
  // Then one thread, but for a retry of all threads at the 8th batch, the 16th after it, the 32nd.
  std::vector<int> retries;
  for (std::size_t i = 3; i < ways.size(); ++i) {
    if (ways[i]) retries.push_back(static_cast<int>(i));
  }
  EXPECT_EQ(retries, (std::vector<int>{3 + 7, 3 + 8 + 15, 3 + 8 + 16 + 31}));
}

TEST(ScheduleChoice, FollowsAChangeOfLoad) {
  ScheduleChoice choice;
  run(choice, 5, 40, 2.8e-3, 4.2e-3);  // busy: one thread
  // Quiet again: all threads take 1.6 ms. The next retry finds it: all threads from then on.
  const std::vector<bool> quiet = run(choice, 5, 400, 2.8e-3, 1.6e-3);
  EXPECT_TRUE(quiet.back());
  int parallel_in_last_100 = 0;
  for (std::size_t i = quiet.size() - 100; i < quiet.size(); ++i) parallel_in_last_100 += quiet[i] ? 1 : 0;
  EXPECT_GE(parallel_in_last_100, 85);  // all threads but for the retries of one thread
}

TEST(ScheduleChoice, BatchSizesAreMeasuredApart) {
  ScheduleChoice choice;
  run(choice, 5, 20, 2.8e-3, 4.2e-3);  // lone candidates: one thread pays
  // Batches of 75 items (15 candidates) have not been measured: all threads first.
  EXPECT_TRUE(choice.parallel(75));
  EXPECT_FALSE(choice.parallel(5) && choice.parallel(6) && choice.parallel(7));
}

}  // namespace
}  // namespace fopid
