#include "fopid/sim/lane_loop.hpp"

#include <algorithm>

namespace fopid {

// A metric added to ScenarioMetrics or SisoMetrics must travel between ranks too: these fail to
// compile until the numbers' count and the write/read functions say how.
static_assert(sizeof(ScenarioMetrics) == (6 * 3 + 3) * sizeof(double),
              "ScenarioMetrics changed: update write_metrics, read_metrics and kMetricNumbers");
// (SisoMetrics: 9 doubles, 2 optionals, the bool diverged padded to 8 bytes, the int64 step.)
static_assert(sizeof(SisoMetrics) ==
                  9 * sizeof(double) + 2 * sizeof(std::optional<double>) + sizeof(double) + sizeof(std::int64_t),
              "SisoMetrics changed: update write_siso_metrics, read_siso_metrics and kSisoMetricNumbers");

void write_metrics(const SimResult& result, std::span<double> out) {
  const ScenarioMetrics& m = result.metrics;
  std::size_t i = 0;
  for (const ChannelValues* values :
       {&m.iae, &m.ise, &m.itae, &m.itse, &m.max_abs_error, &m.final_error}) {
    for (double v : *values) out[i++] = v;
  }
  out[i++] = m.diverged ? 1.0 : 0.0;
  out[i++] = static_cast<double>(m.diverged_at_sample);  // exact: a sample count is below 2^53
  out[i++] = m.effort;
  out[i] = result.cost;
}

SimResult read_metrics(std::span<const double> in) {
  SimResult result;
  ScenarioMetrics& m = result.metrics;
  std::size_t i = 0;
  for (ChannelValues* values : {&m.iae, &m.ise, &m.itae, &m.itse, &m.max_abs_error, &m.final_error}) {
    for (double& v : *values) v = in[i++];
  }
  m.diverged = in[i++] != 0.0;
  m.diverged_at_sample = static_cast<std::int64_t>(in[i++]);
  m.effort = in[i++];
  result.cost = in[i];
  return result;
}

void write_siso_metrics(const SisoResult& result, std::span<double> out) {
  const SisoMetrics& m = result.metrics;
  std::size_t i = 0;
  for (double v : {m.iae, m.ise, m.itae, m.itse, m.effort}) out[i++] = v;
  for (const std::optional<double>* v : {&m.overshoot_percent, &m.settling_time_s}) {
    out[i++] = v->has_value() ? 1.0 : 0.0;
    out[i++] = v->value_or(0.0);
  }
  for (double v : {m.peak_abs_error, m.peak_time_s, m.final_error, m.max_abs_input}) out[i++] = v;
  out[i++] = m.diverged ? 1.0 : 0.0;
  out[i++] = static_cast<double>(m.diverged_at_step);  // exact: a step count is below 2^53
  out[i] = result.cost;
}

SisoResult read_siso_metrics(std::span<const double> in) {
  SisoResult result;
  SisoMetrics& m = result.metrics;
  std::size_t i = 0;
  for (double* v : {&m.iae, &m.ise, &m.itae, &m.itse, &m.effort}) *v = in[i++];
  for (std::optional<double>* v : {&m.overshoot_percent, &m.settling_time_s}) {
    const bool present = in[i++] != 0.0;
    const double value = in[i++];
    if (present) *v = value;
  }
  for (double* v : {&m.peak_abs_error, &m.peak_time_s, &m.final_error, &m.max_abs_input}) *v = in[i++];
  m.diverged = in[i++] != 0.0;
  m.diverged_at_step = static_cast<std::int64_t>(in[i++]);
  result.cost = in[i];
  return result;
}

void RobotLoop::write_candidate(const Candidate& candidate, std::span<double> out) {
  const ParameterVector p = candidate.to_vector();
  std::copy(p.begin(), p.end(), out.begin());
}

RobotLoop::Candidate RobotLoop::read_candidate(std::span<const double> in) {
  ParameterVector p{};
  std::copy_n(in.begin(), kParameterCount, p.begin());
  return Gains::from_vector(p);
}

void PlantLoop::write_candidate(const Candidate& candidate, std::span<double> out) {
  std::copy(candidate.begin(), candidate.end(), out.begin());
}

PlantLoop::Candidate PlantLoop::read_candidate(std::span<const double> in) {
  ParameterVector p{};
  std::copy_n(in.begin(), kParameterCount, p.begin());
  return p;
}

}  // namespace fopid
