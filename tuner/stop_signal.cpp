#include "stop_signal.hpp"

#include <csignal>

#include "mpi_startup.hpp"

namespace fopid::cli {

namespace {

std::atomic<bool> stop{false};
void (*previous_int)(int) = SIG_DFL;
void (*previous_term)(int) = SIG_DFL;
void (*previous_usr1)(int) = SIG_DFL;

extern "C" void on_signal(int signal_number) {
  stop.store(true);
  note_stop_signal(signal_number);
}

}  // namespace

StopOnSignal::StopOnSignal() {
  stop.store(false);
  previous_int = std::signal(SIGINT, on_signal);
  previous_term = std::signal(SIGTERM, on_signal);
  // `kill -USR1 <mpirun>` reaches every rank and otherwise leaves the job alone (Ctrl-C makes
  // mpirun kill the ranks a second after SIGTERM): the way to stop a job over ranks.
  if (running_under_mpi()) previous_usr1 = std::signal(SIGUSR1, on_signal);
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (running_under_mpi()) std::signal(SIGUSR1, previous_usr1);
}

const std::atomic<bool>& StopOnSignal::flag() const { return stop; }

}  // namespace fopid::cli
