#include "fopid/sim/cost.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fopid/support/errors.hpp"

namespace fopid {

std::string_view to_string(Criterion criterion) {
  switch (criterion) {
    case Criterion::iae: return "iae";
    case Criterion::ise: return "ise";
    case Criterion::itae: return "itae";
    case Criterion::itse: return "itse";
  }
  throw std::logic_error("unknown Criterion");
}

const std::vector<std::string>& criterion_names() {
  static const std::vector<std::string> names = {"iae", "ise", "itae", "itse"};
  return names;
}

Criterion criterion_from_string(const std::string& name, const std::string& where) {
  if (name == "iae") return Criterion::iae;
  if (name == "ise") return Criterion::ise;
  if (name == "itae") return Criterion::itae;
  if (name == "itse") return Criterion::itse;
  throw InputError(where + " = \"" + name +
                   "\": unknown criterion (expected one of: iae, ise, itae, itse)");
}

const ChannelValues& ScenarioMetrics::values(Criterion criterion) const {
  switch (criterion) {
    case Criterion::iae: return iae;
    case Criterion::ise: return ise;
    case Criterion::itae: return itae;
    case Criterion::itse: return itse;
  }
  throw std::logic_error("unknown Criterion");
}

double ScenarioMetrics::cost(Criterion criterion) const {
  const ChannelValues& v = values(criterion);
  return v[0] + v[1] + v[2];
}

double ScenarioMetrics::cost(Criterion criterion, const ChannelValues& weights) const {
  const ChannelValues& v = values(criterion);
  return weights[0] * v[0] + weights[1] * v[1] + weights[2] * v[2];
}

std::string channel_weights_error(const ChannelValues& weights) {
  bool any = false;
  for (const double w : weights) {
    if (!(std::isfinite(w) && w >= 0)) return "each must be a finite number >= 0";
    any = any || w > 0;
  }
  return any ? "" : "not all may be 0 (every gain set would cost 0)";
}

namespace {

nlohmann::json channels(const ChannelValues& values) {
  return {{"x", values[0]}, {"y", values[1]}, {"theta", values[2]}};
}

// x and y errors are in m, the heading error in rad; a criterion squares them or not and
// integrates over time (s) once or weighted by time (s^2).
nlohmann::json channel_units(const std::string& square, const std::string& time) {
  return {{"x", "m" + square + time}, {"y", "m" + square + time}, {"theta", "rad" + square + time}};
}

}  // namespace

nlohmann::json metrics_to_json(const ScenarioMetrics& m, double cost) {
  return {{"iae", channels(m.iae)},
          {"ise", channels(m.ise)},
          {"itae", channels(m.itae)},
          {"itse", channels(m.itse)},
          {"max_abs_error", channels(m.max_abs_error)},
          {"final_error", channels(m.final_error)},
          {"diverged", m.diverged},
          {"diverged_at_sample", m.diverged_at_sample},
          {"effort", m.effort},
          {"cost", cost}};
}

nlohmann::json metric_units_json() {
  return {{"iae", channel_units("", " s")},
          {"ise", channel_units("^2", " s")},
          {"itae", channel_units("", " s^2")},
          {"itse", channel_units("^2", " s^2")},
          {"max_abs_error", channel_units("", "")},
          {"final_error", channel_units("", "")},
          {"diverged_at_sample", "control samples of T0 from t = 0 (-1: none)"},
          {"effort", "N^2 m^2 s (T0 times the sum of the squared applied wheel torques)"},
          {"cost", "the criterion summed over x, y and theta (m and rad mixed, as the paper's "
                   "posture error)"}};
}

CostAccumulator::CostAccumulator(double sample_time_s, std::size_t sample_count, double error_cap)
    : sample_time_s_(sample_time_s), sample_count_(sample_count), error_cap_(error_cap) {}

void CostAccumulator::add(std::size_t k, const ChannelValues& error) {
  const double t = static_cast<double>(k) * sample_time_s_;
  for (std::size_t c = 0; c < 3; ++c) {
    const double magnitude = std::min(std::abs(error[c]), error_cap_);
    const double weighted = sample_time_s_ * magnitude;
    metrics_.iae[c] += weighted;
    metrics_.ise[c] += weighted * magnitude;
    metrics_.itae[c] += t * weighted;
    metrics_.itse[c] += t * weighted * magnitude;
    metrics_.max_abs_error[c] = std::max(metrics_.max_abs_error[c], magnitude);
    metrics_.final_error[c] = magnitude;
  }
}

void CostAccumulator::charge_divergence(std::size_t k) {
  // Closed forms of the sums of e_cap over samples k … N−1 (Σ t_j = T0 Σ j).
  const double count = static_cast<double>(sample_count_ - k);
  const double index_sum = 0.5 * (static_cast<double>(sample_count_) - 1.0 + static_cast<double>(k)) * count;
  const double cap = error_cap_;
  for (std::size_t c = 0; c < 3; ++c) {
    metrics_.iae[c] += sample_time_s_ * cap * count;
    metrics_.ise[c] += sample_time_s_ * cap * cap * count;
    metrics_.itae[c] += sample_time_s_ * sample_time_s_ * cap * index_sum;
    metrics_.itse[c] += sample_time_s_ * sample_time_s_ * cap * cap * index_sum;
    metrics_.max_abs_error[c] = cap;
    metrics_.final_error[c] = cap;
  }
  metrics_.diverged = true;
  metrics_.diverged_at_sample = static_cast<std::int64_t>(k);
}

}  // namespace fopid
