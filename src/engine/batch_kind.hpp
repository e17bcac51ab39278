#pragma once
// The first number of every batch description a problem's batches write (work_batch.hpp): which
// kind of batch it is, so that the problem on another process rebuilds the right one.
namespace fopid {

enum class BatchKind : int {
  nominal = 1,  // TuningProblem's SimulationBatch: candidates × scenarios on the nominal robot
  draws = 2,    // TuningProblem's DrawBatch: candidates × draws × scenarios on drawn robots
  // PlantTuningProblem's (tuning/plant_problem.hpp):
  plant_nominal = 3,      // LaneBatch<PlantLoop>: candidates × the nominal plant's tasks
  plant_training = 4,     // LaneBatch<PlantLoop>: candidates × (training draw, task)
  plant_validation = 5,   // LaneBatch<PlantLoop>: candidates × (held-out draw, task), header {first, count}
  plant_constraints = 6,  // the nominal loop's constraint violation of each candidate
};

}  // namespace fopid
