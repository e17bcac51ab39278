#pragma once
// What one closed-loop run asks of the robot and how well it holds the path once its start-up
// transient has passed (docs/deploying.md): the measurements behind the deployability verdict's
// torque and steady-error checks and behind the constraints --max-torque and --max-steady-error.
//
// From a run's trace (SimOptions::record_trace), sample by sample:
//   demand            max(|τR_demand|, |τL_demand|): the control law's torques before the limit;
//   saturated         a sample at which a wheel's demand exceeds the limit (|τ_demand| > limit):
//                     the actuator clips it;
//   position error    √(e_x² + e_y²) of the axle point c (m).
// The settled window is the samples at t ≥ the scenario's settle time (settle_time_of). A run
// that diverged (docs/model.md §5) has a trace that ends at the divergence; its settled
// measurements are of the samples it ran, and it is flagged.
#include <cstddef>
#include <optional>
#include <string>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

// The default settle time (s): the report's (fopid_tune report --settle) and the README's steady
// errors are measured after 20 s too.
inline constexpr double kDefaultSettleTime_s = 20.0;

// The time from which a run of `scenario` counts as settled: `settle_time_s`, or half the
// scenario's horizon if that is shorter (so that every scenario has a settled half).
double settle_time_of(const Scenario& scenario, double settle_time_s);

struct RunProfile {
  std::string scenario;                  // its id
  double settle_time_s = 0.0;            // as settle_time_of gave it
  std::size_t samples = 0;               // the scenario's control samples
  std::size_t samples_run = 0;           // of them, those before a divergence
  double peak_demand_N_m = 0.0;          // over the whole run
  double settled_peak_demand_N_m = 0.0;  // over the settled window
  std::size_t saturated_samples = 0;     // over the whole run; 0 without a limit
  double settled_error_m = 0.0;          // the largest position error over the settled window
  bool diverged = false;

  // saturated_samples / samples (a diverged run's missing samples count as unsaturated: the
  // divergence is its own finding).
  double saturated_fraction() const;
};

// The profile of `run` (a run of `scenario` with its trace recorded), against the per-wheel
// `torque_limit_N_m` (none: nothing saturates). Throws std::logic_error for a run without a trace
// that did not diverge at its first sample.
RunProfile profile_run(const Scenario& scenario, const SimResult& run, double settle_time_s,
                       std::optional<double> torque_limit_N_m);

}  // namespace fopid
