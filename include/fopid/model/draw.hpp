#pragma once
// One draw of an uncertainty set (docs/model.md §7): the robot as it is, its pose-sensor noise and
// its extra disturbance, for a whole run of every scenario.
//
// A draw is a pure function of (seed, stream, index) and the set: the same key gives the same
// draw bit for bit on any thread or MPI rank, before or after a resume, whatever other draws were
// made first (counter_random.hpp: no generator state; the same for one build and C library). The training and validation streams are
// independent: the stream is a word of every key.
//
// What a draw fixes, and how:
// - the plant's m̃, Ĩ, d̃, r̃R, r̃L and τmax: one uniform number u per parameter and draw, keyed
//   by (seed, stream, index, parameter) and not by the scenario, then the scenario's block maps
//   it through its distribution (ParameterSpec::value). With the same block every scenario gets
//   the same value: one robot for the whole run. A scenario with its own distribution gets that
//   distribution's value at the same u (draws are comonotone across scenarios);
// - the extra disturbance's two amplitudes, frequency and phase, and the loop elements the set
//   draws (derivative filter, latency rounded down to whole samples, torque-rate limit): the same
//   way;
// - the pose noise: n_k = (σx zx, σy zy, σθ zθ) with z independent standard normals keyed by
//   (seed, stream, index, scenario id, sample k, channel), so each n_k is computable on its own,
//   and a scenario's noise does not depend on which other scenarios the run has.
// The controller keeps the scenario's nominal robot; the plant integrates ScenarioDraw::plant
// and the controller sees q̂_k = q_k + n_k. A part that the set leaves out is nominal, exactly:
// with no spread at all, the plant equals PlantRobot::from(scenario.robot) bit for bit, every
// noise value is 0.0 and there is no extra disturbance.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "fopid/model/robot.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/support/counter_random.hpp"

namespace fopid {

// Training draws score the candidates during a search; validation draws, never seen by the
// search, score its results afterwards.
enum class DrawStream : std::uint64_t { training = 1, validation = 2 };
std::string_view to_string(DrawStream stream);

struct DrawKey {
  std::uint64_t seed = 0;
  DrawStream stream = DrawStream::training;
  std::uint64_t index = 0;  // the draw's number within its stream, 0, 1, 2, …
  bool operator==(const DrawKey&) const = default;
};

// The pose-sensor noise of one scenario under one draw.
class PoseNoise {
 public:
  PoseNoise() = default;  // no noise
  PoseNoise(const PoseNoiseSigma& sigma, CounterKey key);

  // True if some σ > 0; false means every value is 0.0.
  bool active() const { return active_; }
  const std::array<double, 3>& sigma() const { return sigma_; }

  // n at sample k, channel 0 (x, m), 1 (y, m) or 2 (θ, rad): σ_c z. Exactly 0.0 where σ_c = 0.
  double at(std::size_t sample, std::size_t channel) const;
  // The noise of samples 0 … out.size()/3 − 1, as out[3 k + c] = at(k, c).
  void fill(std::span<double> out) const;

 private:
  std::array<double, 3> sigma_{};
  CounterKey key_{0};
  bool active_ = false;
};

// What one draw fixes for one scenario.
struct ScenarioDraw {
  // The robot the plant integrates (units: robot.hpp). Its tau_max_N_m is the actuators' limit:
  // the clip of the controller's torques uses it, not the nominal robot's.
  PlantRobot plant;
  Disturbance extra_disturbance;  // wheel torques added to the scenario's own (inactive: none)
  PoseNoise pose_noise;           // added to the pose the controller measures
  // The loop elements of docs/model.md §11 the set draws (none: the run's own): the derivative
  // filter's τf (s), the latency (whole samples) and the torque-rate limit (N·m/s).
  std::optional<double> derivative_filter_s;
  std::optional<int> latency_samples;
  std::optional<double> torque_rate_limit_N_m_s;
};

// The draw `key` of `set` for `scenario` (its nominal robot is the base of every "_scale" and of
// every part the set leaves out). Pure and thread-safe.
ScenarioDraw draw_scenario(const UncertaintySet& set, const Scenario& scenario, const DrawKey& key);

}  // namespace fopid
