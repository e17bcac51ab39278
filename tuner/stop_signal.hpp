#pragma once
// SIGINT and SIGTERM (and SIGUSR1 under mpirun) turned into a flag while a StopOnSignal lives
// (the previous handlers come back after the outermost one): every command polls it, and stops
// within about a second, keeping what is complete (a tuning run's best point, a validation's
// draws scored so far, a study's finished runs) or, where a part would mislead (a folder of
// figures, simulate's traces), writing nothing.
//
// Nested StopOnSignal objects (tune's figures after its search) share the one flag: a stop
// asked for during the search also stops the figures.
//
// A second signal at least kForceExitAfterSeconds after the first ends the process at once
// (exit status 130, one line on stderr): the way out of a stop that takes too long. Files
// already written stay whole (they are replaced atomically); nothing more is written. A second
// Ctrl-C sooner (a double press) is the same request as the first.
#include <atomic>

namespace fopid::cli {

inline constexpr double kForceExitAfterSeconds = 2.0;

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
