#include "fopid/sim/controller_loop.hpp"

#include <cmath>

#include "fopid/model/plant.hpp"
#include "fopid/support/angles.hpp"

namespace fopid {

SimResult simulate_controller(const CompiledScenario& compiled, const ControllerFunction& controller,
                              const SimOptions& options) {
  const Scenario& scenario = compiled.scenario();
  const std::size_t samples = compiled.sample_count();
  const double h = scenario.sample_time_s / scenario.substeps;
  const Plant plant(scenario.robot);
  CostAccumulator cost(scenario.sample_time_s, samples, options.error_cap);
  RobotState state{scenario.start.x, scenario.start.y, scenario.start.theta, scenario.start_speed_m_s,
                   scenario.start_yaw_rate_rad_s};
  SimResult result;
  for (std::size_t k = 0; k < samples; ++k) {
    const ReferencePoint& ref = compiled.reference(k);
    const std::array<double, 3> e = {ref.q[0] - state.x, ref.q[1] - state.y, wrap_angle(ref.q[2] - state.theta)};
    const bool finite = std::isfinite(state.x) && std::isfinite(state.y) && std::isfinite(state.theta) &&
                        std::isfinite(state.v) && std::isfinite(state.omega);
    if (!finite || e[0] * e[0] + e[1] * e[1] > options.error_cap * options.error_cap) {
      cost.charge_divergence(k);
      break;
    }
    cost.add(k, e);
    const WheelTorques tau = controller(ref, state);
    cost.add_effort(tau.right, tau.left);
    if (options.record_trace) {
      result.trace.push_back({static_cast<double>(k) * scenario.sample_time_s, ref.q[0], ref.q[1], ref.q[2], state.x,
                              state.y, state.theta, e[0], e[1], e[2], state.v, state.omega, tau.right, tau.left});
    }
    if (k + 1 < samples) plant.advance(state, tau, compiled.disturbance_at_sample(k), h, scenario.substeps);
  }
  result.metrics = cost.metrics();
  result.cost = result.metrics.cost(options.criterion, options.channel_weights);
  return result;
}

}  // namespace fopid
