#pragma once
// What a real control loop adds to the ideal one (docs/model.md §11): a first-order filter on the
// derivative term, a measurement-to-torque latency of whole samples, and a torque-rate limit per
// wheel. Each is off by default, and off it changes no bit of any run.
//
// At sample k, with d_k = Kd D^b[e]_k the derivative term and τ*_k the clipped torque the control
// law computes from the measurement of sample k:
//   derivative filter  D_k = a D_{k−1} + (1 − a) d_k,  a = τf / (τf + T0),  D_{−1} = 0
//                      (the backward-difference form of 1 / (τf s + 1), as GL's order 1 is the
//                      backward difference); u_k = Kp e_k + Ki I^a[e]_k + D_k. τf = 0: no filter,
//                      the fused kernel of controller.hpp.
//   latency            the torque computed at sample k is applied from sample k + L on:
//                      τ_k = τ*_{k−L}, and τ_k = 0 for k < L (nothing was computed yet).
//   torque-rate limit  each wheel's torque moves by at most R T0 from one sample to the next:
//                      τ_k = min(max(τ_k, τ_{k−1} − R T0), τ_{k−1} + R T0), τ_{−1} = 0 (at rest).
#include <optional>

namespace fopid {

// The largest latency, in samples: beyond any real loop's, and it bounds a delay line's memory.
inline constexpr int kMaxLatencySamples = 1000;

struct LoopElements {
  double derivative_filter_s = 0.0;                  // τf, s; >= 0 (0: no filter)
  int latency_samples = 0;                           // L, whole samples; in [0, kMaxLatencySamples]
  std::optional<double> torque_rate_limit_N_m_s;     // R, N·m/s per wheel; > 0 (none: unlimited)

  bool filtered() const { return derivative_filter_s > 0.0; }
  // Throws InputError naming the field, e.g. "LoopElements::latency_samples = -1: must be in
  // [0, 1000] (whole samples)".
  void validate() const;
  bool operator==(const LoopElements&) const = default;
};

// The filter's coefficients for T0: D_k = pole D_{k−1} + gain d_k, pole = τf/(τf + T0),
// gain = T0/(τf + T0) (pole 0 and gain 1 without a filter).
struct DerivativeFilter {
  double pole = 0.0;
  double gain = 1.0;
  static DerivativeFilter of(double derivative_filter_s, double sample_time_s);
};

}  // namespace fopid
