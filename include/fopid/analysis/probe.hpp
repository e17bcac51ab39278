#pragma once
// The long-horizon probe (docs/model.md §10): a scenario's reference continued for a long horizon
// (default 3600 s) under given gains, and the growth rate of the lateral error's envelope.
//
// The scenario is run as it is, with its horizon set to horizon_s: a segment reference goes on
// with its last segment's (v, ω) (the line at its speed), the circle and the lemniscate are
// periodic, a disturbance goes on. The lateral error is the error of c across the reference's
// heading, e_lat = −sin θ_d e_x + cos θ_d e_y (m).
//
// The fit (robust): the first quarter of the horizon is the transient and is skipped; the rest is
// cut into 27 windows of equal length (100 s at 3600 s), the envelope of a window is its largest
// |e_lat|, and σ is the Theil–Sen slope of ln(envelope) against the windows' mid times: the median
// of the slopes of all pairs of windows, so that a few windows where the error passes a turn or
// sits on the floor of rounding do not move it. Windows with a zero envelope are left out.
//
// Stable: σ < tolerance = ln 2 / (2 horizon_s), i.e. the fitted envelope grows by less than √2
// over the whole probe (9.6e-5 /s at 3600 s): a slower mode needs more than twice the horizon to
// double and is not told apart from the fit's own spread over that horizon, while the paper's
// lateral mode (m d v / I = 1.8e-3 /s on the line) is 19 times faster. A run that diverges (the
// divergence rule of docs/model.md §5) is unstable whatever the fit, and is fitted over the windows
// before it (none if it diverges in the transient).
//
// With full-memory GL (`gl`) the probe runs `gl_fft`, the same sum by an exact FFT convolution
// (36 000 samples: the direct sum costs O(N²)); other operators run as given.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

inline constexpr double kMinProbeHorizon_s = 100.0;
inline constexpr double kMaxProbeHorizon_s = 100000.0;

struct ProbeSettings {
  double horizon_s = 3600.0;  // in [kMinProbeHorizon_s, kMaxProbeHorizon_s], whole samples

  // Throws InputError "ProbeSettings::horizon_s = 5: must be a finite number in [100, 100000] s",
  // or naming the scenario whose sample time does not divide it or whose run would exceed
  // 1e7 RK4 steps.
  void validate(const Scenario& scenario) const;
  // ln 2 / (2 horizon_s): the largest σ still called stable.
  double stable_tolerance_per_s() const;
};

struct ProbeResult {
  std::string scenario;
  double horizon_s = 0.0;
  std::optional<double> growth_rate_per_s;     // σ; none if no window could be fitted
  std::optional<double> doubling_time_s;       // ln 2 / σ for σ > 0
  bool stable = false;
  double tolerance_per_s = 0.0;
  // The paper's structure only: m d v / I (erratum E8), v the mean reference speed over the fit.
  std::optional<double> predicted_growth_rate_per_s;
  bool diverged = false;
  std::optional<double> diverged_at_s;
  double first_envelope_m = 0.0;  // envelope of the first fitted window
  double last_envelope_m = 0.0;   // and of the last
  std::size_t windows_fitted = 0;
};

// One window of the fit: its mid time and its envelope, the largest |e_lat| in it.
struct EnvelopeWindow {
  double mid_time_s = 0.0;
  double envelope_m = 0.0;
};

// The lateral error's envelope fit of one trace (as ProbeResult; `horizon_s` as given).
// `times_s[k]` and `lateral_m[k]`, k = 0 … n−1 with n >= 0 (a diverged run's trace ends early).
struct EnvelopeFit {
  std::optional<double> growth_rate_per_s;
  double first_envelope_m = 0.0, last_envelope_m = 0.0;
  std::size_t windows = 0;
  std::vector<EnvelopeWindow> fitted;  // the windows fitted, in time order (`windows` of them)
  // Theil–Sen's intercept: the median over the fitted windows of ln(envelope) − σ t, so that the
  // fitted envelope is exp(log_envelope_at_zero + σ t); none without σ from two windows or more.
  std::optional<double> log_envelope_at_zero;
};
EnvelopeFit fit_envelope_growth(const std::vector<double>& times_s, const std::vector<double>& lateral_m,
                                double horizon_s);

// The probe's closed-loop run of one scenario, with its trace: the scenario run for
// settings.horizon_s, full-memory GL as gl_fft. Throws InputError for bad settings or options.
SimResult probe_run(const Scenario& scenario, const Gains& gains, const SimOptions& options,
                    const ProbeSettings& settings);
// The lateral error of a trace row, e_lat = −sin θ_d e_x + cos θ_d e_y (m).
double lateral_error_m(const TraceRow& row);

// The probe of `run`, a probe_run of `scenario` under `options` and `settings`.
ProbeResult probe_result(const Scenario& scenario, const SimResult& run, const SimOptions& options,
                         const ProbeSettings& settings);
// Runs the probe of one scenario: probe_result(scenario, probe_run(...), ...). Throws
// InputError for bad settings or options.
ProbeResult probe_scenario(const Scenario& scenario, const Gains& gains, const SimOptions& options,
                           const ProbeSettings& settings);

// {"scenario", "horizon_s", "growth_rate_per_s", "doubling_time_s", "stable",
//  "predicted_growth_rate_per_s", "tolerance_per_s", "diverged", "diverged_at_s",
//  "first_envelope_m", "last_envelope_m", "windows_fitted"}, null where a value is missing.
nlohmann::json probe_to_json(const ProbeResult& probe);

}  // namespace fopid
