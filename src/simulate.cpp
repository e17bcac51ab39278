#include "fopid/simulate.hpp"

#include <cmath>

#include "fopid/angles.hpp"
#include "fopid/controller.hpp"
#include "fopid/errors.hpp"
#include "fopid/plant.hpp"
#include "text.hpp"

namespace fopid {

void SimOptions::validate(double sample_time_s) const {
  fractional.validate(sample_time_s);
  if (!(std::isfinite(error_cap) && error_cap > 0)) {
    throw InputError("--error-cap = " + format_double(error_cap) + ": must be > 0");
  }
}

nlohmann::json SimOptions::to_json() const {
  return {{"criterion", std::string(to_string(criterion))},
          {"fractional", std::string(to_string(fractional.method))},
          {"memory_length", fractional.memory_length},
          {"oustaloup_order", fractional.oustaloup_order},
          {"band_low_rad_s", fractional.band_low_rad_s},
          {"band_high_rad_s", fractional.band_high_rad_s},
          {"error_cap", error_cap}};
}

CompiledScenario::CompiledScenario(Scenario scenario) : scenario_(std::move(scenario)) {
  const std::size_t n = scenario_.sample_count();
  const double T0 = scenario_.sample_time_s;
  references_ = sample_reference(scenario_.reference, T0, n);
  if (scenario_.disturbance.active) {
    const std::size_t times = 2 * static_cast<std::size_t>(scenario_.substeps) + 1;
    const double half_step = 0.5 * T0 / scenario_.substeps;
    disturbances_.resize(2 * times * n);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < times; ++i) {
        const auto d = scenario_.disturbance.at(static_cast<double>(k) * T0 +
                                                static_cast<double>(i) * half_step);
        disturbances_[2 * (k * times + i)] = d[0];
        disturbances_[2 * (k * times + i) + 1] = d[1];
      }
    }
  }
}

const double* CompiledScenario::disturbance_at_sample(std::size_t k) const {
  if (disturbances_.empty()) return nullptr;
  return disturbances_.data() + 2 * k * (2 * static_cast<std::size_t>(scenario_.substeps) + 1);
}

SimResult simulate(const CompiledScenario& compiled, const Gains& gains, const SimOptions& options) {
  const Scenario& sc = compiled.scenario();
  const std::size_t n = compiled.sample_count();
  const double T0 = sc.sample_time_s;
  const double h = T0 / sc.substeps;
  options.validate(T0);
  FopidController controller(sc.robot, gains, T0, options.fractional, n);
  const Plant plant(sc.robot);
  CostAccumulator cost(T0, n, options.error_cap);
  SimResult result;
  if (options.record_trace) result.trace.reserve(n);

  RobotState state{sc.start.x, sc.start.y, sc.start.theta, sc.start_speed_m_s,
                   sc.start_yaw_rate_rad_s};
  for (std::size_t k = 0; k < n; ++k) {
    const ReferencePoint& ref = compiled.reference(k);
    const ChannelValues e = {ref.q[0] - state.x, ref.q[1] - state.y,
                             wrap_angle(ref.q[2] - state.theta)};
    const bool finite = std::isfinite(state.x) && std::isfinite(state.y) &&
                        std::isfinite(state.theta) && std::isfinite(state.v) &&
                        std::isfinite(state.omega);
    if (!finite || e[0] * e[0] + e[1] * e[1] > options.error_cap * options.error_cap) {
      cost.charge_divergence(k);
      break;
    }
    cost.add(k, e);
    const double c = std::cos(state.theta);
    const double s = std::sin(state.theta);
    const WheelTorques tau = controller.step(e, state, c, s, ref.ddq);
    if (options.record_trace) {
      result.trace.push_back({static_cast<double>(k) * T0, ref.q[0], ref.q[1], ref.q[2], state.x,
                              state.y, state.theta, e[0], e[1], e[2], state.v, state.omega,
                              tau.right, tau.left});
    }
    // The state after the last sample enters no cost: skip that integration.
    if (k + 1 < n) {
      plant.advance(state, c, s, tau, compiled.disturbance_at_sample(k), h, sc.substeps);
    }
  }
  result.metrics = cost.metrics();
  result.cost = result.metrics.cost(options.criterion);
  return result;
}

nlohmann::json metrics_to_json(const ScenarioMetrics& m, double cost) {
  return {{"iae", m.iae},
          {"ise", m.ise},
          {"itae", m.itae},
          {"itse", m.itse},
          {"max_abs_error", m.max_abs_error},
          {"final_error", m.final_error},
          {"diverged", m.diverged},
          {"diverged_at_sample", m.diverged_at_sample},
          {"cost", cost}};
}

}  // namespace fopid
