#pragma once
// sin and cos that round the same in every vector lane and in scalar code.
//
// The plant's classic RK4 needs sin and cos of every stage's heading, four times per step, for
// eight candidates in lock-step (docs/model.md §3). A call into the maths library per lane and stage
// would stop the compiler from vectorising the plant across candidates, and the library's
// vector variants (libmvec) round differently from its scalar ones, which would break the rule
// that a candidate simulated alone and in a group of eight gives the same bits. So these
// functions are plain arithmetic, written out here: the compiler emits the same IEEE operations
// whether a loop over lanes runs in vector registers or one lane at a time (the project builds
// with -ffp-contract=off, so no multiply-add is fused in one place and not in another).
//
//  * sin_cos(x): Cody–Waite reduction by π/2 in four parts (exact products for |x| <= 10^8
//    rad: a robot spinning at 10^5 rad/s, as unstable gains make it, gets there in 1000 s),
//    then the Taylor series of sin to r^17 and of cos to r^18 on |r| <= π/4 (truncation below
//    1e-19). Within one ulp of std::sin and std::cos for |x| <= 10 rad, two up to 10^8 rad
//    (tests/support/sincos_test.cpp); beyond that it falls back to std::sin and std::cos, which
//    is still the same in every lane because the choice depends on the lane's own x only.
//  * sin_cos_shifted(at, θ, δ): sin and cos of θ + δ from those of θ, for the RK4 stages and
//    steps, whose headings differ from the one before by δ = f·ω (f = h/2, h/2, h, and the step's
//    increment): the exact rotation by δ, with sin δ and cos δ − 1 from their Taylor series (to
//    δ^9 and δ^10, truncation below 3e-17 relative for |δ| <= 1/8), in 27 operations instead of
//    about 55 for sin_cos. It is cos(θ + δ) of the exact sum θ + δ, where classic RK4 evaluated
//    with std::cos has the rounding of θ + δ itself (half an ulp of the sum). For |δ| > 1/8 (a
//    yaw rate above 12.5 rad/s over a step of h = 0.01 s) it is sin_cos(θ + δ).
//
// The lane versions work on W values at once (W = 1, 4, 8), with lane l equal to the scalar
// function of lane l bit for bit.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace fopid {

struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
};

// |x| up to which sin_cos uses its own reduction (rad); beyond it, std::sin and std::cos.
inline constexpr double kSinCosReductionLimit = 1e8;
// |δ| up to which sin_cos_shifted rotates; beyond it, sin_cos(θ + δ).
inline constexpr double kSinCosShiftLimit = 0.125;

namespace sincos_detail {

// π/2 = kHalfPi1 + kHalfPi2 + kHalfPi3 + kHalfPi4 to 125 bits; the first three have 24
// significant bits, so their products with n are exact for |n| < 2^29 (|x| < 8.4·10^8).
inline constexpr double kHalfPi1 = 0x1.921fb6p+0;
inline constexpr double kHalfPi2 = -0x1.777a5cp-25;
inline constexpr double kHalfPi3 = -0x1.ee59dap-50;
inline constexpr double kHalfPi4 = 0x1.98a2e03707345p-77;
inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
// Adding and subtracting 1.5·2^52 rounds to the nearest integer (ties to even) for |y| < 2^51,
// and leaves that integer in the low bits of the sum's representation.
inline constexpr double kRoundingShift = 0x1.8p52;

// sin and cos of r, |r| <= π/4 (a little beyond is fine): Taylor series in z = r².
inline SinCos sin_cos_kernel(double r) {
  const double z = r * r;
  double s = 1.0 / 355687428096000.0;  // 1/17!
  s = s * z - 1.0 / 1307674368000.0;   // 1/15!
  s = s * z + 1.0 / 6227020800.0;      // 1/13!
  s = s * z - 1.0 / 39916800.0;        // 1/11!
  s = s * z + 1.0 / 362880.0;          // 1/9!
  s = s * z - 1.0 / 5040.0;
  s = s * z + 1.0 / 120.0;
  s = s * z - 1.0 / 6.0;
  double c = 1.0 / 6402373705728000.0;  // 1/18!
  c = c * z - 1.0 / 20922789888000.0;   // 1/16!
  c = c * z + 1.0 / 87178291200.0;      // 1/14!
  c = c * z - 1.0 / 479001600.0;        // 1/12!
  c = c * z + 1.0 / 3628800.0;          // 1/10!
  c = c * z - 1.0 / 40320.0;
  c = c * z + 1.0 / 720.0;
  c = c * z - 1.0 / 24.0;
  c = c * z + 0.5;
  // The small corrections are added last, to r and to 1, so that they round once.
  return {r + r * (z * s), 1.0 - z * c};
}

// The branch-free part of sin_cos, for |x| <= kSinCosReductionLimit.
inline SinCos sin_cos_reduced(double x) {
  const double shifted = x * kTwoOverPi + kRoundingShift;
  const double n = shifted - kRoundingShift;
  const double r = (((x - n * kHalfPi1) - n * kHalfPi2) - n * kHalfPi3) - n * kHalfPi4;
  const SinCos k = sin_cos_kernel(r);
  // x = n·π/2 + r: the quadrant n mod 4 swaps and negates.
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(shifted) & 3u;
  const double sin_r = (quadrant & 1u) != 0 ? k.cos : k.sin;
  const double cos_r = (quadrant & 1u) != 0 ? k.sin : k.cos;
  return {(quadrant & 2u) != 0 ? -sin_r : sin_r, ((quadrant + 1u) & 2u) != 0 ? -cos_r : cos_r};
}

inline bool reducible(double x) { return std::abs(x) <= kSinCosReductionLimit; }

// sin and cos of θ + δ from `at` = (sin θ, cos θ), |δ| <= kSinCosShiftLimit.
inline SinCos rotate(SinCos at, double delta) {
  const double z = delta * delta;
  double s = 1.0 / 362880.0;  // sin δ = δ + δ z s(z), to δ^9
  s = s * z - 1.0 / 5040.0;
  s = s * z + 1.0 / 120.0;
  s = s * z - 1.0 / 6.0;
  double c = -1.0 / 3628800.0;  // cos δ − 1 = z c(z), to δ^10
  c = c * z + 1.0 / 40320.0;
  c = c * z - 1.0 / 720.0;
  c = c * z + 1.0 / 24.0;
  c = c * z - 0.5;
  const double cos_minus_one = z * c;
  const double sin_delta = delta + delta * (z * s);
  // sin(θ+δ) = sin θ + (sin θ (cos δ − 1) + cos θ sin δ), and likewise cos: the corrections
  // are small, so adding them to sin θ and cos θ last rounds once.
  return {at.sin + (at.sin * cos_minus_one + at.cos * sin_delta),
          at.cos + (at.cos * cos_minus_one - at.sin * sin_delta)};
}

inline bool shiftable(double delta) { return std::abs(delta) <= kSinCosShiftLimit; }

}  // namespace sincos_detail

