#include "fopid/sim/simulate.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fopid/control/controller.hpp"
#include "fopid/model/plant.hpp"
#include "fopid/sim/drawn_scenario.hpp"
#include "fopid/support/angles.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/sincos.hpp"
#include "sim/lane_laws.hpp"
#include "sim/lane_operators.hpp"
#include "sim/lane_plants.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

void SimOptions::validate(double sample_time_s) const {
  controller.validate();
  fractional.validate(sample_time_s);
  loop.validate();
  if (const std::string broken = channel_weights_error(channel_weights); !broken.empty()) {
    throw InputError("SimOptions::channel_weights = " + format_double(channel_weights[0]) + "," +
                     format_double(channel_weights[1]) + "," + format_double(channel_weights[2]) + ": " + broken);
  }
  if (!(std::isfinite(error_cap) && error_cap > 0)) {
    throw InputError("SimOptions::error_cap = " + format_double(error_cap) + ": must be > 0");
  }
}

nlohmann::json SimOptions::to_json() const {
  nlohmann::json j = {{"criterion", std::string(to_string(criterion))},
                      {"fractional", std::string(to_string(fractional.method))},
                      {"memory_length", fractional.memory_length},
                      {"block_length", fractional.block_length},
                      {"oustaloup_order", fractional.oustaloup_order},
                      {"band_low_rad_s", fractional.band_low_rad_s},
                      {"band_high_rad_s", fractional.band_high_rad_s},
                      {"error_cap", error_cap},
                      {"controller", controller.to_json()}};
  const SimOptions defaults;
  if (loop.derivative_filter_s != defaults.loop.derivative_filter_s) j["derivative_filter_s"] = loop.derivative_filter_s;
  if (loop.latency_samples != defaults.loop.latency_samples) j["latency_samples"] = loop.latency_samples;
  if (loop.torque_rate_limit_N_m_s) j["torque_rate_limit_N_m_s"] = *loop.torque_rate_limit_N_m_s;
  if (channel_weights != defaults.channel_weights) {
    j["channel_weights"] = {{"x", channel_weights[0]}, {"y", channel_weights[1]}, {"theta", channel_weights[2]}};
  }
  return j;
}

SimOptions SimOptions::from_json(const nlohmann::json& j, const std::string& file, const std::string& path) {
  const ObjectReader reader(j, file, path);
  SimOptions options;
  options.criterion = criterion_from_string(reader.string("criterion"), reader.where("criterion"));
  options.fractional.method =
      fractional_method_from_string(reader.string("fractional"), reader.where("fractional"));
  options.fractional.memory_length = static_cast<int>(reader.integer("memory_length", 1, 1 << 30));
  options.fractional.block_length = static_cast<int>(reader.integer("block_length", 1, 1 << 30));
  options.fractional.oustaloup_order =
      static_cast<int>(reader.integer("oustaloup_order", 1, kMaxOustaloupOrder));
  options.fractional.band_low_rad_s = reader.number("band_low_rad_s", NumberRule::positive());
  options.fractional.band_high_rad_s = reader.number("band_high_rad_s", NumberRule::positive());
  options.error_cap = reader.number("error_cap", NumberRule::positive());
  // Files written before the offset point (issue 11) have no "controller": the paper's law.
  if (reader.has("controller")) {
    options.controller = ControllerSettings::from_json(reader.field("controller"), reader.where("controller"));
  }
  // Written only where they differ from their defaults (SimOptions::to_json), and absent from
  // every file written before they existed: no filter, no latency, no rate limit, weights 1, 1, 1.
  options.loop.derivative_filter_s =
      reader.optional_number("derivative_filter_s", NumberRule::non_negative()).value_or(0.0);
  if (reader.has("latency_samples")) {
    options.loop.latency_samples = static_cast<int>(reader.integer("latency_samples", 0, kMaxLatencySamples));
  }
  options.loop.torque_rate_limit_N_m_s = reader.optional_number("torque_rate_limit_N_m_s", NumberRule::positive());
  if (const auto weights = reader.optional_object("channel_weights")) {
    options.channel_weights = {weights->number("x", NumberRule::non_negative()),
                               weights->number("y", NumberRule::non_negative()),
                               weights->number("theta", NumberRule::non_negative())};
    weights->finish();
    if (const std::string broken = channel_weights_error(options.channel_weights); !broken.empty()) {
      reader.fail("channel_weights", ": " + broken);
    }
  }
  reader.finish();
  return options;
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

namespace {

using sim::ChannelLanes;
using sim::kChannels;

bool finite_state(double x, double y, double theta, double v, double omega) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta) && std::isfinite(v) &&
         std::isfinite(omega);
}

