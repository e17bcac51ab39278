#include "fopid/analysis/loop_margins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "analysis/loop_margins_parts.hpp"
#include "analysis/loop_path.hpp"
#include "analysis/nyquist_count.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

using std::numbers::pi;
using Complex = std::complex<double>;

namespace {

constexpr double kDegreesPerRadian = 180.0 / pi;
// Halvings of a grid interval (~0.023 in ln ω at 100 points per decade): down to ~1e-17.
constexpr int kBisections = 50;
constexpr int kGoldenSteps = 60;
// Local maxima of |S| on the grid worth refining: within this factor of the largest.
constexpr double kPeakCandidateFraction = 0.9;

double wrap_degrees(double deg) {
  double wrapped = std::fmod(deg, 360.0);
  if (wrapped <= -180.0) wrapped += 360.0;
  if (wrapped > 180.0) wrapped -= 360.0;
  return wrapped;
}

double to_db(double magnitude) { return 20.0 * std::log10(magnitude); }

// The phase of L where the continuous phase starts: arg C + the plant's phase (the plant's is
// exact, so only C's principal argument chooses the branch).
double anchor_phase(const OpenLoop& loop, double omega) {
  return std::arg(loop.controller_at_frequency(omega)) + loop.plant_phase_rad(omega);
}

// The buffers of a sweep, kept per thread from one analysis to the next: a constrained tuning run
// analyses thousands of loops, a dead time's sweep has some 10^4 samples, and fresh pages for
// each analysis cost about a sixth of its time (page faults).
struct SweepBuffers {
  loop_path::Path path;
  std::vector<double> phase, sensitivity;
};

SweepBuffers& thread_sweep_buffers() {
  thread_local SweepBuffers buffers;
  return buffers;
}

// The sweep with ω and the continuous phase at every sample, and L between samples.
class Sweep {
 public:
  Sweep(const OpenLoop& loop, const LoopAnalysisSettings& settings, SweepBuffers& buffers)
      : loop_(loop),
        top_(settings.band_top_rad_s(loop.domain(), loop.sample_time_s())),
        path_(buffers.path),
        phase_(buffers.phase) {
    loop_path::frequency_sweep_into(loop, settings, path_);
    const auto& s = path_.samples;
    phase_.resize(s.size());
    phase_[0] = anchor_phase(loop, omega(0));
    for (std::size_t i = 1; i < s.size(); ++i) phase_[i] = phase_[i - 1] + s[i].argument_step;
  }

  const loop_path::Path& path() const { return path_; }
  std::size_t size() const { return path_.samples.size(); }
  double t(std::size_t i) const { return path_.samples[i].t; }
  double omega(std::size_t i) const { return loop_path::frequency_at(t(i), top_); }
  double omega_at(double t) const { return loop_path::frequency_at(t, top_); }
  Complex L(std::size_t i) const { return path_.samples[i].L; }
  Complex L_at(double t) const { return loop_.at_frequency(omega_at(t)); }
  double phase(std::size_t i) const { return phase_[i]; }
  // The continuous phase at t inside the interval [t_i, t_{i+1}] (the phase moves by at most
  // π/8 across an interval, so the principal step from sample i is the continuous one).
  double phase_at(std::size_t i, double t) const { return phase_[i] + std::arg(L_at(t) / L(i)); }

 private:
  const OpenLoop& loop_;
  double top_;
  loop_path::Path& path_;
  std::vector<double>& phase_;
};

// The root of f in [lo, hi] when f(lo) and f(hi) have opposite signs (or one is zero).
template <class F>
double bisect(F&& f, double lo, double hi) {
  const bool rising = f(lo) < f(hi);
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) < 0) == rising ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The maximum of f on [lo, hi] by golden-section search; returns {argmax, max}.
template <class F>
std::pair<double, double> golden_maximum(F&& f, double lo, double hi) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < kGoldenSteps; ++i) {
    if (f1 < f2) {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + r * (hi - lo), f2 = f(x2);
    } else {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - r * (hi - lo), f1 = f(x1);
    }
  }
  return f1 < f2 ? std::pair{x2, f2} : std::pair{x1, f1};
}

struct PhaseCrossover {
  double omega, magnitude;
};

// The phase crossover in interval i of the sweep, if the phase passes −180° + k 360° there (once
// at most: it moves by at most π/8 an interval).
std::optional<PhaseCrossover> phase_crossover_in(const Sweep& sweep, std::size_t i) {
  const auto level = [](double phase) { return std::floor((phase + pi) / (2.0 * pi)); };
  const double n0 = level(sweep.phase(i)), n1 = level(sweep.phase(i + 1));
  if (n0 == n1) return std::nullopt;
  const double target = 2.0 * pi * std::max(n0, n1) - pi;
  const double t = bisect([&](double x) { return sweep.phase_at(i, x) - target; }, sweep.t(i), sweep.t(i + 1));
  return PhaseCrossover{sweep.omega_at(t), std::abs(sweep.L_at(t))};
}

