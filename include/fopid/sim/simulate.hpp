#pragma once
// One closed-loop run of a scenario under given gains: the unit of work of every optimiser.
//
// simulate() is a pure function of its inputs (no globals, thread-safe). Everything about a
// scenario that does not depend on the gains (the sampled reference, the disturbance at every
// RK4 stage time) is computed once in CompiledScenario, so the per-sample loop is arithmetic only
// and allocates nothing. simulate_batch() runs several candidates in lock-step with the same
// arithmetic per candidate, so both give the same results bit for bit.
#include <cstddef>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/control_structure.hpp"
#include "fopid/control/fractional.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/control/loop_elements.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/trajectory.hpp"
#include "fopid/sim/cost.hpp"

namespace fopid {

struct SimOptions {
  ControllerSettings controller;  // the paper's law (default) or the offset point, docs/model.md §9
  FractionalSettings fractional;
  LoopElements loop;              // derivative filter, latency, torque-rate limit (docs/model.md §11)
  Criterion criterion = Criterion::iae;
  // w_x, w_y, w_θ: a scenario's cost is Σ_c w_c criterion_c (docs/model.md §5); each finite and
  // >= 0, not all 0. 1, 1, 1 (the default) is the paper's plain sum, bit for bit.
  ChannelValues channel_weights = {1.0, 1.0, 1.0};
  double error_cap = 10.0;    // e_cap: |e| cap and divergence threshold (m or rad); > 0
  bool record_trace = false;  // keep one TraceRow per control sample

  // Throws InputError naming the option. `sample_time_s` for the Oustaloup band check.
  void validate(double sample_time_s) const;
  // The settings as files record them: criterion, fractional operator and its parameters,
  // error_cap, controller; and derivative_filter_s, latency_samples, torque_rate_limit_N_m_s and
  // channel_weights {x, y, theta} only where they differ from their defaults (so that every file
  // and checkpoint of a run without them is what it was before they existed).
  nlohmann::json to_json() const;
  // The inverse of to_json (record_trace false): a missing "controller" (files before the
  // offset point) is the paper's law, and a missing loop element or weight its default. Throws
  // InputError naming `file` and the field under `path` (e.g. "settings").
  static SimOptions from_json(const nlohmann::json& j, const std::string& file, const std::string& path);
  bool operator==(const SimOptions&) const = default;
};

// One control sample, as the CSV of `fopid_tune simulate` prints it.
struct TraceRow {
  double t, x_d, y_d, theta_d, x, y, theta, e_x, e_y, e_theta, v, omega, tau_R, tau_L;
};

struct SimResult {
  ScenarioMetrics metrics;
  double cost = 0.0;  // metrics.cost(options.criterion, options.channel_weights)
  std::vector<TraceRow> trace;
};

class CompiledScenario {
 public:
  explicit CompiledScenario(Scenario scenario);

  const Scenario& scenario() const { return scenario_; }
  std::size_t sample_count() const { return references_.size(); }
  const ReferencePoint& reference(std::size_t k) const { return references_[k]; }
  // Null if the scenario has no disturbance; otherwise the layout Plant::advance expects, for
  // sample k at disturbance_at_sample(k).
  const double* disturbance_at_sample(std::size_t k) const;

 private:
  Scenario scenario_;
  std::vector<ReferencePoint> references_;
  std::vector<double> disturbances_;  // 2 (2 n_sub + 1) values per sample, or empty
};

// Throws InputError for bad options.
SimResult simulate(const CompiledScenario& scenario, const Gains& gains, const SimOptions& options);

class DrawnScenario;  // drawn_scenario.hpp

// How many candidates simulate_batch runs in lock-step (one SIMD register of doubles).
inline constexpr std::size_t kSimulationLanes = 8;

// results[i] = simulate(scenario, gains[i], options), bit for bit, for any number of gains:
// groups of kSimulationLanes candidates share one pass over the samples, with the plant and the
// fractional sums vectorised across candidates. Throws InputError for bad options.
void simulate_batch(const CompiledScenario& scenario, std::span<const Gains> gains,
                    const SimOptions& options, std::span<SimResult> results);

// The robot as it will be (docs/model.md §7): results[i] is the run of gains[i] on the plant, torque
// limit, extra disturbance and pose noise of draws[i], a draw of `scenario` (DrawnScenario of
// this very CompiledScenario). The controller sees the measured pose and keeps the nominal robot;
// the cost and the divergence rule count the true error. Runs are grouped kSimulationLanes at a
// time in the order given, whatever mixes of candidates and draws the groups hold; every lane
// gives the same bits as a run of its own. With a draw of no spread, no noise and the nominal
// limit, the result is simulate(scenario, gains[i], options)'s bit for bit. Throws InputError for
// bad options, std::logic_error for mismatched sizes or a draw of another scenario.
void simulate_drawn_batch(const CompiledScenario& scenario, std::span<const Gains> gains,
                          std::span<const DrawnScenario* const> draws, const SimOptions& options,
                          std::span<SimResult> results);
SimResult simulate(const CompiledScenario& scenario, const Gains& gains, const DrawnScenario& draw,
                   const SimOptions& options);

}  // namespace fopid