// One closed-loop run of `count` <= W candidates in lock-step on one scenario, with the lane
// operator `Operator` (lane_operators.hpp), the control law `Law` (lane_laws.hpp) and the lanes'
// plants `Plants` (lane_plants.hpp: NominalLanes, or DrawnLanes for the draws of an uncertainty
// set, `draws` one per lane) chosen once for the run. Unused lanes repeat the first candidate.
// Every sample goes through the same named phases, in this order:
//
//   measure → retire diverged lanes → add costs → control → torques → actuate → trace → integrate
//
// A phase touches only its own part of the state, so that what comes next has one place each.
// A lane's plant lives in `integrate`, its torque limit in `compute_torques`, its latency and
// torque-rate limit in `actuate` (docs/model.md §11), and with pose noise its measured pose (true
// pose + the draw's noise) feeds `control` and `compute_torques`, while `measure` keeps the true
// error for the costs and the divergence rule; without noise the measured pose is the true one,
// read in place. The control law (docs/model.md §2 or §9) is what `control` feeds the operator
// and what `compute_torques` makes of its output, both from the measured pose; the derivative
// filter is `control`'s; the clip to each lane's limit is the simulator's (the actuators'), the
// same for every law. A loop element no lane has costs nothing: its phase is skipped.
template <std::size_t W, class Operator, class Law, class Plants>
class LaneSimulation {
 public:
  LaneSimulation(const CompiledScenario& compiled, const Gains* gains, std::size_t count,
                 const SimOptions& options, const DrawnScenario* const* draws)
      : compiled_(compiled),
        scenario_(compiled.scenario()),
        options_(options),
        samples_(compiled.sample_count()),
        count_(count),
        active_count_(count),
        lane_gains_(lane_gains(gains, count)),
        plants_(compiled, draws, count),
        split_(options.loop.filtered() || plants_.draws_derivative_filter()),
        controller_({lane_gains_, scenario_.robot, scenario_.sample_time_s, options.fractional, samples_, split_}),
        control_robot_(unlimited(scenario_.robot)),
        law_(options.controller, control_robot_),
        costs_(W, CostAccumulator(scenario_.sample_time_s, samples_, options.error_cap)) {
    assert(count >= 1 && count <= W);
    assert(samples_ >= 1);
    if constexpr (Plants::kPoseNoise) {
      pose_.x = noisy_x_;
      pose_.y = noisy_y_;
      pose_.theta = noisy_theta_;
    } else {
      pose_.x = state_.x;
      pose_.y = state_.y;
      pose_.theta = state_.theta;
    }
    std::size_t longest_latency = 0;
    for (std::size_t l = 0; l < W; ++l) {
      active_[l] = l < count;
      state_.x[l] = scenario_.start.x;
      state_.y[l] = scenario_.start.y;
      state_.theta[l] = scenario_.start.theta;
      state_.v[l] = scenario_.start_speed_m_s;
      state_.omega[l] = scenario_.start_yaw_rate_rad_s;
      const LoopElements loop = plants_.loop(l, options.loop);
      const DerivativeFilter filter = DerivativeFilter::of(loop.derivative_filter_s, scenario_.sample_time_s);
      filter_pole_[l] = filter.pole;
      filter_gain_[l] = filter.gain;
      latency_[l] = static_cast<std::size_t>(loop.latency_samples);
      longest_latency = std::max(longest_latency, latency_[l]);
      rate_limited_ = rate_limited_ || loop.torque_rate_limit_N_m_s.has_value();
      rate_step_N_m_[l] = loop.torque_rate_limit_N_m_s ? *loop.torque_rate_limit_N_m_s * scenario_.sample_time_s
                                                       : std::numeric_limits<double>::infinity();
      applied_right_[l] = applied_left_[l] = 0.0;
      for (std::size_t c = 0; c < kChannels; ++c) filtered_[c][l] = 0.0;
    }
    // Row k mod (longest + 1) holds the torques computed at sample k: a lane of latency L reads
    // them L samples later, the longest before they are overwritten.
    if (longest_latency > 0) {
      computed_right_ = sim::LaneMatrix<W>(longest_latency + 1);
      computed_left_ = sim::LaneMatrix<W>(longest_latency + 1);
    }
  }