// The gain margins at the phase crossovers nearest to the gain crossover ωc, which lies in
// interval `crossover_interval`: the crossovers' ω rise with the interval, so the first one above
// ωc and the last one below are searched for outward from there (a dead time puts hundreds of
// crossovers in the band, and only these two are read).
void find_gain_margins(const Sweep& sweep, std::size_t crossover_interval, double crossover, LoopMargins& margins) {
  for (std::size_t i = crossover_interval; i + 1 < sweep.size(); ++i) {
    const std::optional<PhaseCrossover> pc = phase_crossover_in(sweep, i);
    if (pc && pc->omega > crossover) {
      margins.upper_phase_crossover_rad_s = pc->omega;
      margins.gain_margin_upper_db = -to_db(pc->magnitude);
      break;
    }
  }
  for (std::size_t i = crossover_interval + 1; i-- > 0;) {
    const std::optional<PhaseCrossover> pc = phase_crossover_in(sweep, i);
    if (pc && pc->omega < crossover) {
      margins.lower_phase_crossover_rad_s = pc->omega;
      margins.gain_margin_lower_db = -to_db(pc->magnitude);
      break;
    }
  }
}

void find_max_sensitivity(const Sweep& sweep, std::vector<double>& s, LoopMargins& margins) {
  const std::size_t n = sweep.size();
  s.resize(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = 1.0 / std::abs(1.0 + sweep.L(i));
  const std::size_t top = static_cast<std::size_t>(std::max_element(s.begin(), s.end()) - s.begin());
  margins.max_sensitivity = s[top];
  margins.max_sensitivity_rad_s = sweep.omega(top);
  if (margins.nyquist.marginal) {
    margins.max_sensitivity = std::numeric_limits<double>::infinity();
    return;
  }
  const auto sensitivity = [&](double t) { return 1.0 / std::abs(1.0 + sweep.L_at(t)); };
  for (std::size_t i = 0; i < n; ++i) {
    const bool local = (i == 0 || s[i] >= s[i - 1]) && (i + 1 == n || s[i] >= s[i + 1]);
    if (!local || s[i] < kPeakCandidateFraction * s[top]) continue;
    const auto [t, value] = golden_maximum(sensitivity, sweep.t(i == 0 ? 0 : i - 1), sweep.t(std::min(i + 1, n - 1)));
    if (value > margins.max_sensitivity) {
      margins.max_sensitivity = value;
      margins.max_sensitivity_rad_s = sweep.omega_at(t);
    }
  }
}

// The largest value of f (a function of t = ln ω) over the sweep's samples, each local maximum
// within kPeakCandidateFraction of the largest refined by golden-section search: {value, ω}.
template <class F>
std::pair<double, double> peak_of(const Sweep& sweep, F&& f) {
  const std::size_t n = sweep.size();
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = f(sweep.t(i));
  const std::size_t top = static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
  std::pair<double, double> best{v[top], sweep.omega(top)};
  for (std::size_t i = 0; i < n; ++i) {
    const bool local = (i == 0 || v[i] >= v[i - 1]) && (i + 1 == n || v[i] >= v[i + 1]);
    if (!local || v[i] < kPeakCandidateFraction * v[top]) continue;
    const auto [t, value] = golden_maximum(f, sweep.t(i == 0 ? 0 : i - 1), sweep.t(std::min(i + 1, n - 1)));
    if (value > best.first) best = {value, sweep.omega_at(t)};
  }
  return best;
}

// A plant loop's Mt = max |L/(1 + L)| and max |C/(1 + L)| (the noise's way to the plant input).
void find_plant_loop_peaks(const OpenLoop& loop, const Sweep& sweep, LoopMargins& margins) {
  if (margins.nyquist.marginal) {
    margins.max_complementary_sensitivity = std::numeric_limits<double>::infinity();
    margins.max_noise_sensitivity = std::numeric_limits<double>::infinity();
    return;
  }
  const auto complementary = [&](double t) {
    const Complex L = sweep.L_at(t);
    return std::abs(L / (1.0 + L));
  };
  const auto noise = [&](double t) {
    const double omega = sweep.omega_at(t);
    return std::abs(loop.controller_at_frequency(omega) / (1.0 + loop.at_frequency(omega)));
  };
  std::tie(margins.max_complementary_sensitivity, margins.max_complementary_sensitivity_rad_s) = peak_of(sweep, complementary);
  std::tie(margins.max_noise_sensitivity, margins.max_noise_sensitivity_rad_s) = peak_of(sweep, noise);
}

}  // namespace

LoopMargins loop_margins(const OpenLoop& loop, const LoopAnalysisSettings& settings) {
  return loop_margins_of(loop, settings, /*plant_peaks=*/true);
}