// sin x and cos x (x in rad, any value; NaN and ±inf give NaN).
inline SinCos sin_cos(double x) {
  if (sincos_detail::reducible(x)) return sincos_detail::sin_cos_reduced(x);
  return {std::sin(x), std::cos(x)};
}

// sin and cos of θ + δ, given `at` = sin_cos(θ).
inline SinCos sin_cos_shifted(SinCos at, double theta, double delta) {
  if (sincos_detail::shiftable(delta)) return sincos_detail::rotate(at, delta);
  return sin_cos(theta + delta);
}

// sin_cos(x[l]) for the W lanes: the arithmetic runs as one vector loop; the rare lanes beyond
// the reduction limit are redone one by one.
template <std::size_t W>
inline void sin_cos_lanes(const double* x, double* sin, double* cos) {
  // An integer flag: GCC does not vectorise a bool || reduction.
  unsigned beyond = 0;
#pragma omp simd reduction(| : beyond)
  for (std::size_t l = 0; l < W; ++l) {
    const SinCos v = sincos_detail::sin_cos_reduced(x[l]);
    sin[l] = v.sin;
    cos[l] = v.cos;
    beyond |= sincos_detail::reducible(x[l]) ? 0u : 1u;
  }
  if (beyond == 0) return;
  for (std::size_t l = 0; l < W; ++l) {
    if (sincos_detail::reducible(x[l])) continue;
    sin[l] = std::sin(x[l]);
    cos[l] = std::cos(x[l]);
  }
}

// sin_cos_shifted({sin0[l], cos0[l]}, theta[l], delta[l]) for the W lanes. If a lane is beyond
// the shift limit (a robot spinning fast: common among a population's unstable candidates),
// sin_cos of θ + δ is computed for all W in one vector loop and kept where needed (gathering the
// far lanes into a shorter loop measured slower).
template <std::size_t W>
inline void sin_cos_shifted_lanes(const double* sin0, const double* cos0, const double* theta,
                                  const double* delta, double* sin, double* cos) {
  unsigned beyond = 0;
#pragma omp simd reduction(| : beyond)
  for (std::size_t l = 0; l < W; ++l) {
    const SinCos v = sincos_detail::rotate({sin0[l], cos0[l]}, delta[l]);
    sin[l] = v.sin;
    cos[l] = v.cos;
    beyond |= sincos_detail::shiftable(delta[l]) ? 0u : 1u;
  }
  if (beyond == 0) return;
  double angle[W], far_sin[W], far_cos[W];
  for (std::size_t l = 0; l < W; ++l) angle[l] = theta[l] + delta[l];
  sin_cos_lanes<W>(angle, far_sin, far_cos);
#pragma omp simd
  for (std::size_t l = 0; l < W; ++l) {
    if (!sincos_detail::shiftable(delta[l])) {
      sin[l] = far_sin[l];
      cos[l] = far_cos[l];
    }
  }
}

}  // namespace fopid