  // pose_ points into this object.
  LaneSimulation(const LaneSimulation&) = delete;
  LaneSimulation& operator=(const LaneSimulation&) = delete;

  // results[0 … count−1]: each lane's metrics, cost and (if options.record_trace) trace.
  void run(SimResult* results) {
    if (options_.record_trace) {
      for (std::size_t l = 0; l < count_; ++l) results[l].trace.reserve(samples_);
    }
    for (std::size_t k = 0; k < samples_; ++k) {
      const ReferencePoint& ref = compiled_.reference(k);
      measure(k, ref);
      retire_diverged(k, ref);
      if (active_count_ == 0) break;
      add_costs(k);
      control(k, ref);
      compute_torques(ref);
      actuate(k);
      add_effort();
      if (options_.record_trace) record_trace(k, ref, results);
      // The state after the last sample enters no cost: that integration is skipped.
      if (k + 1 < samples_) integrate(k);
    }
    for (std::size_t l = 0; l < count_; ++l) {
      results[l].metrics = costs_[l].metrics();
      results[l].cost = results[l].metrics.cost(options_.criterion, options_.channel_weights);
    }
  }

 private:
  static std::array<Gains, W> lane_gains(const Gains* gains, std::size_t count) {
    std::array<Gains, W> out;
    for (std::size_t l = 0; l < W; ++l) out[l] = gains[l < count ? l : 0];
    return out;
  }

  // The control law's robot: the actuators' clip is each lane's own (plants_.limit).
  static Robot unlimited(Robot robot) {
    robot.tau_max_N_m.reset();
    return robot;
  }

  // The true posture error e = q_d − q of every lane (costs, divergence) and, with pose noise,
  // the measured pose q̂ = q + n and its error ê = q_d − q̂ (the controller's); θ errors wrapped
  // to (−π, π]. Without noise q̂ = q: the controller reads e and the state themselves.
  void measure(std::size_t k, const ReferencePoint& ref) {
    for (std::size_t l = 0; l < W; ++l) {
      error_[0][l] = ref.q[0] - state_.x[l];
      error_[1][l] = ref.q[1] - state_.y[l];
      error_[2][l] = wrap_angle(ref.q[2] - state_.theta[l]);
    }
    if constexpr (Plants::kPoseNoise) {
      for (std::size_t l = 0; l < W; ++l) {
        const double* n = plants_.noise(l, k);
        noisy_x_[l] = state_.x[l] + n[0];
        noisy_y_[l] = state_.y[l] + n[1];
        noisy_theta_[l] = state_.theta[l] + n[2];
        measured_error_[0][l] = ref.q[0] - noisy_x_[l];
        measured_error_[1][l] = ref.q[1] - noisy_y_[l];
        measured_error_[2][l] = wrap_angle(ref.q[2] - noisy_theta_[l]);
      }
    }
  }

  // ê of every lane, as `measure` left it.
  const ChannelLanes<W>& measured_error() const {
    if constexpr (Plants::kPoseNoise) {
      return measured_error_;
    } else {
      return error_;
    }
  }

