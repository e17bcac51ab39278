#include "fopid/tuning/checkpoint_writer.hpp"

#include <stdexcept>
#include <utility>

namespace fopid {

CheckpointWriter::CheckpointWriter(std::string file, nlohmann::json job,
                                   std::vector<RunResult> completed)
    : file_(std::move(file)) {
  saved_.job = std::move(job);
  saved_.completed = std::move(completed);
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
  save_checkpoint(file_, saved_);
}

void CheckpointWriter::run_finished(const RunResult& result) {
  if (result.stop_reason == StopReason::interrupted) return;
  saved_.completed.push_back(result);
  saved_.current.reset();
  save_checkpoint(file_, saved_);
}

}  // namespace fopid
