#pragma once
// Closed-loop stability of the idealised channel by the Nyquist criterion (argument principle).
//
// The closed loop is unstable when 1 + L has a zero in the region R: Re s ≥ 0 (continuous, on the
// principal sheet of the fractional powers) or |z| ≥ 1 (discrete). 1 + L is analytic in R except
// at the open loop's pole, s = 0 or z = 1, where the double integrator and the fractional
// integrator s^−a sit (a pole of order 2 + a: a branch point, not a pole, when a is not whole). The
// contour is R's boundary with that point cut out by a small arc *into* R:
//   continuous: s = jω for ω from −R to −ε and ε to R, the arc s = ε e^{jφ} for φ from π/2 down
//               to −π/2 (through s = ε), and the large arc s = R e^{jφ}, φ from −π/2 to π/2;
//   discrete:   the unit circle z = e^{jθ} for θ from δ to 2π − δ, and the arc
//               z = 1 + |e^{jδ} − 1| e^{jφ}, φ from (π + δ)/2 down to −(π + δ)/2 (through
//               z = 1 + ε, outside the circle), δ = ε T0;
// with ε = band_low_rad_s and R = band_high_rad_s. Both arcs are computed exactly (L at points
// off the boundary, OpenLoop::at_offset), not by the pole's asymptote. Walking the contour with R
// on the left, the number of zeros of 1 + L inside is the number of turns of 1 + L around 0:
//   Z = (Δarg(1+L) over the arcs − 2 Δarg(1+L) for ω from ε to the band's top) / 2π,
// the lower half of the contour being the mirror image of the upper one (real coefficients).
// Z counts zeros with ε < |s| < R (continuous), or outside the disk of radius ε around z = 1.
#include "fopid/analysis/open_loop.hpp"

namespace fopid {

// A plant's loop (OpenLoop's second kind) may have open-loop poles inside the contour: the plant's
// unstable poles P, the zeros of its denominator there, counted by the same contour's turns of
// the denominator; then Z = (turns of 1 + L) + P. The robot loop has none.
struct NyquistResult {
  int unstable_closed_loop_poles = 0;  // Z
  int open_loop_unstable_poles = 0;    // P
  // 1 + L vanishes on the contour as far as doubles tell: poles on the stability boundary.
  bool marginal = false;
  // The controller has no gain at zero frequency (Kp = Ki = 0): C(0) = 0 cancels a pole of the
  // double integrator, which stays in the closed loop (x'' = disturbance is not corrected).
  bool uncontrolled_origin = false;
  // Z = 0, not marginal, origin controlled.
  bool stable = false;
};

// P, the plant's open-loop poles inside the contour of `settings` (0 for the robot's loop). Throws
// InputError for a plant pole on the stability boundary other than s = 0, which the count does not
// take.
int open_loop_unstable_poles(const OpenLoop& loop, const LoopAnalysisSettings& settings);

// Throws InputError for bad settings (LoopAnalysisSettings::validate).
NyquistResult nyquist_stability(const OpenLoop& loop, const LoopAnalysisSettings& settings = {});

}  // namespace fopid