  // An active lane whose position error passed e_cap, or whose state is not finite, stops here:
  // it is charged e_cap for this and every later sample (CostAccumulator::charge_divergence).
  void retire_diverged(std::size_t k, const ReferencePoint& ref) {
    const double cap = options_.error_cap;
    for (std::size_t l = 0; l < W; ++l) {
      if (!active_[l]) continue;
      const bool finite =
          finite_state(state_.x[l], state_.y[l], state_.theta[l], state_.v[l], state_.omega[l]);
      if (finite && error_[0][l] * error_[0][l] + error_[1][l] * error_[1][l] <= cap * cap) continue;
      costs_[l].charge_divergence(k);
      active_[l] = false;
      --active_count_;
      // A stopped lane goes on as a harmless copy of the reference, so that no NaN or overflow
      // enters the vector arithmetic of the other lanes' registers.
      state_.x[l] = ref.q[0];
      state_.y[l] = ref.q[1];
      state_.theta[l] = ref.q[2];
      state_.v[l] = 0.0;
      state_.omega[l] = 0.0;
      for (std::size_t c = 0; c < kChannels; ++c) error_[c][l] = 0.0;
      if constexpr (Plants::kPoseNoise) {
        noisy_x_[l] = ref.q[0];
        noisy_y_[l] = ref.q[1];
        noisy_theta_[l] = ref.q[2];
        for (std::size_t c = 0; c < kChannels; ++c) measured_error_[c][l] = 0.0;
      }
    }
  }

  void add_costs(std::size_t k) {
    for (std::size_t l = 0; l < W; ++l) {
      if (active_[l]) costs_[l].add(k, {error_[0][l], error_[1][l], error_[2][l]});
    }
  }

  void add_effort() {
    for (std::size_t l = 0; l < W; ++l) {
      if (active_[l]) costs_[l].add_effort(tau_right_[l], tau_left_[l]);
    }
  }

  // u_k = Kp ê_k + Ki I^a[ê]_k + Kd D^b[ê]_k on every channel of the law's error, which it
  // forms from the measured pose; split, u_k = (Kp ê_k + Ki I^a[ê]_k) + D_k with the derivative
  // term filtered, D_k = pole D_{k−1} + gain d_k (loop_elements.hpp).
  void control(std::size_t k, const ReferencePoint& ref) {
    sin_cos_lanes<W>(pose_.theta, pose_.sin_theta, pose_.cos_theta);
    controller_.update(k, law_.controller_error(ref, pose_, measured_error()), u_, derivative_);
    if (!split_) return;
    for (std::size_t c = 0; c < kChannels; ++c) {
#pragma omp simd
      for (std::size_t l = 0; l < W; ++l) {
        filtered_[c][l] = filter_pole_[l] * filtered_[c][l] + filter_gain_[l] * derivative_[c][l];
        u_[c][l] += filtered_[c][l];
      }
    }
  }

