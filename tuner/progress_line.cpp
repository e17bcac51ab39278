#include "progress_line.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <unistd.h>

namespace fopid::cli {

namespace {

// The validation's phase name: no optimiser is called so.
constexpr const char* kValidation = " validation";

}  // namespace

ProgressLine::ProgressLine() : terminal_(::isatty(STDERR_FILENO) != 0) {}

bool ProgressLine::begin(const std::string& name, std::int64_t done, std::chrono::steady_clock::time_point now) {
  if (name == phase_) return false;
  finish();
  phase_ = name;
  start_ = now;
  start_done_ = done;
  return true;
}

bool ProgressLine::due(bool first, bool last, std::chrono::steady_clock::time_point now) {
  const auto interval = terminal_ ? std::chrono::milliseconds(200) : std::chrono::seconds(1);
  if (!first && !last && now - last_ < interval) return false;
  last_ = now;
  return true;
}

void ProgressLine::draw(const char* line) {
  std::cerr << (terminal_ ? "\r\x1b[K" : "") << line << (terminal_ ? "" : "\n") << std::flush;
  drawn_ = true;
}

void ProgressLine::update(const std::string& optimizer, const Progress& p) {
  const auto now = std::chrono::steady_clock::now();
  const bool first = begin(optimizer, p.evaluations, now);
  const bool done = p.evaluations == p.budget;
  if (!due(first, done, now)) return;
  char line[200];
  const int n = std::snprintf(line, sizeof line, "[%s] %lld/%lld evaluations  best %.6g", optimizer.c_str(),
                              static_cast<long long>(p.evaluations), static_cast<long long>(p.budget), p.best_cost);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const auto measured = p.evaluations - start_done_;
  const std::size_t used = n < 0 ? 0 : std::min(static_cast<std::size_t>(n), sizeof line - 1);
  if (done) {
    // The whole run's line: nothing left, and the speed if there was time to measure it.
    if (measured > 0 && elapsed > 0) {
      std::snprintf(line + used, sizeof line - used, "  %.0f eval/s", static_cast<double>(measured) / elapsed);
    }
  } else if (measured > 0 && elapsed > 0) {
    const double rate = static_cast<double>(measured) / elapsed;
    std::snprintf(line + used, sizeof line - used, "  %.0f eval/s  %.1f s left", rate,
                  static_cast<double>(p.budget - p.evaluations) / rate);
  } else {
    std::snprintf(line + used, sizeof line - used, "  (measuring the speed)");
  }
  draw(line);
}

void ProgressLine::update_validation(std::size_t done, std::size_t total) {
  const auto now = std::chrono::steady_clock::now();
  const bool first = begin(kValidation, static_cast<std::int64_t>(done), now);
  if (!due(first, done == total, now)) return;
  char line[160];
  const int n = std::snprintf(line, sizeof line, "[validation] %zu/%zu held-out draws", done, total);
  const std::size_t used = n < 0 ? 0 : std::min(static_cast<std::size_t>(n), sizeof line - 1);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const auto measured = static_cast<double>(static_cast<std::int64_t>(done) - start_done_);
  if (done < total && measured > 0 && elapsed > 0) {
    std::snprintf(line + used, sizeof line - used, "  %.1f s left", static_cast<double>(total - done) * elapsed / measured);
  } else if (done < total) {
    std::snprintf(line + used, sizeof line - used, "  (measuring the speed)");
  }
  draw(line);
}

void ProgressLine::finish() {
  if (terminal_ && drawn_) std::cerr << "\n";
  drawn_ = false;
}

}  // namespace fopid::cli
