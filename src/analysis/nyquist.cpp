#include "fopid/analysis/nyquist.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "fopid/support/errors.hpp"
#include "analysis/nyquist_count.hpp"
#include "analysis/loop_path.hpp"

namespace fopid {

using std::numbers::pi;
using Complex = std::complex<double>;

namespace {
// Base intervals of an arc; each is refined like the boundary sweep.
constexpr std::size_t kArcIntervals = 64;
// |1 + L| below this on the contour counts as marginal: the closed loop has a pole on it.
constexpr double kMarginalReturnDifference = 1e-9;
}  // namespace

int open_loop_unstable_poles(const OpenLoop& loop, const LoopAnalysisSettings& settings) {
  if (!loop.is_plant_loop()) return 0;
  // The zeros of the denominator inside the same contour, by the same count (its lower half the
  // mirror image of the upper one).
  bool resolved = true;
  const double top = settings.band_top_rad_s(loop.domain(), loop.sample_time_s());
  const double low = std::log(settings.band_low_rad_s), high = std::log(top);
  const auto intervals = static_cast<std::size_t>(std::ceil((high - low) / std::log(10.0) * settings.points_per_decade));
  const double sweep = loop_path::argument_change_of(
      [&](double t) { return loop.denominator_at_frequency(loop_path::frequency_at(t, top)); }, low, high, intervals, resolved);
  const auto along_arc = [&](double radius, double from, double to) {
    return loop_path::argument_change_of([&](double phi) { return loop.denominator_at_offset(std::polar(radius, phi)); },
                                         from, to, kArcIntervals, resolved);
  };
  const double epsilon = settings.band_low_rad_s;
  double arcs = 0.0;
  if (loop.domain() == LoopDomain::continuous) {
    arcs = along_arc(epsilon, pi / 2, -pi / 2) + along_arc(settings.band_high_rad_s, -pi / 2, pi / 2);
  } else {
    const double delta = epsilon * loop.sample_time_s();
    const double edge = (pi + delta) / 2;
    arcs = along_arc(2.0 * std::sin(delta / 2), edge, -edge);
  }
  const double turns = (arcs - 2.0 * sweep) / (2.0 * pi);
  if (!resolved || std::fabs(turns - std::round(turns)) > 1e-3) {
    throw InputError("loop analysis plant: a pole on the stability boundary other than s = 0 (its denominator vanishes "
                     "at some s = j*w, w > 0, as 1/(s^2+1)'s at w = 1): not analysed, the Nyquist count takes "
                     "boundary poles at s = 0 only");
  }
  return static_cast<int>(std::lround(turns));
}

NyquistResult nyquist_from_sweep(const OpenLoop& loop, const LoopAnalysisSettings& settings,
                                 const loop_path::Path& sweep) {
  const auto along_arc = [&](double radius, double from, double to) {
    return loop_path::sample([&](double phi) { return loop.at_offset(std::polar(radius, phi)); }, from, to,
                             kArcIntervals);
  };
  double arcs = 0.0;
  bool resolved = sweep.resolved;
  double closest = sweep.min_return_difference;
  const auto add = [&](const loop_path::Path& arc) {
    arcs += loop_path::return_difference_argument_change(arc);
    resolved = resolved && arc.resolved;
    closest = std::min(closest, arc.min_return_difference);
  };
  const double epsilon = settings.band_low_rad_s;
  if (loop.domain() == LoopDomain::continuous) {
    add(along_arc(epsilon, pi / 2, -pi / 2));
    if (loop.is_plant_loop()) {
      // A dead time makes L underflow to 0 on the large arc (|e^{−Ls}| = e^{−L Re s}), where its
      // argument is undefined: only 1 + L's is followed there (the band's top keeps |L| small).
      bool arc_resolved = true;
      arcs += loop_path::argument_change_of(
          [&](double phi) { return 1.0 + loop.at_offset(std::polar(settings.band_high_rad_s, phi)); }, -pi / 2, pi / 2,
          kArcIntervals, arc_resolved);
      resolved = resolved && arc_resolved;
    } else {
      add(along_arc(settings.band_high_rad_s, -pi / 2, pi / 2));
    }
  } else {
    const double delta = epsilon * loop.sample_time_s();
    const double edge = (pi + delta) / 2;  // e^{jδ} − 1 = 2 sin(δ/2) e^{j(π+δ)/2}
    add(along_arc(2.0 * std::sin(delta / 2), edge, -edge));
  }
  const double turns = (arcs - 2.0 * loop_path::return_difference_argument_change(sweep)) / (2.0 * pi);
  NyquistResult result;
  // The argument principle counts zeros minus poles of 1 + L inside: Z = turns + P.
  result.open_loop_unstable_poles = open_loop_unstable_poles(loop, settings);
  result.unstable_closed_loop_poles = static_cast<int>(std::lround(turns)) + result.open_loop_unstable_poles;
  result.marginal = !resolved || closest < kMarginalReturnDifference;
  if (!result.marginal && std::fabs(turns - std::round(turns)) > 1e-3) {
    throw std::logic_error("nyquist_stability: the contour's turns are not a whole number: " + std::to_string(turns));
  }
  result.uncontrolled_origin = !loop.is_plant_loop() && loop.gains().Kp == 0.0 && loop.gains().Ki == 0.0;
  result.stable = result.unstable_closed_loop_poles == 0 && !result.marginal && !result.uncontrolled_origin;
  return result;
}

NyquistResult nyquist_stability(const OpenLoop& loop, const LoopAnalysisSettings& settings) {
  settings.validate(loop.domain(), loop.sample_time_s());
  return nyquist_from_sweep(loop, settings, loop_path::frequency_sweep(loop, settings));
}

}  // namespace fopid
