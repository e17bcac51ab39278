#pragma once
// Independent references for the loop-analysis tests: polynomial roots (Durand–Kerner, checked
// by their residuals) and the idealised discrete closed loop run in the time domain.
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "fopid/control/controller.hpp"
#include "fopid/control/gains.hpp"

namespace fopid::loop_test {

// Roots of c[0] x^n + c[1] x^{n−1} + … + c[n] (c[0] ≠ 0, simple roots), by the Durand–Kerner
// iteration; throws std::runtime_error unless every root's residual is at rounding level.
inline std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& c) {
  using C = std::complex<double>;
  const std::size_t n = c.size() - 1;
  const auto p = [&](C x) {
    C v = c[0];
    for (std::size_t i = 1; i <= n; ++i) v = v * x + c[i];
    return v / c[0];
  };
  double bound = 0;  // every root lies within 1 + max |c_i / c_0|
  for (std::size_t i = 1; i <= n; ++i) bound = std::max(bound, std::fabs(c[i] / c[0]));
  std::vector<C> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = std::pow(C(0.4, 0.9), static_cast<double>(i)) * (0.5 + 0.5 * bound);
  for (int iteration = 0; iteration < 5000; ++iteration) {
    double change = 0;
    for (std::size_t i = 0; i < n; ++i) {
      C denominator = 1.0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) denominator *= r[i] - r[j];
      }
      const C step = p(r[i]) / denominator;
      r[i] -= step;
      change = std::max(change, std::abs(step) / (1.0 + std::abs(r[i])));
    }
    if (change < 1e-15) break;
  }
  for (const C& x : r) {
    double scale = 0;  // Σ |c_i x^{n−i}|: the size of the rounding in p(x)
    for (std::size_t i = 0; i <= n; ++i) scale += std::fabs(c[i] / c[0]) * std::pow(std::abs(x), static_cast<double>(n - i));
    if (std::abs(p(x)) > 1e-10 * scale) throw std::runtime_error("polynomial_roots: no convergence");
  }
  return r;
}

// The characteristic polynomial of the discrete integer PID loop (a = b = 1):
// 1 + C(z) G(z) = 0 with C = Kp + Ki T0 z/(z − 1) + (Kd/T0)(z − 1)/z, G = T0²(z + 1)/(2(z − 1)²),
// times 2 z (z − 1)³: 2 z (z − 1)³ + T0² (z + 1) (q2 z² + q1 z + q0).
inline std::vector<double> discrete_pid_polynomial(const Gains& g, double T0) {
  const double q2 = g.Kp + g.Ki * T0 + g.Kd / T0, q1 = -g.Kp - 2.0 * g.Kd / T0, q0 = g.Kd / T0;
  const double h = T0 * T0;
  return {2.0, -6.0 + h * q2, 6.0 + h * (q1 + q2), -2.0 + h * (q0 + q1), h * q0};
}

// The idealised discrete loop in the time domain: a double integrator under a zero-order hold,
// the full-memory GL controller (direct sum) on e = −position, from position 1 at rest. Returns
// the largest |position| over the last quarter of `samples` divided by that over the second
// quarter: < 1 when the closed loop decays, > 1 when it grows.
inline double envelope_growth(const Gains& gains, double T0, std::size_t samples) {
  const std::vector<double> kernel = fused_gl_kernel(gains, T0, samples);
  std::vector<double> errors;
  errors.reserve(samples);
  double position = 1.0, velocity = 0.0, second = 0.0, last = 0.0;
  for (std::size_t k = 0; k < samples; ++k) {
    errors.push_back(-position);
    double u = 0.0;
    for (std::size_t i = 0; i <= k; ++i) u += kernel[k - i] * errors[i];
    position += T0 * velocity + 0.5 * T0 * T0 * u;
    velocity += T0 * u;
    if (4 * k >= samples && 4 * k < 2 * samples) second = std::max(second, std::fabs(position));
    if (4 * k >= 3 * samples) last = std::max(last, std::fabs(position));
  }
  return last / second;
}

// The discrete open loop as the controller runs, by a second numeric method: L(z) = C(z) G(z) from
// the impulse responses themselves — C's the fused GL kernel the simulator convolves (`kernel`,
// c_0 … c_{N−1}), G's the pulse response of the double integrator under the hold, g_k = T0² (2k − 1)/2
// for k >= 1 — as Σ c_j z^−j · Σ g_k z^−k at z = r e^{jωT0} with r = 1 + ε (Abel summation: the
// sums converge geometrically off the unit circle), extrapolated to r = 1 by Richardson from
// ε and 2ε. `kernel` must be long enough that r^−N is negligible (N ε >= 40).
inline std::complex<double> kernel_loop_response(const std::vector<double>& kernel, double T0, double omega_rad_s,
                                                 double epsilon) {
  using C = std::complex<double>;
  const auto at = [&](double eps) {
    const C w = std::polar(1.0 / (1.0 + eps), -omega_rad_s * T0);  // z^−1
    C controller = 0.0, plant = 0.0, power = 1.0;                   // power = z^−j
    for (std::size_t j = 0; j < kernel.size(); ++j) {
      controller += kernel[j] * power;
      if (j > 0) plant += (0.5 * T0 * T0 * (2.0 * static_cast<double>(j) - 1.0)) * power;
      power *= w;
    }
    return controller * plant;
  };
  return 2.0 * at(epsilon) - at(2.0 * epsilon);
}

inline Gains scaled(Gains g, double factor) {
  g.Kp *= factor;
  g.Ki *= factor;
  g.Kd *= factor;
  return g;
}

}  // namespace fopid::loop_test
