#pragma once
// A batch of candidates on the robot's nominal scenarios as work items (TuningProblem's
// evaluate): the engine's lane batch over the robot's loop (lane_batch.hpp, sim/lane_loop.hpp).
// Its description is the kind, BatchKind::nominal, then 5 numbers a candidate; an item's results
// travel as kMetricNumbers numbers a candidate: the metrics and the cost, never a trace.
#include "engine/lane_batch.hpp"

namespace fopid {

using SimulationBatch = LaneBatch<RobotLoop>;

}  // namespace fopid
