#pragma once
// The digital computed-torque controller with a fractional PI^a D^b outer loop (docs/model.md §2),
// usable on its own: one sample in (posture error, measured state, reference acceleration),
// wheel torques out. Call step() once per sample period T0 and hold the torques in between.
//
//   u_k   = Kp e_k + Ki I^a[e]_k + Kd D^b[e]_k        (each channel x, y, θ; same gains)
//   acc_k = q_d''(t_k) + u_k
//   F = m (cosθ acc_x + sinθ acc_y) + m d ω²,  N = m d (sinθ acc_x − cosθ acc_y) + I acc_θ
//   τR = (r/2)(F + N/L),  τL = (r/2)(F − N/L),  each clipped to ±tau_max if the robot has one
//   (wheel_torques.hpp, shared with the offset point).
//
// With the Grünwald–Letnikov methods the two fractional sums share the error history, so they are
// fused into one kernel c_j = Kp δ_j0 + Ki T0^a w_j(−a) + Kd T0^−b w_j(b) and one dot product
// per channel; with a = b = 1 this is the classic discrete PID (rectangle-rule integral,
// backward-difference derivative) up to rounding. The dot products are summed in the
// simulator's order (eight partial sums, src/control/summation.hpp), so this controller's u_k
// and torques equal those of fopid::simulate bit for bit for the same errors and heading.
#include <array>
#include <cstddef>
#include <vector>

#include "fopid/control/fractional.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/control/online_convolution.hpp"
#include "fopid/control/wheel_torques.hpp"
#include "fopid/model/robot.hpp"

namespace fopid {

// The fused Grünwald–Letnikov kernel c_0 … c_{length−1} of the gains (c_0 includes Kp).
std::vector<double> fused_gl_kernel(const Gains& gains, double sample_time_s, std::size_t length);

// The computed-torque law for the commanded acceleration (acc_x, acc_y, acc_θ) at heading
// (cos θ, sin θ) and yaw rate ω, clipped to ±tau_max if the robot has one. Inline so that the
// lock-step simulator (simulate.cpp) vectorises it across candidates.
inline WheelTorques computed_torque(const Robot& robot, double acc_x, double acc_y, double acc_theta,
                                    double cos_theta, double sin_theta, double omega) {
  const double m = robot.mass_kg;
  const double d = robot.cg_offset_m;
  const double force = m * (cos_theta * acc_x + sin_theta * acc_y) + m * d * omega * omega;
  const double moment = m * d * (sin_theta * acc_x - cos_theta * acc_y) + robot.inertia_kg_m2 * acc_theta;
  return wheel_torques(robot, force, moment);
}

class FopidController {
 public:
  // `max_samples`: how many step() calls the controller will get (its error history is allocated
  // once, here). Throws InputError for bad fractional settings.
  FopidController(const Robot& robot, const Gains& gains, double sample_time_s,
                  const FractionalSettings& fractional, std::size_t max_samples);

  // Forgets the error history (a new run from t = 0).
  void reset();

  // One control sample. `error` = q_d − q with e_θ wrapped to (−π, π]; `cos_theta`, `sin_theta`
  // of the measured heading. Throws std::logic_error past max_samples.
  WheelTorques step(const std::array<double, 3>& error, const RobotState& state, double cos_theta,
                    double sin_theta, const std::array<double, 3>& reference_acceleration);

  // The outer loop alone: feeds e_k and returns u_k (m/s², m/s², rad/s²), without torques.
  // step() calls it; call one or the other once per sample.
  const std::array<double, 3>& update(const std::array<double, 3>& error);

  // u_k of the last step (m/s², m/s², rad/s²).
  const std::array<double, 3>& last_control() const { return control_; }

 private:
  Robot robot_;
  Gains gains_;
  FractionalMethod method_;
  std::size_t max_samples_;
  std::size_t samples_ = 0;
  // GL methods: the fused kernel stored reversed, so the sum over the history runs forward in
  // memory: u_c = Σ_i kernel_reversed[K−1−(k−i)] e_c,i over the last K samples.
  std::vector<double> kernel_reversed_;
  std::array<std::vector<double>, 3> history_;
  // gl_blocked: the older history of each channel.
  std::vector<BlockedTail> tails_;
  // gl_fft: the fused kernel over the whole run, convolved online with the three channels.
  std::vector<OnlineConvolution> fft_;
  // Oustaloup: one integral and one derivative operator per channel.
  std::vector<FractionalOperator> integrals_;
  std::vector<FractionalOperator> derivatives_;
  std::array<double, 3> control_{};
};

}  // namespace fopid
