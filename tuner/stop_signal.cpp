#include "stop_signal.hpp"

#include <csignal>

namespace fopid::cli {

namespace {

std::atomic<bool> stop{false};
void (*previous_int)(int) = SIG_DFL;
void (*previous_term)(int) = SIG_DFL;

extern "C" void on_signal(int /*signal*/) { stop.store(true); }

}  // namespace

StopOnSignal::StopOnSignal() {
  stop.store(false);
  previous_int = std::signal(SIGINT, on_signal);
  previous_term = std::signal(SIGTERM, on_signal);
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
}

const std::atomic<bool>& StopOnSignal::flag() const { return stop; }

}  // namespace fopid::cli
