#pragma once
// L sampled along a path of the Nyquist contour finely enough to follow its argument and that of
// 1 + L without skipping a turn (internal to the analysis layer).
#include <complex>
#include <cstddef>
#include <functional>
#include <vector>

#include "fopid/analysis/open_loop.hpp"

namespace fopid::loop_path {

struct Sample {
  double t;               // the path's parameter (ln ω on the boundary, an angle on an arc)
  std::complex<double> L;
  // The principal steps arg(L / L_previous) and arg((1 + L) / (1 + L_previous)) from the sample
  // before (0 at the first): the refinement computes them to accept the step, and the sums of
  // the phase and the Nyquist count reuse them.
  double argument_step = 0.0, return_argument_step = 0.0;
};

struct Path {
  std::vector<Sample> samples;
  // False when halving a step 40 times did not bring it below the limit, or L or 1 + L is 0 at
  // a sample: L or 1 + L vanishes on the path as far as doubles can tell (the closed loop is
  // marginal there).
  bool resolved = true;
  double min_return_difference = 0.0;  // min |1 + L| over the samples
};

// The largest move of the principal argument of L or of 1 + L from one sample to the next.
inline constexpr double kMaxArgumentStepRad = 0.39269908169872414;  // π/8

// Samples L(t) from t0 to t1 (both included): `intervals` equal steps of t, each halved until
// the arguments of L and 1 + L move by at most kMaxArgumentStepRad between neighbours.
Path sample(const std::function<std::complex<double>(double)>& L, double t0, double t1, std::size_t intervals);
// The same into `path`, whose buffer is reused (a tuning run's thousands of sweeps of some 10^4
// samples each would otherwise pay fresh pages every time).
void sample_into(const std::function<std::complex<double>(double)>& L, double t0, double t1, std::size_t intervals,
                 Path& path);

// The total change of arg L, and of arg (1 + L), along the samples (sums of principal steps).
double argument_change(const Path& path);
double return_difference_argument_change(const Path& path);

// The change of the argument of f(t) from t0 to t1: `intervals` equal steps, each halved until the
// argument moves by at most kMaxArgumentStepRad; `resolved` is set false if 40 halvings did not
// get there or f vanishes at a sample (a zero of f on the path).
double argument_change_of(const std::function<std::complex<double>(double)>& f, double t0, double t1,
                          std::size_t intervals, bool& resolved);

// ω = e^t, never above the band's top (e^{ln(π/T0)} may round above π/T0, where the discrete
// G changes sign).
double frequency_at(double t, double top_rad_s);

// The boundary sweep: L at ω = e^t for t from ln band_low to ln of the band's top, with
// settings.points_per_decade base points per decade.
Path frequency_sweep(const OpenLoop& loop, const LoopAnalysisSettings& settings);
void frequency_sweep_into(const OpenLoop& loop, const LoopAnalysisSettings& settings, Path& path);

}  // namespace fopid::loop_path
