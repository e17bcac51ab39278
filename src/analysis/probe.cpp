#include "fopid/analysis/probe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

// The first quarter of the horizon is the transient; the rest is cut into this many windows.
constexpr double kTransientFraction = 0.25;
constexpr std::size_t kWindows = 27;
// The RK4 steps of one run, as scenario files are limited (scenario.hpp).
constexpr double kMaxSteps = 1e7;

double median(std::vector<double> values) {
  const std::size_t n = values.size();
  std::nth_element(values.begin(), values.begin() + n / 2, values.end());
  const double upper = values[n / 2];
  if (n % 2 == 1) return upper;
  return 0.5 * (*std::max_element(values.begin(), values.begin() + n / 2) + upper);
}

}  // namespace

void ProbeSettings::validate(const Scenario& scenario) const {
  const std::string field = "ProbeSettings::horizon_s = " + format_double(horizon_s);
  if (!(std::isfinite(horizon_s) && horizon_s >= kMinProbeHorizon_s && horizon_s <= kMaxProbeHorizon_s)) {
    throw InputError(field + ": must be a finite number in [" +
                     std::to_string(static_cast<long long>(kMinProbeHorizon_s)) + ", " +
                     std::to_string(static_cast<long long>(kMaxProbeHorizon_s)) + "] s");
  }
  const double samples = horizon_s / scenario.sample_time_s;
  if (std::abs(samples - std::round(samples)) > 1e-9 * samples) {
    throw InputError(field + ": must be a whole number of samples of scenario " + scenario.id + " (T0 = " +
                     format_double(scenario.sample_time_s) + " s)");
  }
  if (std::round(samples) * scenario.substeps > kMaxSteps) {
    throw InputError(field + ": scenario " + scenario.id + " would take " +
                     format_double(std::round(samples) * scenario.substeps) + " RK4 steps (at most 1e7)");
  }
}

double ProbeSettings::stable_tolerance_per_s() const { return std::numbers::ln2 / (2.0 * horizon_s); }

EnvelopeFit fit_envelope_growth(const std::vector<double>& times_s, const std::vector<double>& lateral_m,
                                double horizon_s) {
  const double start = kTransientFraction * horizon_s;
  const double width = (horizon_s - start) / static_cast<double>(kWindows);
  std::vector<double> envelope(kWindows, 0.0);
  std::vector<bool> complete(kWindows, false);
  const double last_time = times_s.empty() ? -1.0 : times_s.back();
  for (std::size_t k = 0; k < times_s.size(); ++k) {
    if (times_s[k] < start) continue;
    const auto w = std::min(kWindows - 1, static_cast<std::size_t>((times_s[k] - start) / width));
    envelope[w] = std::max(envelope[w], std::abs(lateral_m[k]));
  }
  // A window counts if the trace covers it (a diverged run's trace ends early) and it is not zero.
  std::vector<double> mid, log_envelope;
  EnvelopeFit fit;
  for (std::size_t w = 0; w < kWindows; ++w) {
    const double window_end = start + static_cast<double>(w + 1) * width;
    complete[w] = last_time >= window_end - width / 2;
    if (!complete[w] || !(envelope[w] > 0.0)) continue;
    if (mid.empty()) fit.first_envelope_m = envelope[w];
    fit.last_envelope_m = envelope[w];
    mid.push_back(window_end - width / 2);
    log_envelope.push_back(std::log(envelope[w]));
    fit.fitted.push_back({mid.back(), envelope[w]});
  }
  fit.windows = mid.size();
  if (mid.size() < 2) {
    // A trace that covers the windows with zero error everywhere holds still: σ = 0.
    if (mid.empty() && !times_s.empty() && complete.back()) fit.growth_rate_per_s = 0.0;
    return fit;
  }
  std::vector<double> slopes;
  slopes.reserve(mid.size() * (mid.size() - 1) / 2);
  for (std::size_t i = 0; i < mid.size(); ++i) {
    for (std::size_t j = i + 1; j < mid.size(); ++j) {
      slopes.push_back((log_envelope[j] - log_envelope[i]) / (mid[j] - mid[i]));
    }
  }
  const double sigma = median(std::move(slopes));
  fit.growth_rate_per_s = sigma;
  std::vector<double> intercepts;
  for (std::size_t i = 0; i < mid.size(); ++i) intercepts.push_back(log_envelope[i] - sigma * mid[i]);
  fit.log_envelope_at_zero = median(std::move(intercepts));
  return fit;
}

