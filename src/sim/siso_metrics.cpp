#include "fopid/sim/siso_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fopid {

double SisoMetrics::value(Criterion criterion) const {
  switch (criterion) {
    case Criterion::iae: return iae;
    case Criterion::ise: return ise;
    case Criterion::itae: return itae;
    case Criterion::itse: return itse;
  }
  throw std::logic_error("unknown Criterion");
}

namespace {

// The settling band of the file comment: a unit step's 2 %, or 2 % of the largest |e|.
constexpr double kSettlingBand = 0.02;

}  // namespace

SisoMetrics siso_metrics(const double* error, const double* input, std::size_t stride, std::size_t samples,
                         double h, SisoTask task, double cap, std::optional<std::size_t> diverged_at) {
  if (samples < 2) throw std::logic_error("siso_metrics: fewer than two samples");
  SisoMetrics m;
  const std::size_t last = samples - 1;
  const std::size_t ran = diverged_at ? std::min(*diverged_at, samples) : samples;
  // |e_n| as the criteria see it: 2e_0 at 0⁺, the cap from a divergence on.
  const auto magnitude = [&](std::size_t n) {
    if (n >= ran) return cap;
    return std::fabs(n == 0 ? 2.0 * error[0] : error[n * stride]);
  };
  for (std::size_t n = 0; n < samples; ++n) {
    const double weight = (n == 0 || n == last) ? 0.5 * h : h;
    const double t = static_cast<double>(n) * h;
    const double e = magnitude(n);
    m.iae += weight * e;
    m.ise += weight * e * e;
    m.itae += weight * t * e;
    m.itse += weight * t * e * e;
    if (e > m.peak_abs_error) {
      m.peak_abs_error = e;
      m.peak_time_s = t;
    }
    if (n < ran) {
      const double u = n == 0 ? 2.0 * input[0] : input[n * stride];
      m.effort += weight * u * u;
      m.max_abs_input = std::max(m.max_abs_input, std::fabs(u));
    }
  }
  if (diverged_at) {
    m.diverged = true;
    m.diverged_at_step = static_cast<std::int64_t>(*diverged_at);
    m.final_error = cap;
    return m;
  }
  m.final_error = error[last * stride];
  if (task == SisoTask::setpoint) {
    double lowest = 0.0;  // y − 1 = −e from n = 1 on (r = 1 there)
    for (std::size_t n = 1; n < samples; ++n) lowest = std::min(lowest, error[n * stride]);
    m.overshoot_percent = lowest < 0.0 ? -100.0 * lowest : 0.0;
  }
  const double band = kSettlingBand * (task == SisoTask::setpoint ? 1.0 : m.peak_abs_error);
  std::optional<std::size_t> outside;  // the last sample outside the band
  for (std::size_t n = samples; n-- > 0;) {
    if (magnitude(n) > band) {
      outside = n;
      break;
    }
  }
  if (!outside) {
    m.settling_time_s = 0.0;
  } else if (*outside < last) {
    const double before = magnitude(*outside), after = magnitude(*outside + 1);
    m.settling_time_s = h * (static_cast<double>(*outside) + (before - band) / (before - after));
  }
  return m;
}

nlohmann::json siso_metrics_to_json(const SisoMetrics& m, double cost) {
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"iae", m.iae},
          {"ise", m.ise},
          {"itae", m.itae},
          {"itse", m.itse},
          {"effort", m.effort},
          {"overshoot_percent", optional(m.overshoot_percent)},
          {"settling_time_s", optional(m.settling_time_s)},
          {"peak_abs_error", m.peak_abs_error},
          {"peak_time_s", m.peak_time_s},
          {"final_error", m.final_error},
          {"max_abs_input", m.max_abs_input},
          {"diverged", m.diverged},
          {"diverged_at_step", m.diverged_at_step},
          {"cost", cost}};
}

}  // namespace fopid
