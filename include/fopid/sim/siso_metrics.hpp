#pragma once
// What one run of a transfer-function loop measures (docs/plants.md, "Criteria"), from the
// samples of the error e = r − y and the plant's input u (after the actuator limits) at
// t_n = n h, n = 0 … N:
//
//   IAE = ∫|e| dt   ISE = ∫e² dt   ITAE = ∫t|e| dt   ITSE = ∫t e² dt   effort E = ∫u² dt
//
// over [0, N h] by the composite trapezoidal rule (second order, like the simulation), with the
// right limits at t = 0⁺: every signal is 0 before the step and its sample at n = 0 is the mean
// of its jump, so the value at 0⁺ is twice that sample. Also: the overshoot above the reference
// (setpoint task: 100 max(0, max y − 1) %); the 2 % settling time, from which |e| stays within
// the band until the horizon (setpoint: 0.02 of the unit step; load: 0.02 of the largest |e|),
// the crossing interpolated linearly between samples, none if the last sample is outside; the
// largest |e| and when; the final e; the largest |u|.
//
// Divergence, as docs/model.md §5 has it for the robot: a run whose |e| exceeds the error cap, or
// whose signals stop being finite, stops there; that sample and every later one are charged
// |e| = cap (u = 0), it is marked diverged, and has no overshoot or settling time.
#include <cstddef>
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "fopid/sim/cost.hpp"
#include "fopid/sim/siso_scenario.hpp"

namespace fopid {

struct SisoMetrics {
  double iae = 0.0, ise = 0.0, itae = 0.0, itse = 0.0;  // y units × s (ISE: y units² s; ITAE, ITSE: × s more)
  double effort = 0.0;                                   // u units² s
  std::optional<double> overshoot_percent;               // setpoint task, not diverged
  std::optional<double> settling_time_s;                 // none: not settled within the horizon, or diverged
  double peak_abs_error = 0.0;
  double peak_time_s = 0.0;
  double final_error = 0.0;  // e at the horizon (the cap if diverged)
  double max_abs_input = 0.0;
  bool diverged = false;
  std::int64_t diverged_at_step = -1;

  double value(Criterion criterion) const;
};

// The metrics of one lane's samples: e_n = error[n·stride], u_n = input[n·stride] for
// n < samples (samples >= 2), the run stopped at `diverged_at` if given (entries from there on are
// not read).
SisoMetrics siso_metrics(const double* error, const double* input, std::size_t stride, std::size_t samples,
                         double sample_time_s, SisoTask task, double error_cap,
                         std::optional<std::size_t> diverged_at);

// {"iae", "ise", "itae", "itse", "effort", "overshoot_percent", "settling_time_s", "peak_abs_error",
//  "peak_time_s", "final_error", "max_abs_input", "diverged", "diverged_at_step", "cost"}, null for
// a missing value.
nlohmann::json siso_metrics_to_json(const SisoMetrics& metrics, double cost);

}  // namespace fopid
