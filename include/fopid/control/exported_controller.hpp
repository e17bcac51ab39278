#pragma once
// The exported controller run as its C header runs it (export.hpp, docs/export.md): the same
// tables, the same state, the same operations in the same order, in the precision of `Real`
// (double or float). `fopid_tune export --precision float` measures the float loss with it, and the
// tests check it against the compiled header.
//
// At every sample, control() takes the reference and the measured pose, v and ω in double (as a
// robot's software has them), forms the law's error in double and hands it to the controller in
// Real (the C test harness does the same), then:
//   GL     u_c = Σ_{j = terms−1 … 0} kernel[j] e_c,k−j (oldest first, one running sum; terms =
//          min(k + 1, window)), + Σ_b block_weight_b · block_sum_b (gl_blocked: each block sum
//          slides, (sum + entering) − leaving);
//   Oust.  each section y = b0 x + b1 x1 + b2 x2 − a1 y1 − a2 y2, the cascade times its gain;
//          u = Kp e + Ki I + Kd D;
//   with a derivative filter, the derivative part apart: u = PI + D, D = pole D + gain d;
//   the law's torques (cos, sin of Real), the clip, the latency ring, the rate limit
//   min(max(τ, τprev − R T0), τprev + R T0).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "fopid/control/export.hpp"
#include "fopid/model/trajectory.hpp"
#include "fopid/model/robot.hpp"

namespace fopid {

template <class Real>
class ExportedController {
 public:
  explicit ExportedController(const ControllerImplementation& implementation)
      : implementation_(implementation),
        kernel_(cast(implementation.kernel)),
        derivative_kernel_(cast(implementation.derivative_kernel)),
        block_weights_(cast(implementation.block_weights)),
        derivative_block_weights_(cast(implementation.derivative_block_weights)),
        integral_sections_(sections(implementation.integral_sections)),
        derivative_sections_(sections(implementation.derivative_sections)) {
    const Robot& robot = implementation.robot;
    mass_ = Real(robot.mass_kg);
    inertia_ = Real(robot.inertia_kg_m2);
    half_axle_ = Real(robot.half_axle_m);
    wheel_radius_ = Real(robot.wheel_radius_m);
    cg_offset_ = Real(robot.cg_offset_m);
    tau_max_ = Real(robot.tau_max_N_m.value_or(0.0));
    lookahead_ = Real(implementation.law.lookahead_m);
    kp_ = Real(implementation.gains.Kp);
    ki_ = Real(implementation.gains.Ki);
    kd_ = Real(implementation.gains.Kd);
    filter_pole_ = Real(implementation.filter.pole);
    filter_gain_ = Real(implementation.filter.gain);
    rate_step_ = Real(implementation.loop.torque_rate_limit_N_m_s.value_or(0.0) * implementation.sample_time_s);
    integral_gain_ = Real(implementation.integral_gain);
    derivative_gain_ = Real(implementation.derivative_gain);
    reset();
  }

  void reset() {
    for (auto& h : history_) h.assign(implementation_.history_length, Real(0));
    for (auto& s : block_sums_) s.assign(implementation_.block_count(), Real(0));
    for (auto& s : integral_state_) s.assign(integral_sections_.size(), {});
    for (auto& s : derivative_state_) s.assign(derivative_sections_.size(), {});
    filtered_ = {};
    in_flight_.assign(static_cast<std::size_t>(implementation_.loop.latency_samples), {});
    applied_ = {};
    filled_ = next_ = samples_ = 0;
  }

  // One sample of the law the gains were tuned for; the torques to hold (N·m).
  std::array<Real, 2> control(const ReferencePoint& ref, const RobotState& measured) {
    if (implementation_.law.structure == ControlStructure::paper) {
      const std::array<Real, 3> error = {Real(ref.q[0] - measured.x), Real(ref.q[1] - measured.y),
                                         wrap(Real(ref.q[2] - measured.theta))};
      const std::array<Real, 3> acceleration = {Real(ref.ddq[0]), Real(ref.ddq[1]), Real(ref.ddq[2])};
      return step(error, Real(measured.theta), Real(measured.omega), acceleration);
    }
    std::array<Real, 3> q, dq, ddq;
    for (std::size_t i = 0; i < 3; ++i) {
      q[i] = Real(ref.q[i]);
      dq[i] = Real(ref.dq[i]);
      ddq[i] = Real(ref.ddq[i]);
    }
    return offset_point_step(q, dq, ddq, Real(measured.x), Real(measured.y), Real(measured.theta), Real(measured.v),
                             Real(measured.omega));
  }

