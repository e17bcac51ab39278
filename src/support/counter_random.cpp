#include "fopid/support/counter_random.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace fopid {

double CounterKey::normal() const noexcept { return standard_normal_quantile(uniform()); }

double standard_normal_cdf(double x) noexcept {
  // erfc keeps its relative precision for large arguments, so Φ(−37) ≈ 6e-300 is still accurate;
  // 1 − 0.5 erfc(x/√2) would lose it.
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

namespace {

// Φ⁻¹(p) for 0 < p <= 1/2 by Acklam's approximation, and p / φ(x) at that x (for the
// refinement), computed as exp(ln p + x²/2) in the tail so that it neither overflows nor
// underflows down to the smallest denormal p.
struct Estimate {
  double x;
  double p_over_density;
};

Estimate acklam_lower_half(double p) {
  constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                          1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                          6.680131188771972e+01,  -1.328068155288572e+01};
  constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                          -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                          3.754408661907416e+00};
  constexpr double kTail = 0.02425;  // where the tail approximation takes over
  const double sqrt_two_pi = std::sqrt(2.0 * std::numbers::pi);
  if (p < kTail) {
    const double log_p = std::log(p);
    const double q = std::sqrt(-2.0 * log_p);
    const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    return {x, sqrt_two_pi * std::exp(log_p + 0.5 * x * x)};
  }
  const double q = p - 0.5;
  const double r = q * q;
  const double x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
                   (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  return {x, sqrt_two_pi * p * std::exp(0.5 * x * x)};
}

}  // namespace

double standard_normal_quantile(double p) noexcept {
  if (!(p > 0.0 && p < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  // 1 − p is exact for p >= 1/2 (Sterbenz), so the mirror costs no precision.
  if (p > 0.5) return -standard_normal_quantile(1.0 - p);
  const Estimate e = acklam_lower_half(p);
  // One Halley step on Φ(x) − p = 0. The error is taken relative to p, (Φ(x)/p − 1) p/φ(x):
  // Φ(x) − p itself would be a denormal number, and lose its digits, for p below ~1e-290.
  const double step = (standard_normal_cdf(e.x) / p - 1.0) * e.p_over_density;
  return e.x - step / (1.0 + 0.5 * e.x * step);
}

}  // namespace fopid
