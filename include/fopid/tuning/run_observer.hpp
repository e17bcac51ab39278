#pragma once
// The one channel between an optimiser run and whoever watches it (Ceres's IterationCallback):
// progress, stop requests and the state after every generation all pass through a RunObserver.
//
// Optimizer::run (and Optimizer::resume) installs the run's observer on its Problem for the
// length of the run and calls it from the thread that runs the optimiser, in this order:
//   run_started          once, before the first batch;
//   batch_evaluated      after every batch that Problem::evaluate finished (NLopt: every point);
//   generation_finished  after every generation (an EA generation; a block of NLopt points),
//                        with the optimiser's whole state if it can be resumed from it;
//   run_finished         once, with the result (not if the run throws).
// stop_requested() is polled before every batch: once it answers true, the run stops there
// and its stop reason is StopReason::interrupted. That is how Ctrl-C stops a run, and how a
// study could stop one at a deadline. A robust tuning job also reports its held-out validation,
// after the runs, through validation_progress, and polls stop_requested() before each chunk of
// its draws. An observer changes nothing else: with any observer, the
// same seed gives the same run bit for bit.
//
// A job that runs its optimisers one after the other can give every run the same observer.
// Runs that go on at the same time (a study of optimiser x seed runs on several threads, each
// with its own Problem) need one observer each, or one whose methods are thread-safe.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <vector>

#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/run_result.hpp"

namespace fopid {

// An optimiser's whole state between two generations, from which Optimizer::resume goes on bit
// for bit (the EA's EaState). Only optimisers that can be resumed have one; NLopt keeps its state
// inside the library, where it cannot be saved.
class SearchState {
 public:
  virtual ~SearchState() = default;

 protected:
  SearchState() = default;
  SearchState(const SearchState&) = default;
  SearchState& operator=(const SearchState&) = default;
};

struct RunStart {
  std::string_view optimizer;    // its name: "ea", "crs2", ...
  std::int64_t budget = 0;
  std::int64_t evaluations = 0;  // done before the run: 0, or where a resumed run goes on
};

// Progress (problem.hpp) is what batch_evaluated gets: evaluations, budget and best cost so far.

struct GenerationReport {
  std::string_view optimizer;
  const Problem& problem;                           // counters, best point, history (state())
  const std::vector<GenerationStats>& generations;  // every generation so far, this one last
  double wall_seconds = 0.0;                        // spent on the run so far (with a resume's)
  const SearchState* state = nullptr;               // null if the optimiser cannot resume
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void run_started(const RunStart& /*start*/) {}
  virtual void batch_evaluated(const Progress& /*progress*/) {}
  virtual void generation_finished(const GenerationReport& /*report*/) {}
  virtual void run_finished(const RunResult& /*result*/) {}
  // A job's held-out validation (validation.hpp): `done` of `total` draws scored, before each
  // chunk of draws and after the last.
  virtual void validation_progress(std::size_t /*done*/, std::size_t /*total*/) {}
  // Polled before every batch; true stops the run before its next batch.
  virtual bool stop_requested() { return false; }
};

// Several observers as one: every call goes to each of them in their order, and a stop is
// requested as soon as one of them requests it. Null entries are left out.
class ObserverList final : public RunObserver {
 public:
  ObserverList(std::initializer_list<RunObserver*> observers);

  void run_started(const RunStart& start) override;
  void batch_evaluated(const Progress& progress) override;
  void generation_finished(const GenerationReport& report) override;
  void run_finished(const RunResult& result) override;
  void validation_progress(std::size_t done, std::size_t total) override;
  bool stop_requested() override;

 private:
  std::vector<RunObserver*> observers_;
};

}  // namespace fopid