  // The law's torques (the nominal robot, no limit) for u_k at the measured pose and the true
  // v, ω, clipped to each lane's actuator limit.
  void compute_torques(const ReferencePoint& ref) {
    law_.torques(ref, pose_, state_, u_, tau_right_, tau_left_);
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      // min(max(τ, −limit), limit) is std::clamp's value, NaN included.
      const double limit = plants_.limit(l);
      tau_right_[l] = std::min(std::max(tau_right_[l], -limit), limit);
      tau_left_[l] = std::min(std::max(tau_left_[l], -limit), limit);
    }
  }

  // The latency and the torque-rate limit (docs/model.md §11): the torques computed L samples ago
  // (0 before the first L samples), each wheel's move from the last applied torque bounded by
  // R T0 (+∞ for a lane without a limit, which then keeps its torque exactly).
  void actuate(std::size_t k) {
    if (computed_right_.rows() > 0) {
      const std::size_t rows = computed_right_.rows();
      double* right = computed_right_.row(k % rows);
      double* left = computed_left_.row(k % rows);
      for (std::size_t l = 0; l < W; ++l) {
        right[l] = tau_right_[l];
        left[l] = tau_left_[l];
      }
      for (std::size_t l = 0; l < W; ++l) {
        const bool in_flight = k >= latency_[l];
        const std::size_t from = in_flight ? (k - latency_[l]) % rows : 0;
        tau_right_[l] = in_flight ? computed_right_.row(from)[l] : 0.0;
        tau_left_[l] = in_flight ? computed_left_.row(from)[l] : 0.0;
      }
    }
    if (!rate_limited_) return;
#pragma omp simd
    for (std::size_t l = 0; l < W; ++l) {
      tau_right_[l] = std::min(std::max(tau_right_[l], applied_right_[l] - rate_step_N_m_[l]),
                               applied_right_[l] + rate_step_N_m_[l]);
      tau_left_[l] = std::min(std::max(tau_left_[l], applied_left_[l] - rate_step_N_m_[l]),
                              applied_left_[l] + rate_step_N_m_[l]);
      applied_right_[l] = tau_right_[l];
      applied_left_[l] = tau_left_[l];
    }
  }

  void record_trace(std::size_t k, const ReferencePoint& ref, SimResult* results) const {
    const double t = static_cast<double>(k) * scenario_.sample_time_s;
    for (std::size_t l = 0; l < count_; ++l) {
      if (!active_[l]) continue;
      results[l].trace.push_back({t, ref.q[0], ref.q[1], ref.q[2], state_.x[l], state_.y[l], state_.theta[l],
                                  error_[0][l], error_[1][l], error_[2][l], state_.v[l], state_.omega[l],
                                  tau_right_[l], tau_left_[l]});
    }
  }

  // Each lane's plant over [t_k, t_k+1] under the held torques and its disturbance (RK4, n_sub
  // steps).
  void integrate(std::size_t k) { plants_.integrate(k, state_, tau_right_, tau_left_); }

  const CompiledScenario& compiled_;
  const Scenario& scenario_;
  const SimOptions& options_;
  const std::size_t samples_;
  const std::size_t count_;  // lanes that carry a candidate: 0 … count_−1
  std::size_t active_count_;
  const std::array<Gains, W> lane_gains_;
  const Plants plants_;                  // each lane's plant, limit, disturbance, noise, loop elements
  const bool split_;                     // the derivative term apart and filtered
  Operator controller_;
  const Robot control_robot_;            // the nominal robot without a limit (the law's)
  Law law_;
  std::vector<CostAccumulator> costs_;   // one per lane
  bool active_[W];                       // not yet diverged (and carrying a candidate)
  StateLanes<W> state_;
  sim::MeasuredPoseLanes<W> pose_;       // q̂ (the state's own arrays without noise), sin, cos θ̂
  double noisy_x_[W], noisy_y_[W], noisy_theta_[W];  // q̂ = q + n (with pose noise)
  ChannelLanes<W> error_, measured_error_, u_;        // e (true), ê (measured: with noise), u
  ChannelLanes<W> derivative_, filtered_;             // split: d_k, and D_k of the filter
  double filter_pole_[W], filter_gain_[W];            // each lane's derivative filter
  std::size_t latency_[W];                            // each lane's L, samples
  sim::LaneMatrix<W> computed_right_, computed_left_;  // torques in flight (some lane's L > 0)
  bool rate_limited_ = false;                         // some lane has a torque-rate limit
  double rate_step_N_m_[W];                           // R T0 (+∞: none)
  double applied_right_[W], applied_left_[W];         // τ_{k−1} (the rate limit's)
  double tau_right_[W], tau_left_[W];
};

// The lane operator is chosen here, once per run …
template <std::size_t W, class Law, class Plants>
void simulate_lanes_of(const CompiledScenario& compiled, const Gains* gains, std::size_t count,
                       const SimOptions& options, SimResult* results, const DrawnScenario* const* draws) {
  switch (options.fractional.method) {
    case FractionalMethod::gl:
    case FractionalMethod::gl_short:
      LaneSimulation<W, sim::GlWindowLanes<W>, Law, Plants>(compiled, gains, count, options, draws).run(results);
      return;
    case FractionalMethod::gl_blocked:
      LaneSimulation<W, sim::GlBlockedLanes<W>, Law, Plants>(compiled, gains, count, options, draws).run(results);
      return;
    case FractionalMethod::gl_fft:
      LaneSimulation<W, sim::GlFftLanes<W>, Law, Plants>(compiled, gains, count, options, draws).run(results);
      return;
    case FractionalMethod::oustaloup:
      LaneSimulation<W, sim::OustaloupLanes<W>, Law, Plants>(compiled, gains, count, options, draws).run(results);
      return;
  }
  throw std::logic_error("simulate_lanes: unknown FractionalMethod");
}

