#include "engine/simulation_batch.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/batch_kind.hpp"

namespace fopid {

// A metric added to ScenarioMetrics must travel between ranks too (write_metrics, read_metrics):
// this fails to compile until kMetricNumbers and both functions say how.
static_assert(sizeof(ScenarioMetrics) == (6 * 3 + 3) * sizeof(double),
              "ScenarioMetrics changed: update write_metrics, read_metrics and kMetricNumbers");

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

SimulationBatch::SimulationBatch(const std::vector<CompiledScenario>& scenarios,
                                 const SimOptions& options, std::vector<Gains> gains)
    : scenarios_(scenarios),
      options_(options),
      gains_(std::move(gains)),
      groups_((gains_.size() + kSimulationLanes - 1) / kSimulationLanes),
      results_(gains_.size() * scenarios_.size()) {}

SimulationBatch::Slice SimulationBatch::slice(std::size_t item) const {
  const std::size_t first = (item % groups_) * kSimulationLanes;
  return {item / groups_, first, std::min(kSimulationLanes, gains_.size() - first)};
}

double SimulationBatch::estimated_cost(std::size_t item) const {
  const Slice s = slice(item);
  return static_cast<double>(scenarios_[s.scenario].sample_count()) * static_cast<double>(s.count);
}

void SimulationBatch::run(std::size_t item) {
  const Slice s = slice(item);
  simulate_batch(scenarios_[s.scenario], std::span<const Gains>(gains_).subspan(s.first, s.count),
                 options_,
                 std::span<SimResult>(results_).subspan(s.scenario * gains_.size() + s.first, s.count));
}

std::size_t SimulationBatch::result_size(std::size_t item) const {
  return slice(item).count * kMetricNumbers;
}

void SimulationBatch::write_result(std::size_t item, std::span<double> out) const {
  const Slice s = slice(item);
  for (std::size_t c = 0; c < s.count; ++c) {
    write_metrics(results_[s.scenario * gains_.size() + s.first + c],
                  out.subspan(c * kMetricNumbers, kMetricNumbers));
  }
}

void SimulationBatch::read_result(std::size_t item, std::span<const double> in) {
  const Slice s = slice(item);
  for (std::size_t c = 0; c < s.count; ++c) {
    results_[s.scenario * gains_.size() + s.first + c] =
        read_metrics(in.subspan(c * kMetricNumbers, kMetricNumbers));
  }
}

std::vector<double> SimulationBatch::description() const {
  std::vector<double> numbers = {static_cast<double>(BatchKind::nominal)};
  numbers.reserve(1 + gains_.size() * kParameterCount);
  for (const Gains& g : gains_) {
    for (double v : g.to_vector()) numbers.push_back(v);
  }
  return numbers;
}

std::vector<Gains> SimulationBatch::gains_from_description(std::span<const double> description) {
  if (description.size() % kParameterCount != 0) {
    throw std::invalid_argument("SimulationBatch: " + std::to_string(description.size()) +
                                " numbers are no whole number of candidates");
  }
  std::vector<Gains> gains;
  for (std::size_t i = 0; i < description.size(); i += kParameterCount) {
    ParameterVector p{};
    std::copy_n(description.begin() + static_cast<std::ptrdiff_t>(i), kParameterCount, p.begin());
    gains.push_back(Gains::from_vector(p));
  }
  return gains;
}

}  // namespace fopid
