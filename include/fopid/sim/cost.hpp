#pragma once
// Tracking-cost criteria and per-scenario metrics (docs/model.md §5).
//
// Over the control samples k = 0 … N−1, per channel c ∈ {x, y, θ}:
//   IAE = T0 Σ |e|,  ISE = T0 Σ e²,  ITAE = T0 Σ t_k |e|,  ITSE = T0 Σ t_k e²,
// and a scenario's cost is their sum over the channels, each weighted (1 by default).
// Every |e| is capped at e_cap. A run whose position error √(e_x² + e_y²) exceeds e_cap at a
// sample, or whose state stops being finite, stops there: that sample and every later one are
// charged |e| = e_cap on all three channels, so costs stay finite and diverging later costs less.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace fopid {

enum class Criterion { iae, ise, itae, itse };

std::string_view to_string(Criterion criterion);
// Throws InputError prefixed by `where`: "<where> = "x": unknown criterion (expected one of:
// iae, ise, itae, itse)".
Criterion criterion_from_string(const std::string& name, const std::string& where);
const std::vector<std::string>& criterion_names();

using ChannelValues = std::array<double, 3>;  // x (m), y (m), θ (rad)

struct ScenarioMetrics {
  ChannelValues iae{}, ise{}, itae{}, itse{};
  ChannelValues max_abs_error{};  // over the samples (e_cap after a divergence)
  ChannelValues final_error{};    // |e| at the last sample (e_cap if diverged)
  bool diverged = false;
  std::int64_t diverged_at_sample = -1;  // first charged sample, −1 if none
  // Control effort (docs/model.md, "Control effort"): E = T0 Σ_k (τR,k² + τL,k²) in N² m² s,
  // with the torques applied at each sample (after the torque limit, before the disturbance),
  // over the samples before a divergence (a diverged run's effort is no controller's).
  double effort = 0.0;

  const ChannelValues& values(Criterion criterion) const;
  // The scenario's cost: the criterion summed over the three channels.
  double cost(Criterion criterion) const;
  // The same with channel weights: w_x c_x + w_y c_y + w_θ c_θ (weights 1, 1, 1 give cost()
  // bit for bit: a product by 1 is exact).
  double cost(Criterion criterion, const ChannelValues& weights) const;
};

// "ChannelWeights = [x, y, theta]: <rule>" if the weights are not finite, one is < 0 or all are
// 0 (every gain set would cost 0); "" if they are fine.
std::string channel_weights_error(const ChannelValues& weights);

// The JSON of a scenario's metrics (result files, `simulate`'s metrics.json): each criterion and
// error as {"x": .., "y": .., "theta": ..}, then diverged, diverged_at_sample and the scenario's
// cost; metric_units_json names their units.
nlohmann::json metrics_to_json(const ScenarioMetrics& metrics, double cost);
// {"iae": {"x": "m s", "y": "m s", "theta": "rad s"}, ..., "max_abs_error": {"x": "m", ...}, ...}
nlohmann::json metric_units_json();

class CostAccumulator {
 public:
  CostAccumulator(double sample_time_s, std::size_t sample_count, double error_cap);

  // Sample k at t_k = k T0 with posture error e (θ wrapped); |e| is capped here.
  void add(std::size_t k, const ChannelValues& error);
  // The torques applied over the sample just added (N m), into the effort.
  void add_effort(double tau_right, double tau_left) {
    metrics_.effort += sample_time_s_ * (tau_right * tau_right + tau_left * tau_left);
  }
  // Charges e_cap on every channel for samples k … N−1 and marks the run diverged.
  void charge_divergence(std::size_t k);

  const ScenarioMetrics& metrics() const { return metrics_; }

 private:
  double sample_time_s_;
  std::size_t sample_count_;
  double error_cap_;
  ScenarioMetrics metrics_;
};

}  // namespace fopid
