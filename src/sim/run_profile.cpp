#include "fopid/sim/run_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fopid {

double settle_time_of(const Scenario& scenario, double settle_time_s) {
  return std::min(settle_time_s, 0.5 * scenario.horizon_s);
}

double RunProfile::saturated_fraction() const {
  return samples == 0 ? 0.0 : static_cast<double>(saturated_samples) / static_cast<double>(samples);
}

RunProfile profile_run(const Scenario& scenario, const SimResult& run, double settle_time_s,
                       std::optional<double> torque_limit_N_m) {
  RunProfile out;
  out.scenario = scenario.id;
  out.settle_time_s = settle_time_of(scenario, settle_time_s);
  out.samples = scenario.sample_count();
  out.samples_run = run.trace.size();
  out.diverged = run.metrics.diverged;
  if (run.trace.empty() && !(run.metrics.diverged && run.metrics.diverged_at_sample == 0)) {
    throw std::logic_error("profile_run: a run of " + scenario.id + " without its trace");
  }
  const double limit = torque_limit_N_m.value_or(INFINITY);
  for (const TraceRow& row : run.trace) {
    const double demand = std::max(std::abs(row.tau_R_demand), std::abs(row.tau_L_demand));
    out.peak_demand_N_m = std::max(out.peak_demand_N_m, demand);
    if (demand > limit) ++out.saturated_samples;
    if (row.t < out.settle_time_s) continue;
    out.settled_peak_demand_N_m = std::max(out.settled_peak_demand_N_m, demand);
    out.settled_error_m = std::max(out.settled_error_m, std::hypot(row.e_x, row.e_y));
  }
  return out;
}

}  // namespace fopid
