#pragma once
// A batch of candidates on the nominal plant as work items (TuningProblem's evaluate): every (group of up to kSimulationLanes candidates,
// scenario) pair is one item, which runs simulate_batch on its lanes and writes its candidates'
// results by index. A worker rebuilds the same batch from the candidates' parameters (the kind,
// BatchKind::nominal, then 5 numbers a candidate: description()), and an item's results travel
// as kMetricNumbers numbers a candidate: the metrics and the cost, never a trace.
#include <cstddef>
#include <span>
#include <vector>

#include "fopid/engine/work_batch.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

// The numbers of one SimResult without its trace: 6 channel triples, diverged, the sample it
// diverged at, the effort, the cost.
inline constexpr std::size_t kMetricNumbers = 6 * 3 + 4;

void write_metrics(const SimResult& result, std::span<double> out);  // kMetricNumbers numbers
SimResult read_metrics(std::span<const double> in);

class SimulationBatch final : public WorkBatch {
 public:
  // Not owned: `scenarios` and `options` outlive the batch.
  SimulationBatch(const std::vector<CompiledScenario>& scenarios, const SimOptions& options,
                  std::vector<Gains> gains);

  std::size_t item_count() const override { return groups_ * scenarios_.size(); }
  double estimated_cost(std::size_t item) const override;
  void run(std::size_t item) override;
  std::size_t result_size(std::size_t item) const override;
  void write_result(std::size_t item, std::span<double> out) const override;
  void read_result(std::size_t item, std::span<const double> in) override;
  std::vector<double> description() const override;

  // The candidates of a description without its kind (5 numbers each). Throws
  // std::invalid_argument if the count of numbers is not a multiple of 5.
  static std::vector<Gains> gains_from_description(std::span<const double> description);

  // results()[s · candidates + c] for scenario s and candidate c.
  std::vector<SimResult>& results() { return results_; }

 private:
  struct Slice {
    std::size_t scenario, first, count;
  };
  Slice slice(std::size_t item) const;

  const std::vector<CompiledScenario>& scenarios_;
  const SimOptions& options_;
  std::vector<Gains> gains_;
  std::size_t groups_;
  std::vector<SimResult> results_;
};

}  // namespace fopid
