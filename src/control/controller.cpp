#include "fopid/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/summation.hpp"

namespace fopid {

FopidController::FopidController(const Robot& robot, const Gains& gains, double sample_time_s,
                                 const FractionalSettings& fractional, std::size_t max_samples)
    : robot_(robot), gains_(gains), method_(fractional.method), max_samples_(max_samples) {
  fractional.validate(sample_time_s);
  if (method_ == FractionalMethod::oustaloup) {
    for (int c = 0; c < 3; ++c) {
      integrals_.emplace_back(-gains.a, sample_time_s, fractional, max_samples);
      derivatives_.emplace_back(gains.b, sample_time_s, fractional, max_samples);
    }
    return;
  }
  if (method_ == FractionalMethod::gl_fft) {
    const std::vector<std::vector<double>> kernels{fused_gl_kernel(gains, sample_time_s, max_samples)};
    fft_.emplace_back(kernels, 3, max_samples);
    return;
  }
  const std::size_t length = method_ == FractionalMethod::gl
                                 ? max_samples
                                 : std::min<std::size_t>(max_samples, fractional.memory_length);
  if (method_ == FractionalMethod::gl_blocked) {
    const std::vector<double> full = fused_gl_kernel(gains, sample_time_s, max_samples);
    for (int c = 0; c < 3; ++c) {
      tails_.emplace_back(full, length, static_cast<std::size_t>(fractional.block_length));
    }
  }
  kernel_reversed_ = fused_gl_kernel(gains, sample_time_s, length);
  std::reverse(kernel_reversed_.begin(), kernel_reversed_.end());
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

void FopidController::reset() {
  samples_ = 0;
  for (auto& op : integrals_) op.reset();
  for (auto& op : derivatives_) op.reset();
  for (auto& tail : tails_) tail.reset();
  for (auto& fft : fft_) fft.reset();
}

const std::array<double, 3>& FopidController::update(const std::array<double, 3>& e) {
  if (samples_ >= max_samples_) {
    throw std::logic_error("FopidController: more samples than max_samples");
  }
  ++samples_;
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
  const std::size_t length = kernel_reversed_.size();
  const std::size_t terms = std::min(k + 1, length);
  const double* kernel = kernel_reversed_.data() + (length - terms);
  const double* hx = history_[0].data() + (k + 1 - terms);
  const double* hy = history_[1].data() + (k + 1 - terms);
  const double* ht = history_[2].data() + (k + 1 - terms);
  // The simulator's order (summation.hpp), vectorised along the history: this controller gives
  // the simulator's bits.
  double u[3][1];
  interleaved_dot_products<1, 3>(kernel, {hx, hy, ht}, terms, u);
  control_ = {u[0][0], u[1][0], u[2][0]};
  for (std::size_t c = 0; c < tails_.size(); ++c) control_[c] += tails_[c].step(history_[c].data(), k);
  return control_;
}

WheelTorques FopidController::step(const std::array<double, 3>& error, const RobotState& state,
                                   double cos_theta, double sin_theta,
                                   const std::array<double, 3>& reference_acceleration) {
  const std::array<double, 3>& u = update(error);
  return computed_torque(robot_, reference_acceleration[0] + u[0], reference_acceleration[1] + u[1],
                         reference_acceleration[2] + u[2], cos_theta, sin_theta, state.omega);
}

}  // namespace fopid
