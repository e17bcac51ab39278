#pragma once
// The tracking–effort problem on a transfer-function plant (docs/plants.md, "Pareto fronts"), the
// robot's (tracking_effort_problem.hpp) on the plant's runs: two objectives a candidate,
//   0  the criterion summed over the tasks: exactly the cost PlantTuningProblem gives it (same bits);
//   1  the control effort E = ∫u² dt summed over the tasks (docs/plants.md §6);
// and the Pareto archive of every candidate evaluated (archiving_problem.hpp). A candidate that
// diverges on some task is not admissible: it never enters the archive, and the optimiser sees its
// effort as TrackingEffortProblem::kDivergedEffort (its measured effort stops at the divergence).
//
// The simulations are the nominal ones of `simulations` (its tasks, options, threads and lock-step
// batches); this problem keeps its own counters, best point and history. Neither constraints nor
// draws: PlantTuningProblem must have none (std::logic_error otherwise; the CLI refuses them).
#include <cstdint>

#include "fopid/tuning/archiving_problem.hpp"
#include "fopid/tuning/plant_problem.hpp"

namespace fopid {

class PlantParetoProblem final : public ArchivingProblem {
 public:
  PlantParetoProblem(const PlantTuningProblem& simulations, std::int64_t budget);

 protected:
  void evaluate_objectives(std::span<const ParameterVector> points, std::span<double> objectives,
                           std::span<char> admissible) override;

 private:
  const PlantTuningProblem& simulations_;
};

}  // namespace fopid
