#pragma once
// Checkpointing as an observer of a job's runs: after every generation that comes with the
// EA's state, and after every run that was not interrupted, the checkpoint (checkpoint.hpp) is
// written again, atomically, to one file.
//
// A write that fails (a full disk) does not stop the run: the checkpoint is a safety net, and
// the run's result matters more. The first failure is reported through `warn`, the next writes
// are tried as usual, and the first one that succeeds again is reported too; the file keeps the
// last checkpoint written until then (the writes are atomic).
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/run_observer.hpp"

namespace fopid {

class CheckpointWriter final : public RunObserver {
 public:
  // `job` is job_identity_json of the job; `completed` its runs finished before (a resume);
  // `warn` (may be empty) gets the one-line warnings about failed writes.
  CheckpointWriter(std::string file, nlohmann::json job, std::vector<RunResult> completed,
                   std::function<void(const std::string&)> warn = {});

  // The EA's state becomes the checkpoint's current run. Generations without a state (NLopt)
  // are not saved. Throws std::logic_error for a state that is not an EaState (the only state
  // the checkpoint's schema holds).
  void generation_finished(const GenerationReport& report) override;
  // A finished run joins the completed ones; an interrupted one is left out (it is run again,
  // or goes on from the current state, on resume).
  void run_finished(const RunResult& result) override;

  const Checkpoint& checkpoint() const { return saved_; }
  // Writes that failed since the last one that succeeded (0: the file is up to date).
  int failed_writes() const { return failed_writes_; }

 private:
  void save();

  std::string file_;
  Checkpoint saved_;
  std::function<void(const std::string&)> warn_;
  int failed_writes_ = 0;
};

}  // namespace fopid
