#pragma once
// A batch of candidates on draws of an uncertainty set as work items (TuningProblem's robust
// objective, the held-out validation, `simulate --draws`). The runs are (candidate c, draw d) in
// the order p = c · D + d, so that a group of lanes holds one candidate on consecutive draws
// (their lanes diverge alike: bench/README.md); every (group of up to kSimulationLanes runs,
// scenario) pair is one item, which runs simulate_drawn_batch on its lanes and writes its runs'
// results by index.
//
// A run's result on a scenario is its cost and whether it diverged (DrawRun): all that the robust
// objective, the validation and `eval` use, and two numbers to carry between ranks. The
// description names the draws by their keys (seed, stream, first draw, count) and lists the
// candidates, so that a process with the same scenarios and uncertainty set makes the same
// draws again (common random numbers: model/draw.hpp) and rebuilds the same batch.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "fopid/engine/draw_set.hpp"
#include "fopid/engine/work_batch.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

// What a DrawBatch's description says.
struct DrawBatchKey {
  std::uint64_t seed = 0;
  DrawStream stream = DrawStream::training;
  std::size_t first = 0;  // the first draw's index in its stream
  std::size_t count = 0;  // draws
  std::vector<Gains> gains;
};

class DrawBatch final : public WorkBatch {
 public:
  // Not owned: `scenarios`, `options` and `draws` (a DrawSet of these scenarios) outlive the
  // batch, unless `keep` holds the draws (a set rebuilt for this batch on another process).
  DrawBatch(const std::vector<CompiledScenario>& scenarios, const SimOptions& options,
            std::vector<Gains> gains, const DrawSet& draws,
            std::shared_ptr<const DrawSet> keep = nullptr);

  std::size_t item_count() const override { return groups_ * scenarios_.size(); }
  double estimated_cost(std::size_t item) const override;
  void run(std::size_t item) override;
  std::size_t result_size(std::size_t item) const override;
  void write_result(std::size_t item, std::span<double> out) const override;
  void read_result(std::size_t item, std::span<const double> in) override;
  std::vector<double> description() const override;

  // Throws std::invalid_argument for numbers that are no DrawBatch description: another kind, a
  // stream or count that is not one, candidates that are no whole number of 5.
  static DrawBatchKey key_from_description(std::span<const double> description);

  // runs()[s · C · D + c · D + d] for scenario s, candidate c of C and draw d of D.
  std::vector<DrawRun>& runs() { return runs_; }

 private:
  struct Slice {
    std::size_t scenario, first, count;  // runs first … first + count − 1 of p = c · D + d
  };
  Slice slice(std::size_t item) const;

  const std::vector<CompiledScenario>& scenarios_;
  const SimOptions& options_;
  std::vector<Gains> gains_;
  const DrawSet& draws_;
  std::shared_ptr<const DrawSet> keep_;
  std::size_t run_count_;  // C · D
  std::size_t groups_;
  std::vector<DrawRun> runs_;
};

}  // namespace fopid