// … beside the lanes' plants: the nominal robot's without draws, each lane's draw with them …
template <std::size_t W, class Law>
void simulate_lanes_with(const CompiledScenario& compiled, const Gains* gains, std::size_t count,
                         const SimOptions& options, SimResult* results, const DrawnScenario* const* draws) {
  if (draws == nullptr) {
    simulate_lanes_of<W, Law, sim::NominalLanes<W>>(compiled, gains, count, options, results, nullptr);
  } else {
    simulate_lanes_of<W, Law, sim::DrawnLanes<W>>(compiled, gains, count, options, results, draws);
  }
}

// … and the control law.
template <std::size_t W>
void simulate_lanes(const CompiledScenario& compiled, const Gains* gains, std::size_t count,
                    const SimOptions& options, SimResult* results,
                    const DrawnScenario* const* draws = nullptr) {
  switch (options.controller.structure) {
    case ControlStructure::paper:
      simulate_lanes_with<W, sim::PaperLaw<W>>(compiled, gains, count, options, results, draws);
      return;
    case ControlStructure::offset_point:
      simulate_lanes_with<W, sim::OffsetPointLaw<W>>(compiled, gains, count, options, results, draws);
      return;
  }
  throw std::logic_error("simulate_lanes: unknown ControlStructure");
}

}  // namespace

SimResult simulate(const CompiledScenario& compiled, const Gains& gains, const SimOptions& options) {
  options.validate(compiled.scenario().sample_time_s);
  SimResult result;
  simulate_lanes<1>(compiled, &gains, 1, options, &result);
  return result;
}

namespace {

// Groups of up to kSimulationLanes runs, lane i of a group being gains[i] (on draws[i] if any).
void simulate_groups(const CompiledScenario& compiled, std::span<const Gains> gains,
                     const DrawnScenario* const* draws, const SimOptions& options,
                     std::span<SimResult> results) {
  for (std::size_t first = 0; first < gains.size(); first += kSimulationLanes) {
    const std::size_t count = std::min(kSimulationLanes, gains.size() - first);
    const DrawnScenario* const* lane_draws = draws != nullptr ? draws + first : nullptr;
    // A lone candidate (NLopt asks for one point at a time) or a small group (the EA's population
    // shrinks to 4) is not worth eight lanes.
    if (count == 1) {
      simulate_lanes<1>(compiled, gains.data() + first, 1, options, results.data() + first, lane_draws);
    } else if (count <= 4) {
      simulate_lanes<4>(compiled, gains.data() + first, count, options, results.data() + first, lane_draws);
    } else {
      simulate_lanes<kSimulationLanes>(compiled, gains.data() + first, count, options,
                                       results.data() + first, lane_draws);
    }
  }
}

void check_slots(const char* what, std::size_t gains, std::size_t slots) {
  if (gains != slots) {
    throw std::logic_error(std::string(what) + ": " + std::to_string(gains) + " gains but " +
                           std::to_string(slots) + " slots");
  }
}

}  // namespace

void simulate_batch(const CompiledScenario& compiled, std::span<const Gains> gains,
                    const SimOptions& options, std::span<SimResult> results) {
  check_slots("simulate_batch", gains.size(), results.size());
  options.validate(compiled.scenario().sample_time_s);
  simulate_groups(compiled, gains, nullptr, options, results);
}

SimResult simulate(const CompiledScenario& compiled, const Gains& gains, const DrawnScenario& draw,
                   const SimOptions& options) {
  SimResult result;
  const DrawnScenario* const draws[1] = {&draw};
  simulate_drawn_batch(compiled, std::span<const Gains>(&gains, 1), draws, options,
                       std::span<SimResult>(&result, 1));
  return result;
}

void simulate_drawn_batch(const CompiledScenario& compiled, std::span<const Gains> gains,
                          std::span<const DrawnScenario* const> draws, const SimOptions& options,
                          std::span<SimResult> results) {
  check_slots("simulate_drawn_batch", gains.size(), results.size());
  check_slots("simulate_drawn_batch", gains.size(), draws.size());
  for (const DrawnScenario* draw : draws) {
    if (draw == nullptr || &draw->compiled() != &compiled) {
      throw std::logic_error("simulate_drawn_batch: a draw of another scenario, or none");
    }
  }
  options.validate(compiled.scenario().sample_time_s);
  simulate_groups(compiled, gains, draws.data(), options, results);
}

}  // namespace fopid