  // fopid_step: the paper's law.
  std::array<Real, 2> step(const std::array<Real, 3>& error, Real theta, Real omega,
                           const std::array<Real, 3>& reference_acceleration) {
    const std::array<Real, 3> u = outer_loop(error);
    const Real c = std::cos(theta), s = std::sin(theta);
    const Real acc_x = reference_acceleration[0] + u[0];
    const Real acc_y = reference_acceleration[1] + u[1];
    const Real acc_theta = reference_acceleration[2] + u[2];
    const Real force = mass_ * (c * acc_x + s * acc_y) + mass_ * cg_offset_ * omega * omega;
    const Real moment = mass_ * cg_offset_ * (s * acc_x - c * acc_y) + inertia_ * acc_theta;
    return actuate(wheel_torques(force, moment));
  }

  // fopid_offset_point_step: the offset point.
  std::array<Real, 2> offset_point_step(const std::array<Real, 3>& q_d, const std::array<Real, 3>& dq_d,
                                        const std::array<Real, 3>& ddq_d, Real x, Real y, Real theta, Real v,
                                        Real omega) {
    const Real l = lookahead_;
    const Real cd = std::cos(q_d[2]), sd = std::sin(q_d[2]), w2 = dq_d[2] * dq_d[2];
    const Real c = std::cos(theta), s = std::sin(theta);
    const std::array<Real, 3> error = {(q_d[0] + l * cd) - (x + l * c), (q_d[1] + l * sd) - (y + l * s), Real(0)};
    const Real pdd_x = ddq_d[0] - l * (ddq_d[2] * sd + w2 * cd);
    const Real pdd_y = ddq_d[1] + l * (ddq_d[2] * cd - w2 * sd);
    const std::array<Real, 3> u = outer_loop(error);
    const Real acc_x = pdd_x + u[0];
    const Real acc_y = pdd_y + u[1];
    const Real v_dot = c * acc_x + s * acc_y + l * omega * omega;
    const Real omega_dot = (-s * acc_x + c * acc_y - v * omega) / l;
    const Real force = mass_ * (v_dot + cg_offset_ * omega * omega);
    const Real moment = inertia_ * omega_dot - mass_ * cg_offset_ * v * omega;
    return actuate(wheel_torques(force, moment));
  }

  // fopid_wrap_angle: into (−π, π].
  static Real wrap(Real angle) {
    const Real pi = Real(std::numbers::pi);
    const Real r = std::remainder(angle, Real(2) * pi);
    return r <= -pi ? r + Real(2) * pi : r;
  }

 private:
  using Section = std::array<Real, 5>;  // b0, b1, b2, a1, a2
  using SectionState = std::array<Real, 4>;  // x1, x2, y1, y2

  static std::vector<Real> cast(const std::vector<double>& values) {
    return std::vector<Real>(values.begin(), values.end());
  }
  static std::vector<Section> sections(const std::vector<Biquad>& biquads) {
    std::vector<Section> out;
    for (const Biquad& b : biquads) out.push_back({Real(b.b0), Real(b.b1), Real(b.b2), Real(b.a1), Real(b.a2)});
    return out;
  }

  // e at `lag` samples before the newest of channel c.
  Real at_lag(std::size_t c, std::size_t newest, std::size_t lag) const {
    const std::size_t h = history_[c].size();
    return history_[c][newest >= lag ? newest - lag : newest + h - lag];
  }

