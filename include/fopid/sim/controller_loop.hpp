#pragma once
// Any controller in closed loop against the simulator's robot: the plant (RK4, the scenario's
// disturbance, docs/model.md §3), the cost and the divergence rule (§5) exactly as simulate()
// runs them, with a controller given as a function of the reference and the measured state. What
// the deployed controller of an export costs (the float loss of `fopid_tune export`, and the
// tests that run the compiled C header, docs/export.md).
//
// At every sample k: the true error e_k = q_d − q (θ wrapped) into the cost; a run whose position
// error passes e_cap or whose state stops being finite is charged e_cap from there on
// (CostAccumulator::charge_divergence); else `controller(reference_k, state_k)` gives the torques,
// which the controller has clipped, delayed and rate-limited itself; they enter the effort and are
// held over [t_k, t_k+1) while the scenario's robot (its nominal plant) is integrated.
#include <functional>

#include "fopid/model/robot.hpp"
#include "fopid/model/trajectory.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

// The torques to hold from the reference of this sample and the measured state (here the true
// one). Called once per sample, k = 0, 1, …, from t = 0.
using ControllerFunction = std::function<WheelTorques(const ReferencePoint& reference, const RobotState& measured)>;

// The run of `controller` on the scenario: cost (options.criterion, options.channel_weights),
// metrics with options.error_cap, and a trace if options.record_trace. The law, operator and loop
// elements of `options` are the controller's affair and not used here.
SimResult simulate_controller(const CompiledScenario& scenario, const ControllerFunction& controller,
                              const SimOptions& options);

}  // namespace fopid
