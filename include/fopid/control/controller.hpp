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
//
// What a real loop adds (loop_elements.hpp, docs/model.md §11), as the simulator runs it: with a
// derivative filter the derivative term is summed apart (the kernel split in two:
// split_gl_kernel) and filtered, u_k = (Kp e_k + Ki I^a[e]_k) + D_k; the latency and the
// torque-rate limit act on the torques (actuate), after the law and its clip.
#include <array>
#include <cstddef>
#include <vector>

#include "fopid/control/control_structure.hpp"
#include "fopid/control/fractional.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/control/loop_elements.hpp"
#include "fopid/control/online_convolution.hpp"
#include "fopid/control/wheel_torques.hpp"
#include "fopid/model/robot.hpp"
#include "fopid/model/trajectory.hpp"

namespace fopid {

// The fused Grünwald–Letnikov kernel c_0 … c_{length−1} of the gains (c_0 includes Kp).
std::vector<double> fused_gl_kernel(const Gains& gains, double sample_time_s, std::size_t length);

// The fused kernel in two parts, for a filtered derivative term: the proportional and integral
// part Kp δ_j0 + Ki T0^a w_j(−a) and the derivative part Kd T0^−b w_j(b) (whose sum is
// fused_gl_kernel up to rounding).
struct SplitKernel {
  std::vector<double> proportional_integral;
  std::vector<double> derivative;
};
SplitKernel split_gl_kernel(const Gains& gains, double sample_time_s, std::size_t length);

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
  // once, here). `law` is the control law control() applies; `loop` the derivative filter, the
  // latency and the torque-rate limit. Throws InputError for bad fractional settings, law or
  // loop elements.
  FopidController(const Robot& robot, const Gains& gains, double sample_time_s,
                  const FractionalSettings& fractional, std::size_t max_samples, const LoopElements& loop = {},
                  const ControllerSettings& law = {});

  // Forgets the error history, the filter's state and the torques in flight (a new run from
  // t = 0).
  void reset();

  // One control sample of either law, as the simulator runs it (docs/model.md §2, §9, §11):
  // from the reference at this sample and the measured pose, v and ω, the error the law feeds
  // the FOPID (cos θ and sin θ by sin_cos, the simulator's), u, the law's torques clipped to the
  // robot's limit, then actuate(). Returns the torques to hold until the next sample. Throws
  // std::logic_error past max_samples.
  WheelTorques control(const ReferencePoint& reference, const RobotState& measured);

  // One sample of the paper's law. `error` = q_d − q with e_θ wrapped to (−π, π]; `cos_theta`,
  // `sin_theta` of the measured heading. update(), the computed torque clipped to the robot's
  // limit, then actuate(). Throws std::logic_error past max_samples.
  WheelTorques step(const std::array<double, 3>& error, const RobotState& state, double cos_theta,
                    double sin_theta, const std::array<double, 3>& reference_acceleration);

  // The outer loop alone: feeds e_k and returns u_k (m/s², m/s², rad/s²), the derivative term
  // filtered, without torques. step() and control() call it; call one of them once per sample.
  const std::array<double, 3>& update(const std::array<double, 3>& error);

  // The outer loop's two parts, for a filtered derivative term (what update() filters and adds):
  // feeds e_k, writes Kp e_k + Ki I^a[e]_k to `proportional_integral` and Kd D^b[e]_k to
  // `derivative`. Only for a controller whose loop has a derivative filter, or of the Oustaloup
  // operator (whose two parts are apart anyway); std::logic_error otherwise. Call it instead of
  // update().
  void update_parts(const std::array<double, 3>& error, std::array<double, 3>& proportional_integral,
                    std::array<double, 3>& derivative);

  // The latency and the torque-rate limit (loop_elements.hpp) on the torques the law computed at
  // this sample (clipped): the torques to apply now. Call once per sample, after update().
  WheelTorques actuate(WheelTorques computed);

  // u_k of the last step (m/s², m/s², rad/s²).
  const std::array<double, 3>& last_control() const { return control_; }

 private:
  void check_sample();
  void sum_kernels(std::size_t k, const std::vector<double>& reversed, std::vector<BlockedTail>& tails,
                   std::array<double, 3>& out);

  Robot robot_;
  Gains gains_;
  FractionalMethod method_;
  LoopElements loop_;
  ControllerSettings law_;
  DerivativeFilter filter_;
  double rate_step_N_m_ = 0.0;  // R T0 (the rate limit's largest change per sample)
  std::size_t max_samples_;
  std::size_t samples_ = 0;
  // GL methods: the fused kernel (or with a filter its proportional-integral part) stored
  // reversed, so the sum over the history runs forward in memory: u_c = Σ_i
  // kernel_reversed[K−1−(k−i)] e_c,i over the last K samples; and with a filter the derivative
  // part likewise.
  std::vector<double> kernel_reversed_, derivative_reversed_;
  std::array<std::vector<double>, 3> history_;
  // gl_blocked: the older history of each channel (with a filter: then that of the derivative).
  std::vector<BlockedTail> tails_, derivative_tails_;
  // gl_fft: the fused kernel (or its two parts) over the whole run, convolved online with the
  // three channels.
  std::vector<OnlineConvolution> fft_;
  // Oustaloup: one integral and one derivative operator per channel.
  std::vector<FractionalOperator> integrals_;
  std::vector<FractionalOperator> derivatives_;
  std::array<double, 3> control_{};
  std::array<double, 3> filtered_{};                 // D_{k−1} of each channel
  std::vector<WheelTorques> in_flight_;              // the last L computed torques, a ring
  WheelTorques applied_{};                           // τ_{k−1}
};

}  // namespace fopid
