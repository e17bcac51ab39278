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

// tan(π/8): |arg w| <= π/8 exactly when |Im w| <= tan(π/8) Re w.
constexpr double kTanMaxArgumentStep = 0.41421356237309503;

// True only when |arg(b / a)| is beyond kMaxArgumentStepRad by far more than rounding (a relative
// 1e-9 of |b conj a|), so that the exact test (step_argument) would say so too: it spares the
// division and atan2 of most refused steps, and never changes a decision. arg(b conj a) is
// arg(b / a); false for a product near underflow or not finite (the exact test decides those).
bool clearly_too_far(Complex a, Complex b) {
  const double x = b.real() * a.real() + b.imag() * a.imag();
  const double y = b.imag() * a.real() - b.real() * a.imag();
  const double size = std::fabs(x) + std::fabs(y);
  return size > 1e-290 && std::fabs(y) - kTanMaxArgumentStep * x > 1e-9 * size;
}

// The sample b after a, with the steps from a (Sample's comment).
Sample stepped(const Sample& a, const Sample& b) {
  return {b.t, b.L, step_argument(a.L, b.L), step_argument(1.0 + a.L, 1.0 + b.L)};
}

bool fine_enough(const Sample& stepped_sample) {
  return std::fabs(stepped_sample.argument_step) <= kMaxArgumentStepRad &&
         std::fabs(stepped_sample.return_argument_step) <= kMaxArgumentStepRad;
}

constexpr int kMaxHalvings = 40;

// Appends the samples of (t0, t1], halving [t0, t1] while the step is too coarse.
void refine(const std::function<Complex(double)>& L, const Sample& a, const Sample& b, int depth, Path& path) {
  const bool too_far = clearly_too_far(a.L, b.L) || clearly_too_far(1.0 + a.L, 1.0 + b.L);
  if (!too_far) {
    const Sample next = stepped(a, b);
    if (fine_enough(next)) {
      path.samples.push_back(next);
      return;
    }
  }
  if (depth == kMaxHalvings || !argument_defined(a.L) || !argument_defined(b.L)) {
    path.resolved = false;
    path.samples.push_back(stepped(a, b));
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
  sample_into(L, t0, t1, intervals, path);
  return path;
}

void sample_into(const std::function<Complex(double)>& L, double t0, double t1, std::size_t intervals, Path& path) {
  path.samples.clear();
  path.resolved = true;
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
}

double argument_change(const Path& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.samples.size(); ++i) total += path.samples[i].argument_step;
  return total;
}

double return_difference_argument_change(const Path& path) {
  double total = 0.0;
  for (std::size_t i = 1; i < path.samples.size(); ++i) total += path.samples[i].return_argument_step;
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
  Path path;
  frequency_sweep_into(loop, settings, path);
  return path;
}

void frequency_sweep_into(const OpenLoop& loop, const LoopAnalysisSettings& settings, Path& path) {
  const double top = settings.band_top_rad_s(loop.domain(), loop.sample_time_s());
  const double low = std::log(settings.band_low_rad_s);
  const double high = std::log(top);
  const double decades = (high - low) / std::log(10.0);
  const auto intervals = static_cast<std::size_t>(std::ceil(decades * settings.points_per_decade));
  sample_into([&](double t) { return loop.at_frequency(frequency_at(t, top)); }, low, high, intervals, path);
}

}  // namespace fopid::loop_path
