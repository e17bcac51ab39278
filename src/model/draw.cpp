#include "fopid/model/draw.hpp"

#include <cmath>

namespace fopid {

namespace {

// The key word of each random part of a draw. Fixed numbers, not positions: a new part gets a
// new word and leaves every existing draw as it was. Changing one changes every draw.
enum class Part : std::uint64_t {
  mass = 1,
  inertia = 2,
  cg_offset = 3,
  wheel_radius_right = 4,
  wheel_radius_left = 5,
  tau_max = 6,
  disturbance_amplitude_right = 7,
  disturbance_amplitude_left = 8,
  disturbance_frequency = 9,
  disturbance_phase = 10,
  pose_noise = 11,
  derivative_filter = 12,
  latency = 13,
  torque_rate_limit = 14,
};

CounterKey draw_key(const DrawKey& key) {
  return CounterKey(key.seed).then(static_cast<std::uint64_t>(key.stream)).then(key.index);
}

double uniform_of(const CounterKey& draw, Part part) {
  return draw.then(static_cast<std::uint64_t>(part)).uniform();
}

double parameter(const std::optional<ParameterSpec>& spec, double nominal, const CounterKey& draw,
                 Part part) {
  return spec ? spec->value(nominal, uniform_of(draw, part)) : nominal;
}

}  // namespace

std::string_view to_string(DrawStream stream) {
  return stream == DrawStream::training ? "training" : "validation";
}

PoseNoise::PoseNoise(const PoseNoiseSigma& sigma, CounterKey key)
    : sigma_(sigma.channels()),
      key_(key),
      active_(sigma.x_m > 0.0 || sigma.y_m > 0.0 || sigma.theta_rad > 0.0) {}

double PoseNoise::at(std::size_t sample, std::size_t channel) const {
  const double sigma = sigma_[channel];
  if (sigma == 0.0) return 0.0;
  return sigma * key_.then(3 * static_cast<std::uint64_t>(sample) + channel).normal();
}

void PoseNoise::fill(std::span<double> out) const {
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = at(i / 3, i % 3);
}

ScenarioDraw draw_scenario(const UncertaintySet& set, const Scenario& scenario, const DrawKey& key) {
  const UncertaintyBlock block = set.for_scenario(scenario.id);
  const Robot& nominal = scenario.robot;
  const CounterKey draw = draw_key(key);
  ScenarioDraw out;
  out.plant = PlantRobot::from(nominal);
  out.plant.mass_kg = parameter(block.mass, nominal.mass_kg, draw, Part::mass);
  out.plant.inertia_kg_m2 = parameter(block.inertia, nominal.inertia_kg_m2, draw, Part::inertia);
  out.plant.cg_offset_m = parameter(block.cg_offset, nominal.cg_offset_m, draw, Part::cg_offset);
  out.plant.wheel_radius_right_m =
      parameter(block.wheel_radius_right, nominal.wheel_radius_m, draw, Part::wheel_radius_right);
  out.plant.wheel_radius_left_m =
      parameter(block.wheel_radius_left, nominal.wheel_radius_m, draw, Part::wheel_radius_left);
  if (block.tau_max_N_m) {
    out.plant.tau_max_N_m = distribution_quantile(*block.tau_max_N_m, uniform_of(draw, Part::tau_max));
  }
  if (block.extra_disturbance && block.extra_disturbance->active) {
    const ExtraDisturbanceSpec& d = *block.extra_disturbance;
    out.extra_disturbance = {
        true,
        distribution_quantile(d.amplitude_right_N_m, uniform_of(draw, Part::disturbance_amplitude_right)),
        distribution_quantile(d.amplitude_left_N_m, uniform_of(draw, Part::disturbance_amplitude_left)),
        distribution_quantile(d.frequency_rad_s, uniform_of(draw, Part::disturbance_frequency)),
        distribution_quantile(d.phase_rad, uniform_of(draw, Part::disturbance_phase))};
  }
  if (block.derivative_filter_s) {
    out.derivative_filter_s =
        distribution_quantile(*block.derivative_filter_s, uniform_of(draw, Part::derivative_filter));
  }
  if (block.latency_samples) {
    out.latency_samples =
        static_cast<int>(std::floor(distribution_quantile(*block.latency_samples, uniform_of(draw, Part::latency))));
  }
  if (block.torque_rate_limit_N_m_s) {
    out.torque_rate_limit_N_m_s =
        distribution_quantile(*block.torque_rate_limit_N_m_s, uniform_of(draw, Part::torque_rate_limit));
  }
  if (block.pose_noise) {
    out.pose_noise = PoseNoise(*block.pose_noise, draw.then(static_cast<std::uint64_t>(Part::pose_noise))
                                                       .then(text_word(scenario.id)));
  }
  return out;
}

}  // namespace fopid
