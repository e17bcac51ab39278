#include "fopid/sim/drawn_scenario.hpp"

namespace fopid {

static_assert(kMaxDrawnLatencySamples == kMaxLatencySamples, "a set draws the latencies a loop may have");

DrawnScenario::DrawnScenario(const CompiledScenario& compiled, const ScenarioDraw& draw)
    : compiled_(&compiled), draw_(draw), plant_(PlantCoefficients::of(draw.plant)) {
  const Scenario& scenario = compiled.scenario();
  const std::size_t samples = compiled.sample_count();
  if (draw.extra_disturbance.active) {
    // The same stage times as CompiledScenario's table, the extra sinusoid added to the
    // scenario's own (or to nothing).
    const std::size_t times = 2 * static_cast<std::size_t>(scenario.substeps) + 1;
    const double T0 = scenario.sample_time_s;
    const double half_step = 0.5 * T0 / scenario.substeps;
    disturbances_.resize(2 * times * samples);
    for (std::size_t k = 0; k < samples; ++k) {
      const double* own = compiled.disturbance_at_sample(k);
      for (std::size_t i = 0; i < times; ++i) {
        const double t = static_cast<double>(k) * T0 + static_cast<double>(i) * half_step;
        const auto extra = draw.extra_disturbance.at(t);
        const std::size_t at = 2 * (k * times + i);
        disturbances_[at] = (own != nullptr ? own[2 * i] : 0.0) + extra[0];
        disturbances_[at + 1] = (own != nullptr ? own[2 * i + 1] : 0.0) + extra[1];
      }
    }
  }
  if (draw.pose_noise.active()) {
    pose_noise_.resize(3 * samples);
    draw.pose_noise.fill(pose_noise_);
  }
}

const double* DrawnScenario::disturbance_at_sample(std::size_t k) const {
  if (disturbances_.empty()) return compiled_->disturbance_at_sample(k);
  return disturbances_.data() +
         2 * k * (2 * static_cast<std::size_t>(compiled_->scenario().substeps) + 1);
}

const double* DrawnScenario::pose_noise_at_sample(std::size_t k) const {
  return pose_noise_.empty() ? nullptr : pose_noise_.data() + 3 * k;
}

}  // namespace fopid

namespace fopid {

LoopElements DrawnScenario::loop_elements(const LoopElements& nominal) const {
  LoopElements loop = nominal;
  if (draw_.derivative_filter_s) loop.derivative_filter_s = *draw_.derivative_filter_s;
  if (draw_.latency_samples) loop.latency_samples = *draw_.latency_samples;
  if (draw_.torque_rate_limit_N_m_s) loop.torque_rate_limit_N_m_s = draw_.torque_rate_limit_N_m_s;
  return loop;
}

}  // namespace fopid
