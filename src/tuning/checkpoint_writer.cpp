#include "fopid/tuning/checkpoint_writer.hpp"

#include <stdexcept>
#include <utility>

#include "fopid/support/errors.hpp"

namespace fopid {

CheckpointWriter::CheckpointWriter(std::string file, nlohmann::json job, std::vector<RunResult> completed,
                                   std::function<void(const std::string&)> warn)
    : file_(std::move(file)), warn_(std::move(warn)) {
  saved_.job = std::move(job);
  saved_.completed = std::move(completed);
}

void CheckpointWriter::save() {
  try {
    save_checkpoint(file_, saved_);
  } catch (const InputError& e) {
    if (failed_writes_++ == 0 && warn_) {
      warn_(std::string(e.what()) + "; the run goes on, trying again after every generation (the file keeps "
                                    "the last checkpoint written, if any)");
    }
    return;
  }
  if (failed_writes_ > 0 && warn_) {
    warn_("TuneJob::checkpoint_file = " + file_ + ": written again, after " + std::to_string(failed_writes_) +
          " failed write" + (failed_writes_ == 1 ? "" : "s"));
  }
  failed_writes_ = 0;
}

void CheckpointWriter::generation_finished(const GenerationReport& report) {
  if (report.state == nullptr) return;
  const auto* state = dynamic_cast<const EaState*>(report.state);
  if (state == nullptr) {
    throw std::logic_error("CheckpointWriter: the " + std::string(report.optimizer) +
                           " run's state is not an EaState, the only one a checkpoint holds");
  }
  saved_.current = EaCheckpoint{*state, report.problem.state(), report.generations,
                                report.wall_seconds};
  save();
}

void CheckpointWriter::run_finished(const RunResult& result) {
  if (result.stop_reason == StopReason::interrupted) return;
  saved_.completed.push_back(result);
  saved_.current.reset();
  save();
}

}  // namespace fopid
