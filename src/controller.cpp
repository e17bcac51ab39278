#include "fopid/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  const std::size_t length = method_ == FractionalMethod::gl
                                 ? max_samples
                                 : std::min<std::size_t>(max_samples, fractional.memory_length);
  const std::vector<double> integral = grunwald_letnikov_weights(-gains.a, length);
  const std::vector<double> derivative = grunwald_letnikov_weights(gains.b, length);
  const double integral_scale = gains.Ki * std::pow(sample_time_s, gains.a);
  const double derivative_scale = gains.Kd * std::pow(sample_time_s, -gains.b);
  kernel_reversed_.resize(length);
  for (std::size_t j = 0; j < length; ++j) {
    kernel_reversed_[length - 1 - j] =
        integral_scale * integral[j] + derivative_scale * derivative[j] + (j == 0 ? gains.Kp : 0.0);
  }
  for (auto& h : history_) h.resize(max_samples);
}

void FopidController::reset() {
  samples_ = 0;
  for (auto& op : integrals_) op.reset();
  for (auto& op : derivatives_) op.reset();
}

void FopidController::fractional_terms(const std::array<double, 3>& e) {
  if (method_ == FractionalMethod::oustaloup) {
    for (std::size_t c = 0; c < 3; ++c) {
      control_[c] = gains_.Kp * e[c] + gains_.Ki * integrals_[c].step(e[c]) +
                    gains_.Kd * derivatives_[c].step(e[c]);
    }
    return;
  }
  const std::size_t k = samples_;
  for (std::size_t c = 0; c < 3; ++c) history_[c][k] = e[c];
  const std::size_t length = kernel_reversed_.size();
  const std::size_t terms = std::min(k + 1, length);
  const double* kernel = kernel_reversed_.data() + (length - terms);
  const double* hx = history_[0].data() + (k + 1 - terms);
  const double* hy = history_[1].data() + (k + 1 - terms);
  const double* ht = history_[2].data() + (k + 1 - terms);
  double ux = 0.0, uy = 0.0, ut = 0.0;
  // The hot loop of the whole tool. The SIMD reduction order is fixed by the compiled code, so
  // results do not depend on the thread count.
#pragma omp simd reduction(+ : ux, uy, ut)
  for (std::size_t i = 0; i < terms; ++i) {
    ux += kernel[i] * hx[i];
    uy += kernel[i] * hy[i];
    ut += kernel[i] * ht[i];
  }
  control_ = {ux, uy, ut};
}

WheelTorques FopidController::step(const std::array<double, 3>& error, const RobotState& state,
                                   double cos_theta, double sin_theta,
                                   const std::array<double, 3>& reference_acceleration) {
  if (samples_ >= max_samples_) {
    throw std::logic_error("FopidController::step: more samples than max_samples");
  }
  fractional_terms(error);
  ++samples_;
  const double acc_x = reference_acceleration[0] + control_[0];
  const double acc_y = reference_acceleration[1] + control_[1];
  const double acc_theta = reference_acceleration[2] + control_[2];
  const double m = robot_.mass_kg;
  const double d = robot_.cg_offset_m;
  const double force = m * (cos_theta * acc_x + sin_theta * acc_y) + m * d * state.omega * state.omega;
  const double moment = m * d * (sin_theta * acc_x - cos_theta * acc_y) + robot_.inertia_kg_m2 * acc_theta;
  const double half_radius = 0.5 * robot_.wheel_radius_m;
  WheelTorques tau{half_radius * (force + moment / robot_.half_axle_m),
                   half_radius * (force - moment / robot_.half_axle_m)};
  if (robot_.tau_max_N_m) {
    const double limit = *robot_.tau_max_N_m;
    tau.right = std::clamp(tau.right, -limit, limit);
    tau.left = std::clamp(tau.left, -limit, limit);
  }
  return tau;
}

}  // namespace fopid