  static Real cascade(const std::vector<Section>& s, std::vector<SectionState>& state, Real gain, Real x) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      SectionState& z = state[i];
      const Real y = s[i][0] * x + s[i][1] * z[0] + s[i][2] * z[1] - s[i][3] * z[2] - s[i][4] * z[3];
      z[1] = z[0];
      z[0] = x;
      z[3] = z[2];
      z[2] = y;
      x = y;
    }
    return gain * x;
  }

  // fopid_control.
  std::array<Real, 3> outer_loop(const std::array<Real, 3>& error) {
    ++samples_;
    const bool filtered = implementation_.loop.filtered();
    std::array<Real, 3> u{};
    if (!implementation_.gl()) {
      for (std::size_t c = 0; c < 3; ++c) {
        const Real integral = cascade(integral_sections_, integral_state_[c], integral_gain_, error[c]);
        const Real derivative = cascade(derivative_sections_, derivative_state_[c], derivative_gain_, error[c]);
        if (filtered) {
          const Real proportional_integral = kp_ * error[c] + ki_ * integral;
          filtered_[c] = filter_pole_ * filtered_[c] + filter_gain_ * (kd_ * derivative);
          u[c] = proportional_integral + filtered_[c];
        } else {
          u[c] = kp_ * error[c] + ki_ * integral + kd_ * derivative;
        }
      }
      return u;
    }
    const std::size_t length = implementation_.history_length;
    const std::size_t newest = next_;
    if (filled_ < length) ++filled_;
    next_ = newest + 1 == length ? 0 : newest + 1;
    const std::size_t terms = std::min(filled_, implementation_.window);
    const std::size_t k = samples_ - 1;
    for (std::size_t c = 0; c < 3; ++c) {
      history_[c][newest] = error[c];
      Real sum = 0, derivative = 0;
      for (std::size_t j = terms; j-- > 0;) {
        const Real e = at_lag(c, newest, j);
        sum += kernel_[j] * e;
        if (filtered) derivative += derivative_kernel_[j] * e;
      }
      if (implementation_.blocked()) {
        const std::size_t window = implementation_.window, block = implementation_.block_length;
        Real tail = 0, derivative_tail = 0;
        for (std::size_t b = 0; b < block_sums_[c].size() && window + b * block <= k; ++b) {
          const std::size_t first = window + b * block;
          const Real leaving = k >= first + block ? at_lag(c, newest, first + block) : Real(0);
          block_sums_[c][b] = (block_sums_[c][b] + at_lag(c, newest, first)) - leaving;
          tail += block_weights_[b] * block_sums_[c][b];
          if (filtered) derivative_tail += derivative_block_weights_[b] * block_sums_[c][b];
        }
        sum += tail;
        derivative += derivative_tail;
      }
      if (filtered) {
        filtered_[c] = filter_pole_ * filtered_[c] + filter_gain_ * derivative;
        u[c] = sum + filtered_[c];
      } else {
        u[c] = sum;
      }
    }
    return u;
  }

  // fopid_wheel_torques: the split (r/2)(F ± N/L), clipped.
  std::array<Real, 2> wheel_torques(Real force, Real moment) const {
    const Real half_radius = Real(0.5) * wheel_radius_;
    Real right = half_radius * (force + moment / half_axle_);
    Real left = half_radius * (force - moment / half_axle_);
    if (implementation_.robot.tau_max_N_m) {
      if (right > tau_max_) right = tau_max_;
      if (right < -tau_max_) right = -tau_max_;
      if (left > tau_max_) left = tau_max_;
      if (left < -tau_max_) left = -tau_max_;
    }
    return {right, left};
  }

  // fopid_actuate: latency, then the rate limit.
  std::array<Real, 2> actuate(std::array<Real, 2> tau) {
    if (!in_flight_.empty()) {
      const std::size_t k = samples_ - 1;
      const std::size_t slot = k % in_flight_.size();
      const std::array<Real, 2> computed = tau;
      tau = k >= in_flight_.size() ? in_flight_[slot] : std::array<Real, 2>{};
      in_flight_[slot] = computed;
    }
    if (implementation_.loop.torque_rate_limit_N_m_s) {
      for (std::size_t w = 0; w < 2; ++w) {
        const Real low = applied_[w] - rate_step_, high = applied_[w] + rate_step_;
        tau[w] = tau[w] < low ? low : tau[w];
        tau[w] = high < tau[w] ? high : tau[w];
      }
    }
    applied_ = tau;
    return tau;
  }

  ControllerImplementation implementation_;
  std::vector<Real> kernel_, derivative_kernel_, block_weights_, derivative_block_weights_;
  std::vector<Section> integral_sections_, derivative_sections_;
  Real mass_, inertia_, half_axle_, wheel_radius_, cg_offset_, tau_max_, lookahead_;
  Real kp_, ki_, kd_, filter_pole_, filter_gain_, rate_step_, integral_gain_, derivative_gain_;
  std::array<std::vector<Real>, 3> history_, block_sums_;
  std::array<std::vector<SectionState>, 3> integral_state_, derivative_state_;
  std::array<Real, 3> filtered_{};
  std::vector<std::array<Real, 2>> in_flight_;
  std::array<Real, 2> applied_{};
  std::size_t filled_ = 0, next_ = 0, samples_ = 0;
};

}  // namespace fopid
