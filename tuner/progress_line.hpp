#pragma once
// The progress line on stderr: redrawn in place on a terminal at most 5 times a second, and
// written as a line once a second otherwise.
//   [ea] 1200/4000 evaluations  best 12.7  2134 eval/s  1.3 s left       (a run of tune)
//   [validation] 1280/15000 held-out draws  9.1 s left                    (tune, simulate --draws)
// The speed is measured from the first report of each phase (an optimiser's run, a validation)
// on, so the first line of a phase has none yet and says so.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fopid/tuning/problem.hpp"

namespace fopid::cli {

class ProgressLine {
 public:
  ProgressLine();

  void update(const std::string& optimizer, const Progress& p);
  void update_validation(std::size_t done, std::size_t total);
  // Ends the line drawn in place (on a terminal), before other output.
  void finish();

 private:
  // Starts a phase (an optimiser's run, the validation) at `done`; true if `name` is a new one.
  bool begin(const std::string& name, std::int64_t done, std::chrono::steady_clock::time_point now);
  // Whether to draw now: the first and last reports of a phase always, others once an interval.
  bool due(bool first, bool last, std::chrono::steady_clock::time_point now);
  void draw(const char* line);

  bool terminal_;
  bool drawn_ = false;
  std::string phase_;
  std::chrono::steady_clock::time_point start_, last_;
  std::int64_t start_done_ = 0;
};

}  // namespace fopid::cli
