#include "fopid/control/convolution_quadrature.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fopid {

namespace {

// δ(ζ) = p0 + p1 ζ + p2 ζ².
constexpr double kP0 = 1.5, kP1 = -2.0, kP2 = 0.5;

bool whole_non_negative(double alpha) { return alpha >= 0 && alpha == std::floor(alpha); }

}  // namespace

std::vector<double> bdf2_weights(double alpha, std::size_t count) {
  std::vector<double> c(count, 0.0);
  if (count == 0) return c;
  // Miller: for P(ζ)^α with P = Σ_k p_k ζ^k, n p0 c_n = Σ_{k=1..n} ((α + 1) k − n) p_k c_{n−k}.
  c[0] = std::pow(kP0, alpha);
  const std::size_t stencil = bdf2_stencil_length(alpha, count);
  for (std::size_t n = 1; n < stencil; ++n) {
    const double dn = static_cast<double>(n);
    double sum = ((alpha + 1.0) - dn) * kP1 * c[n - 1];
    if (n >= 2) sum += (2.0 * (alpha + 1.0) - dn) * kP2 * c[n - 2];
    c[n] = sum / (dn * kP0);
  }
  return c;
}

std::size_t bdf2_stencil_length(double alpha, std::size_t count) {
  if (!whole_non_negative(alpha)) return count;
  return std::min<std::size_t>(count, 2 * static_cast<std::size_t>(alpha) + 1);
}

std::vector<double> bdf2_operator_weights(double alpha, double step_s, std::size_t count) {
  std::vector<double> w = bdf2_weights(alpha, count);
  const double scale = std::pow(step_s, -alpha);
  for (double& x : w) x *= scale;
  return w;
}

std::complex<double> bdf2_symbol(double omega_rad_s, double step_s) {
  // (3 − ζ)(1 − ζ)/2 at ζ = e^{−jθ}: 1 − ζ = 2 sin(θ/2) e^{j(π − θ)/2} in polar form, which keeps
  // the small factor exact at low θ (no cancellation of 1 − cos θ).
  const double theta = omega_rad_s * step_s;
  const std::complex<double> one_minus = std::polar(2.0 * std::sin(theta / 2), (std::numbers::pi - theta) / 2);
  const std::complex<double> three_minus(3.0 - std::cos(theta), std::sin(theta));
  return three_minus * one_minus / (2.0 * step_s);
}

}  // namespace fopid