SimResult probe_run(const Scenario& scenario, const Gains& gains, const SimOptions& options,
                    const ProbeSettings& settings) {
  settings.validate(scenario);
  Scenario probe = scenario;
  probe.horizon_s = settings.horizon_s;
  SimOptions probe_options = options;
  probe_options.record_trace = true;
  if (probe_options.fractional.method == FractionalMethod::gl) {
    probe_options.fractional.method = FractionalMethod::gl_fft;
  }
  return simulate(CompiledScenario(probe), gains, probe_options);
}

double lateral_error_m(const TraceRow& row) { return -std::sin(row.theta_d) * row.e_x + std::cos(row.theta_d) * row.e_y; }

ProbeResult probe_scenario(const Scenario& scenario, const Gains& gains, const SimOptions& options,
                           const ProbeSettings& settings) {
  return probe_result(scenario, probe_run(scenario, gains, options, settings), options, settings);
}

ProbeResult probe_result(const Scenario& scenario, const SimResult& run, const SimOptions& options,
                         const ProbeSettings& settings) {
  Scenario probe = scenario;
  probe.horizon_s = settings.horizon_s;

  std::vector<double> times, lateral;
  times.reserve(run.trace.size());
  lateral.reserve(run.trace.size());
  const double start = kTransientFraction * settings.horizon_s;
  double speed_sum = 0.0;
  std::size_t speed_count = 0;
  const CompiledScenario reference_only(probe);  // q_d' for the mean reference speed
  for (std::size_t k = 0; k < run.trace.size(); ++k) {
    const TraceRow& row = run.trace[k];
    times.push_back(row.t);
    lateral.push_back(lateral_error_m(row));
    if (row.t >= start) {
      const ReferencePoint& ref = reference_only.reference(k);
      speed_sum += std::hypot(ref.dq[0], ref.dq[1]);
      ++speed_count;
    }
  }
  const EnvelopeFit fit = fit_envelope_growth(times, lateral, settings.horizon_s);

  ProbeResult result;
  result.scenario = scenario.id;
  result.horizon_s = settings.horizon_s;
  result.growth_rate_per_s = fit.growth_rate_per_s;
  result.tolerance_per_s = settings.stable_tolerance_per_s();
  result.diverged = run.metrics.diverged;
  if (run.metrics.diverged) {
    result.diverged_at_s = static_cast<double>(run.metrics.diverged_at_sample) * scenario.sample_time_s;
  }
  if (fit.growth_rate_per_s && *fit.growth_rate_per_s > 0) {
    result.doubling_time_s = std::numbers::ln2 / *fit.growth_rate_per_s;
  }
  result.stable = !result.diverged && fit.growth_rate_per_s && *fit.growth_rate_per_s < result.tolerance_per_s;
  if (options.controller.structure == ControlStructure::paper && speed_count > 0) {
    const Robot& robot = scenario.robot;
    const double speed = speed_sum / static_cast<double>(speed_count);
    result.predicted_growth_rate_per_s = robot.mass_kg * robot.cg_offset_m * speed / robot.inertia_kg_m2;
  }
  result.first_envelope_m = fit.first_envelope_m;
  result.last_envelope_m = fit.last_envelope_m;
  result.windows_fitted = fit.windows;
  return result;
}

nlohmann::json probe_to_json(const ProbeResult& p) {
  const auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"scenario", p.scenario},
          {"horizon_s", p.horizon_s},
          {"growth_rate_per_s", optional(p.growth_rate_per_s)},
          {"doubling_time_s", optional(p.doubling_time_s)},
          {"stable", p.stable},
          {"predicted_growth_rate_per_s", optional(p.predicted_growth_rate_per_s)},
          {"tolerance_per_s", p.tolerance_per_s},
          {"diverged", p.diverged},
          {"diverged_at_s", optional(p.diverged_at_s)},
          {"first_envelope_m", p.first_envelope_m},
          {"last_envelope_m", p.last_envelope_m},
          {"windows_fitted", p.windows_fitted}};
}

}  // namespace fopid
