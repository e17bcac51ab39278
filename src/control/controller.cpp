#include "fopid/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/summation.hpp"
#include "fopid/support/angles.hpp"
#include "fopid/support/sincos.hpp"

namespace fopid {

namespace {

std::vector<double> reversed(std::vector<double> kernel) {
  std::reverse(kernel.begin(), kernel.end());
  return kernel;
}

}  // namespace

FopidController::FopidController(const Robot& robot, const Gains& gains, double sample_time_s,
                                 const FractionalSettings& fractional, std::size_t max_samples,
                                 const LoopElements& loop, const ControllerSettings& law)
    : robot_(robot),
      gains_(gains),
      method_(fractional.method),
      loop_(loop),
      law_(law),
      filter_(DerivativeFilter::of(loop.derivative_filter_s, sample_time_s)),
      rate_step_N_m_(loop.torque_rate_limit_N_m_s ? *loop.torque_rate_limit_N_m_s * sample_time_s
                                                  : std::numeric_limits<double>::infinity()),
      max_samples_(max_samples),
      in_flight_(static_cast<std::size_t>(std::max(loop.latency_samples, 0))) {
  fractional.validate(sample_time_s);
  loop.validate();
  law.validate();
  if (method_ == FractionalMethod::oustaloup) {
    for (int c = 0; c < 3; ++c) {
      integrals_.emplace_back(-gains.a, sample_time_s, fractional, max_samples);
      derivatives_.emplace_back(gains.b, sample_time_s, fractional, max_samples);
    }
    return;
  }
  const bool split = loop.filtered();
  if (method_ == FractionalMethod::gl_fft) {
    if (split) {
      const SplitKernel parts = split_gl_kernel(gains, sample_time_s, max_samples);
      const std::vector<std::vector<double>> kernels{parts.proportional_integral, parts.derivative};
      fft_.emplace_back(kernels, 3, max_samples);
    } else {
      const std::vector<std::vector<double>> kernels{fused_gl_kernel(gains, sample_time_s, max_samples)};
      fft_.emplace_back(kernels, 3, max_samples);
    }
    return;
  }
  const std::size_t length = method_ == FractionalMethod::gl
                                 ? max_samples
                                 : std::min<std::size_t>(max_samples, fractional.memory_length);
  const auto block = static_cast<std::size_t>(fractional.block_length);
  if (split) {
    const SplitKernel full = split_gl_kernel(gains, sample_time_s, max_samples);
    if (method_ == FractionalMethod::gl_blocked) {
      for (int c = 0; c < 3; ++c) {
        tails_.emplace_back(full.proportional_integral, length, block);
        derivative_tails_.emplace_back(full.derivative, length, block);
      }
    }
    kernel_reversed_ = reversed({full.proportional_integral.begin(), full.proportional_integral.begin() + length});
    derivative_reversed_ = reversed({full.derivative.begin(), full.derivative.begin() + length});
  } else {
    if (method_ == FractionalMethod::gl_blocked) {
      const std::vector<double> full = fused_gl_kernel(gains, sample_time_s, max_samples);
      for (int c = 0; c < 3; ++c) tails_.emplace_back(full, length, block);
    }
    kernel_reversed_ = reversed(fused_gl_kernel(gains, sample_time_s, length));
  }
  for (auto& h : history_) h.resize(max_samples);
}

std::vector<double> fused_gl_kernel(const Gains& gains, double sample_time_s, std::size_t length) {
  const std::vector<double> integral = grunwald_letnikov_weights(-gains.a, length);
  const std::vector<double> derivative = grunwald_letnikov_weights(gains.b, length);
  const double integral_scale = gains.Ki * std::pow(sample_time_s, gains.a);
  const double derivative_scale = gains.Kd * std::pow(sample_time_s, -gains.b);
  std::vector<double> kernel(length);
  for (std::size_t j = 0; j < length; ++j) {
    kernel[j] = integral_scale * integral[j] + derivative_scale * derivative[j] + (j == 0 ? gains.Kp : 0.0);
  }
  return kernel;
}

SplitKernel split_gl_kernel(const Gains& gains, double sample_time_s, std::size_t length) {
  const std::vector<double> integral = grunwald_letnikov_weights(-gains.a, length);
  const std::vector<double> derivative = grunwald_letnikov_weights(gains.b, length);
  const double integral_scale = gains.Ki * std::pow(sample_time_s, gains.a);
  const double derivative_scale = gains.Kd * std::pow(sample_time_s, -gains.b);
  SplitKernel kernel{std::vector<double>(length), std::vector<double>(length)};
  for (std::size_t j = 0; j < length; ++j) {
    kernel.proportional_integral[j] = integral_scale * integral[j] + (j == 0 ? gains.Kp : 0.0);
    kernel.derivative[j] = derivative_scale * derivative[j];
  }
  return kernel;
}

void FopidController::reset() {
  samples_ = 0;
  for (auto& op : integrals_) op.reset();
  for (auto& op : derivatives_) op.reset();
  for (auto& tail : tails_) tail.reset();
  for (auto& tail : derivative_tails_) tail.reset();
  for (auto& fft : fft_) fft.reset();
  filtered_ = {};
  applied_ = {};
}

void FopidController::check_sample() {
  if (samples_ >= max_samples_) {
    throw std::logic_error("FopidController: more samples than max_samples");
  }
  ++samples_;
}

// Σ over the window of `reversed` (the last K samples) plus the blocked tails, per channel, in
// the simulator's order (summation.hpp), vectorised along the history: this controller gives the
// simulator's bits.
void FopidController::sum_kernels(std::size_t k, const std::vector<double>& kernel_reversed,
                                  std::vector<BlockedTail>& tails, std::array<double, 3>& out) {
  const std::size_t length = kernel_reversed.size();
  const std::size_t terms = std::min(k + 1, length);
  const double* kernel = kernel_reversed.data() + (length - terms);
  const double* hx = history_[0].data() + (k + 1 - terms);
  const double* hy = history_[1].data() + (k + 1 - terms);
  const double* ht = history_[2].data() + (k + 1 - terms);
  double u[3][1];
  interleaved_dot_products<1, 3>(kernel, {hx, hy, ht}, terms, u);
  out = {u[0][0], u[1][0], u[2][0]};
  for (std::size_t c = 0; c < tails.size(); ++c) out[c] += tails[c].step(history_[c].data(), k);
}

void FopidController::update_parts(const std::array<double, 3>& e, std::array<double, 3>& proportional_integral,
                                   std::array<double, 3>& derivative) {
  if (!loop_.filtered() && method_ != FractionalMethod::oustaloup) {
    throw std::logic_error("FopidController::update_parts: a GL kernel fused without a derivative filter");
  }
  check_sample();
  if (method_ == FractionalMethod::oustaloup) {
    for (std::size_t c = 0; c < 3; ++c) {
      proportional_integral[c] = gains_.Kp * e[c] + gains_.Ki * integrals_[c].step(e[c]);
      derivative[c] = gains_.Kd * derivatives_[c].step(e[c]);
    }
    return;
  }
  if (method_ == FractionalMethod::gl_fft) {
    // Lanes channel × 2 + part: every channel's error meets both kernels.
    const std::array<double, 6> in = {e[0], e[0], e[1], e[1], e[2], e[2]};
    std::array<double, 6> out{};
    fft_.front().step(in, out);
    proportional_integral = {out[0], out[2], out[4]};
    derivative = {out[1], out[3], out[5]};
    return;
  }
  const std::size_t k = samples_ - 1;
  for (std::size_t c = 0; c < 3; ++c) history_[c][k] = e[c];
  sum_kernels(k, kernel_reversed_, tails_, proportional_integral);
  sum_kernels(k, derivative_reversed_, derivative_tails_, derivative);
}

const std::array<double, 3>& FopidController::update(const std::array<double, 3>& e) {
  if (loop_.filtered()) {
    // u = (Kp e + Ki I^a e) + D, D_k = pole D_{k−1} + gain d_k (loop_elements.hpp).
    std::array<double, 3> derivative{};
    update_parts(e, control_, derivative);
    for (std::size_t c = 0; c < 3; ++c) {
      filtered_[c] = filter_.pole * filtered_[c] + filter_.gain * derivative[c];
      control_[c] += filtered_[c];
    }
    return control_;
  }
  check_sample();
  if (method_ == FractionalMethod::oustaloup) {
    for (std::size_t c = 0; c < 3; ++c) {
      control_[c] = gains_.Kp * e[c] + gains_.Ki * integrals_[c].step(e[c]) +
                    gains_.Kd * derivatives_[c].step(e[c]);
    }
    return control_;
  }
  if (method_ == FractionalMethod::gl_fft) {
    fft_.front().step(e, control_);
    return control_;
  }
  const std::size_t k = samples_ - 1;
  for (std::size_t c = 0; c < 3; ++c) history_[c][k] = e[c];
  sum_kernels(k, kernel_reversed_, tails_, control_);
  return control_;
}

WheelTorques FopidController::actuate(WheelTorques computed) {
  WheelTorques tau = computed;
  if (!in_flight_.empty()) {
    // The ring holds the torques of samples k − L … k − 1; before the first L samples nothing
    // was computed, and the actuators hold 0.
    const std::size_t k = samples_ - 1;
    const std::size_t slot = k % in_flight_.size();
    tau = k >= in_flight_.size() ? in_flight_[slot] : WheelTorques{};
    in_flight_[slot] = computed;
  }
  if (loop_.torque_rate_limit_N_m_s) {
    tau.right = std::min(std::max(tau.right, applied_.right - rate_step_N_m_), applied_.right + rate_step_N_m_);
    tau.left = std::min(std::max(tau.left, applied_.left - rate_step_N_m_), applied_.left + rate_step_N_m_);
  }
  applied_ = tau;
  return tau;
}

WheelTorques FopidController::step(const std::array<double, 3>& error, const RobotState& state,
                                   double cos_theta, double sin_theta,
                                   const std::array<double, 3>& reference_acceleration) {
  const std::array<double, 3>& u = update(error);
  return actuate(computed_torque(robot_, reference_acceleration[0] + u[0], reference_acceleration[1] + u[1],
                                 reference_acceleration[2] + u[2], cos_theta, sin_theta, state.omega));
}

WheelTorques FopidController::control(const ReferencePoint& ref, const RobotState& measured) {
  const SinCos heading = sin_cos(measured.theta);
  if (law_.structure == ControlStructure::paper) {
    const std::array<double, 3> error = {ref.q[0] - measured.x, ref.q[1] - measured.y,
                                         wrap_angle(ref.q[2] - measured.theta)};
    return step(error, measured, heading.cos, heading.sin, ref.ddq);
  }
  const double l = law_.lookahead_m;
  const OffsetPointReference p = offset_point_reference(ref.q, ref.dq, ref.ddq, l);
  const std::array<double, 3>& u =
      update({p.x - (measured.x + l * heading.cos), p.y - (measured.y + l * heading.sin), 0.0});
  return actuate(offset_point_torque(robot_, l, p.ddx + u[0], p.ddy + u[1], heading.cos, heading.sin, measured.v,
                                     measured.omega));
}

}  // namespace fopid
