#include "stop_signal.hpp"

#include <csignal>
#include <ctime>
#include <unistd.h>

#include "mpi_startup.hpp"

namespace fopid::cli {

namespace {

std::atomic<bool> stop{false};
std::atomic<long long> first_signal_ns{0};  // CLOCK_MONOTONIC, of the signal that set `stop`
int depth = 0;                              // StopOnSignal objects alive (main thread only)
void (*previous_int)(int) = SIG_DFL;
void (*previous_term)(int) = SIG_DFL;
void (*previous_usr1)(int) = SIG_DFL;

long long monotonic_ns() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  return static_cast<long long>(now.tv_sec) * 1'000'000'000LL + now.tv_nsec;
}

extern "C" void on_signal(int signal_number) {
  const long long now = monotonic_ns();
  if (stop.load()) {
    if (static_cast<double>(now - first_signal_ns.load()) < kForceExitAfterSeconds * 1e9) return;
    static const char line[] = "\nfopid_tune: stopped at once (a second signal): nothing more is written\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, line, sizeof line - 1);
    ::_exit(kInterruptedStatus);
  }
  first_signal_ns.store(now);
  stop.store(true);
  note_stop_signal(signal_number);
}

}  // namespace

StopOnSignal::StopOnSignal() {
  if (depth++ > 0) return;
  stop.store(false);
  previous_int = std::signal(SIGINT, on_signal);
  previous_term = std::signal(SIGTERM, on_signal);
  // `kill -USR1 <mpirun>` reaches every rank and otherwise leaves the job alone (Ctrl-C makes
  // mpirun kill the ranks a second after SIGTERM): the way to stop a job over ranks.
  if (running_under_mpi()) previous_usr1 = std::signal(SIGUSR1, on_signal);
}

StopOnSignal::~StopOnSignal() {
  if (--depth > 0) return;
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (running_under_mpi()) std::signal(SIGUSR1, previous_usr1);
}

const std::atomic<bool>& StopOnSignal::flag() const { return stop; }

}  // namespace fopid::cli
