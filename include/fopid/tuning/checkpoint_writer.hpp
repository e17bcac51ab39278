#pragma once
// Checkpointing as an observer of a job's runs: after every generation that comes with the
// EA's state, and after every run that was not interrupted, the checkpoint (checkpoint.hpp) is
// written again, atomically, to one file.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/run_observer.hpp"

namespace fopid {

class CheckpointWriter final : public RunObserver {
 public:
  // `job` is job_identity_json of the job; `completed` its runs finished before (a resume).
  CheckpointWriter(std::string file, nlohmann::json job, std::vector<RunResult> completed);

  // The EA's state becomes the checkpoint's current run. Generations without a state (NLopt)
  // are not saved. Throws std::logic_error for a state that is not an EaState (the only state
  // the checkpoint's schema holds), InputError if the file cannot be written.
  void generation_finished(const GenerationReport& report) override;
  // A finished run joins the completed ones; an interrupted one is left out (it is run again,
  // or goes on from the current state, on resume).
  void run_finished(const RunResult& result) override;

  const Checkpoint& checkpoint() const { return saved_; }

 private:
  std::string file_;
  Checkpoint saved_;
};

}  // namespace fopid