LoopMargins loop_margins_of(const OpenLoop& loop, const LoopAnalysisSettings& settings, bool plant_peaks) {
  settings.validate(loop.domain(), loop.sample_time_s());
  SweepBuffers& buffers = thread_sweep_buffers();
  const Sweep sweep(loop, settings, buffers);
  LoopMargins margins;
  margins.domain = loop.domain();
  margins.nyquist = nyquist_from_sweep(loop, settings, sweep.path());
  find_max_sensitivity(sweep, buffers.sensitivity, margins);
  if (loop.is_plant_loop() && plant_peaks) find_plant_loop_peaks(loop, sweep, margins);

  // The highest interval where |L| falls through 1.
  std::optional<std::size_t> interval;
  for (std::size_t i = sweep.size() - 1; i-- > 0;) {
    if (std::abs(sweep.L(i)) >= 1.0 && std::abs(sweep.L(i + 1)) < 1.0) {
      interval = i;
      break;
    }
  }
  if (!interval) return margins;
  const std::size_t i = *interval;
  const double t = bisect([&](double x) { return std::log(std::abs(sweep.L_at(x))); }, sweep.t(i), sweep.t(i + 1));
  const double crossover = sweep.omega_at(t);
  margins.crossover_rad_s = crossover;
  margins.phase_margin_deg = wrap_degrees(180.0 + kDegreesPerRadian * sweep.phase_at(i, t));
  margins.phase_slope_deg_per_decade = loop.log_slope(crossover).imag() * std::log(10.0) * kDegreesPerRadian;
  find_gain_margins(sweep, i, crossover, margins);
  return margins;
}

nlohmann::json plant_loop_margins_to_json(const LoopMargins& m) {
  const auto peak = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j = margins_to_json(m);
  j["max_complementary_sensitivity"] = peak(m.max_complementary_sensitivity);
  j["max_complementary_sensitivity_rad_s"] = m.max_complementary_sensitivity_rad_s;
  j["max_noise_sensitivity"] = peak(m.max_noise_sensitivity);
  j["max_noise_sensitivity_rad_s"] = m.max_noise_sensitivity_rad_s;
  j["open_loop_unstable_poles"] = m.nyquist.open_loop_unstable_poles;
  return j;
}

nlohmann::json margins_to_json(const LoopMargins& m) {
  const auto value = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"domain", std::string(to_string(m.domain))},
          {"crossover_rad_s", value(m.crossover_rad_s)},
          {"phase_margin_deg", value(m.phase_margin_deg)},
          {"gain_margin_upper_db", value(m.gain_margin_upper_db)},
          {"upper_phase_crossover_rad_s", value(m.upper_phase_crossover_rad_s)},
          {"gain_margin_lower_db", value(m.gain_margin_lower_db)},
          {"lower_phase_crossover_rad_s", value(m.lower_phase_crossover_rad_s)},
          {"max_sensitivity", std::isfinite(m.max_sensitivity) ? nlohmann::json(m.max_sensitivity) : nlohmann::json(nullptr)},
          {"max_sensitivity_rad_s", m.max_sensitivity_rad_s},
          {"phase_slope_deg_per_decade", value(m.phase_slope_deg_per_decade)},
          {"stable", m.nyquist.stable},
          {"unstable_closed_loop_poles", m.nyquist.unstable_closed_loop_poles},
          {"marginal", m.nyquist.marginal}};
}

std::vector<FrequencyPoint> frequency_response(const OpenLoop& loop, double low, double high, std::size_t count,
                                               const LoopAnalysisSettings& settings) {
  settings.validate(loop.domain(), loop.sample_time_s());
  const double bottom = settings.band_low_rad_s;
  const double top = settings.band_top_rad_s(loop.domain(), loop.sample_time_s());
  if (!(low >= bottom && high <= top && low < high) || count < 2) {
    throw InputError("frequency response from " + format_double(low) + " to " + format_double(high) + " rad/s, " +
                     std::to_string(count) + " points: must be 2 or more points with " + format_double(bottom) +
                     " <= low < high <= " + format_double(top));
  }
  const auto L = [&](double t) { return loop.at_frequency(loop_path::frequency_at(t, top)); };
  const double per_decade = settings.points_per_decade / std::log(10.0);
  // The phase is followed from the band's bottom, as in loop_margins, so both use one branch.
  double t_previous = std::log(bottom);
  double phase = anchor_phase(loop, loop_path::frequency_at(t_previous, top));
  std::vector<FrequencyPoint> points;
  for (std::size_t i = 0; i < count; ++i) {
    const double t = std::log(low) + (std::log(high) - std::log(low)) * static_cast<double>(i) / static_cast<double>(count - 1);
    const auto intervals = static_cast<std::size_t>(std::ceil((t - t_previous) * per_decade));
    phase += loop_path::argument_change(loop_path::sample(L, t_previous, t, intervals));
    t_previous = t;
    const Complex value = L(t);
    points.push_back({loop_path::frequency_at(t, top), std::abs(value), kDegreesPerRadian * phase, value.real(), value.imag()});
  }
  return points;
}

}  // namespace fopid
