#pragma once
// SIGINT and SIGTERM (and SIGUSR1 under mpirun) turned into a flag while a StopOnSignal lives
// (the previous handlers come back after it), for commands that stop cleanly and leave no partial
// output (`plot`, `simulate`) or keep what finished (`study`). One at a time.
#include <atomic>

namespace fopid::cli {

class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  const std::atomic<bool>& flag() const;
  bool requested() const { return flag().load(); }
};

// The exit status of a command stopped by SIGINT: 128 + 2.
inline constexpr int kInterruptedStatus = 130;

}  // namespace fopid::cli
