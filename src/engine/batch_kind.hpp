#pragma once
// The first number of every batch description TuningProblem's batches write (work_batch.hpp):
// which kind of batch it is, so that the problem on another process rebuilds the right one.
namespace fopid {

enum class BatchKind : int {
  nominal = 1,  // SimulationBatch: candidates × scenarios on the nominal plant
  draws = 2,    // DrawBatch: candidates × draws × scenarios on drawn plants
};

}  // namespace fopid
