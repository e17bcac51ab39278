#include "analysis/loop_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fopid::loop_path {
namespace {

using Complex = std::complex<double>;

double step_argument(Complex from, Complex to) { return std::arg(to / from); }

// Where L or 1 + L is 0 (or not finite) its argument is undefined, and no halving defines it:
// L = 0 on a whole stretch (all gains 0) would otherwise halve every step 40 times, 2^40
// samples each.
bool argument_defined(Complex z) {
  return std::isfinite(z.real()) && std::isfinite(z.imag()) && z != 0.0 && 1.0 + z != 0.0;
}

bool fine_enough(Complex a, Complex b) {
  return std::fabs(step_argument(a, b)) <= kMaxArgumentStepRad &&
         std::fabs(step_argument(1.0 + a, 1.0 + b)) <= kMaxArgumentStepRad;
}

constexpr int kMaxHalvings = 40;

// Appends the samples of (t0, t1], halving [t0, t1] while the step is too coarse.
void refine(const std::function<Complex(double)>& L, const Sample& a, const Sample& b, int depth, Path& path) {
  if (fine_enough(a.L, b.L)) {
    path.samples.push_back(b);
    return;
  }
  if (depth == kMaxHalvings || !argument_defined(a.L) || !argument_defined(b.L)) {
    path.resolved = false;
    path.samples.push_back(b);
    return;
  }
  const double mid = 0.5 * (a.t + b.t);
  const Sample m{mid, L(mid)};
  refine(L, a, m, depth + 1, path);
  refine(L, m, b, depth + 1, path);
}

}  // namespace

Path sample(const std::function<Complex(double)>& L, double t0, double t1, std::size_t intervals) {
  Path path;
  intervals = std::max<std::size_t>(intervals, 1);
  path.samples.reserve(intervals + 1);
  Sample previous{t0, L(t0)};
  path.samples.push_back(previous);
  for (std::size_t i = 1; i <= intervals; ++i) {
    // The last point is t1 itself, not t0 + intervals × step rounded.
    const double t = i == intervals ? t1 : t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(intervals);
    const Sample next{t, L(t)};
    refine(L, previous, next, 0, path);
    previous = next;
  }
  path.min_return_difference = std::numeric_limits<double>::infinity();
  for (const Sample& s : path.samples) path.min_return_difference = std::min(path.min_return_difference, std::abs(1.0 + s.L));
  return path;
}

double argument_change(const Path& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.samples.size(); ++i) total += step_argument(path.samples[i - 1].L, path.samples[i].L);
  return total;
}

double return_difference_argument_change(const Path& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.samples.size(); ++i) {
    total += step_argument(1.0 + path.samples[i - 1].L, 1.0 + path.samples[i].L);
  }
  return total;
}

namespace {

double refined_change(const std::function<Complex(double)>& f, double ta, Complex fa, double tb, Complex fb, int depth,
                      bool& resolved) {
  const double step = step_argument(fa, fb);
  if (std::fabs(step) <= kMaxArgumentStepRad) return step;
  const bool defined = std::isfinite(std::abs(fa)) && std::isfinite(std::abs(fb)) && fa != 0.0 && fb != 0.0;
  if (depth == kMaxHalvings || !defined) {
    resolved = false;
    return step;
  }
  const double tm = 0.5 * (ta + tb);
  const Complex fm = f(tm);
  return refined_change(f, ta, fa, tm, fm, depth + 1, resolved) + refined_change(f, tm, fm, tb, fb, depth + 1, resolved);
}

}  // namespace

double argument_change_of(const std::function<Complex(double)>& f, double t0, double t1, std::size_t intervals,
                          bool& resolved) {
  intervals = std::max<std::size_t>(intervals, 1);
  double total = 0.0, t_previous = t0;
  Complex previous = f(t0);
  for (std::size_t i = 1; i <= intervals; ++i) {
    const double t = i == intervals ? t1 : t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(intervals);
    const Complex next = f(t);
    total += refined_change(f, t_previous, previous, t, next, 0, resolved);
    t_previous = t;
    previous = next;
  }
  return total;
}

double frequency_at(double t, double top_rad_s) { return std::min(std::exp(t), top_rad_s); }

Path frequency_sweep(const OpenLoop& loop, const LoopAnalysisSettings& settings) {
  const double top = settings.band_top_rad_s(loop.domain(), loop.sample_time_s());
  const double low = std::log(settings.band_low_rad_s);
  const double high = std::log(top);
  const double decades = (high - low) / std::log(10.0);
  const auto intervals = static_cast<std::size_t>(std::ceil(decades * settings.points_per_decade));
  return sample([&](double t) { return loop.at_frequency(frequency_at(t, top)); }, low, high, intervals);
}

}  // namespace fopid::loop_path
