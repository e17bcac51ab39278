#include "fopid/tuning/plant_pareto_problem.hpp"

#include <stdexcept>
#include <vector>

#include "fopid/tuning/tracking_effort_problem.hpp"

namespace fopid {

PlantParetoProblem::PlantParetoProblem(const PlantTuningProblem& simulations, std::int64_t budget)
    : ArchivingProblem(simulations.bounds(), budget, 2), simulations_(simulations) {
  if (simulations.robust() || simulations.constrained()) {
    throw std::logic_error("PlantParetoProblem: the plant problem must have neither draws nor constraints");
  }
}

void PlantParetoProblem::evaluate_objectives(std::span<const ParameterVector> points, std::span<double> objectives,
                                             std::span<char> admissible) {
  std::vector<double> costs(points.size()), efforts(points.size());
  std::vector<char> diverged(points.size());
  simulations_.nominal_batch(points, costs, efforts, diverged);
  for (std::size_t i = 0; i < points.size(); ++i) {
    objectives[2 * i] = costs[i];
    objectives[2 * i + 1] = diverged[i] ? TrackingEffortProblem::kDivergedEffort : efforts[i];
    admissible[i] = diverged[i] ? 0 : 1;
  }
}

}  // namespace fopid
