#include "fopid/tuning/plant_problem.hpp"

#include <algorithm>
#include <cmath>

#include "engine/parallel_for.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

constexpr double kInfeasibleViolation = 1000.0;
// The constraint's sweep: a quarter of analyze's base grid (the grid is refined wherever the phase
// of L or 1 + L moves fast, and each peak of |S| by golden-section search, so Ms keeps its digits;
// the tuning test checks it against analyze's).
constexpr int kConstraintPointsPerDecade = 25;

// The largest cost a run can have: |e| = cap at every sample of [0, T].
double largest_cost(Criterion criterion, double cap, double horizon_s) {
  switch (criterion) {
    case Criterion::iae: return cap * horizon_s;
    case Criterion::ise: return cap * cap * horizon_s;
    case Criterion::itae: return cap * horizon_s * horizon_s / 2;
    case Criterion::itse: return cap * cap * horizon_s * horizon_s / 2;
  }
  return cap * cap * horizon_s * horizon_s;
}

std::size_t index_of(SisoControllerForm form, const std::string& name, const std::string& where) {
  const auto& names = siso_parameter_names(form);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  std::string expected;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) expected += ", ";
    expected += std::string(names[i]);
  }
  throw InputError(where + ": unknown parameter \"" + name + "\" of " + std::string(to_string(form)) + " (expected " +
                   expected + ")");
}

// "name=value" items of `text`, split at commas.
std::vector<std::pair<std::string, std::string>> items_of(const std::string& text, const std::string& where) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw InputError(where + " item \"" + item + "\": expected NAME=VALUE");
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    start = comma + 1;
  }
  return out;
}

}  // namespace

Bounds plant_default_bounds(const TransferFunction& plant, SisoControllerForm form) {
  const double tau = plant_time_scale_s(plant);
  const double g = std::abs(plant.frequency_response(1.0 / tau));
  if (form == SisoControllerForm::fopid) return {{0, 0, 0, 0.5, 0.5}, {10 / g, 10 / (g * tau), 10 * tau / g, 1.5, 1.5}};
  return {{0, tau / 100, 0, 0.5, 1}, {10 / g, 10 * tau, 10 * tau, 1.5, 100}};
}

Bounds plant_bounds(Bounds bounds, SisoControllerForm form, const std::string& text, const std::string& fixed) {
  const auto& names = siso_parameter_names(form);
  if (!text.empty()) {
    for (const auto& [name, range] : items_of(text, "PlantTuning::bounds")) {
      const std::size_t i = index_of(form, name, "PlantTuning::bounds");
      const std::size_t colon = range.find(':');
      if (colon == std::string::npos) throw InputError("PlantTuning::bounds " + name + " = \"" + range + "\": expected LOW:HIGH");
      bounds.lower[i] = parse_double(range.substr(0, colon), "PlantTuning::bounds " + name + " lower bound");
      bounds.upper[i] = parse_double(range.substr(colon + 1), "PlantTuning::bounds " + name + " upper bound");
    }
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string name(names[i]);
    if (!(bounds.lower[i] <= bounds.upper[i])) {
      throw InputError("PlantTuning::bounds " + name + "=" + format_double(bounds.lower[i]) + ":" + format_double(bounds.upper[i]) +
                       ": lower bound " + format_double(bounds.lower[i]) + " > upper bound " + format_double(bounds.upper[i]));
    }
    for (double bound : {bounds.lower[i], bounds.upper[i]}) {
      const std::string broken = siso_parameter_rule_error(form, i, bound);
      if (!broken.empty()) throw InputError("PlantTuning::bounds " + name + " = " + format_double(bound) + ": " + broken);
    }
  }
  if (!fixed.empty()) {
    for (const auto& [name, value_text] : items_of(fixed, "PlantTuning::fixed")) {
      const std::size_t i = index_of(form, name, "PlantTuning::fixed");
      const double value = parse_double(value_text, "PlantTuning::fixed " + name);
      const std::string broken = siso_parameter_rule_error(form, i, value);
      if (!broken.empty()) throw InputError("PlantTuning::fixed " + name + " = " + format_double(value) + ": " + broken);
      bounds.lower[i] = bounds.upper[i] = value;
    }
  }
  return bounds;
}

PlantTuningProblem::PlantTuningProblem(const std::vector<SisoScenario>& scenarios, SisoOptions options, Bounds bounds,
                                       std::int64_t budget, int threads, std::optional<double> max_sensitivity)
    : Problem(bounds, budget), options_(options), threads_(threads), max_sensitivity_(max_sensitivity) {
  options_.validate();
  options_.record_trace = false;
  if (threads < 1) throw InputError("TuningProblem::threads = " + std::to_string(threads) + ": must be >= 1");
  if (max_sensitivity && !(*max_sensitivity > 1.0 && *max_sensitivity <= 1000.0)) {
    throw InputError("StabilityConstraints::max_sensitivity = " + format_double(*max_sensitivity) + ": must be in (1, 1000]");
  }
  for (const SisoScenario& s : scenarios) {
    scenarios_.emplace_back(s);
    ceiling_ += largest_cost(options_.criterion, options_.error_cap, s.timing.horizon_s());
  }
}

std::vector<SisoResult> PlantTuningProblem::simulate(const ParameterVector& gains) const {
  std::vector<SisoResult> out;
  for (const CompiledSisoScenario& s : scenarios_) out.push_back(simulate_siso(s, gains, options_));
  return out;
}

void PlantTuningProblem::evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) {
  const std::size_t groups = (points.size() + kSimulationLanes - 1) / kSimulationLanes;
  parallel_for(groups, threads_, [&](std::size_t g) {
    const std::size_t first = g * kSimulationLanes, count = std::min(kSimulationLanes, points.size() - first);
    const auto group = points.subspan(first, count);
    std::vector<SisoResult> results(count);
    for (std::size_t i = 0; i < count; ++i) costs[first + i] = 0.0;
    for (const CompiledSisoScenario& s : scenarios_) {
      simulate_siso_batch(s, group, options_, results);
      for (std::size_t i = 0; i < count; ++i) costs[first + i] += results[i].cost;
    }
    if (!max_sensitivity_) return;
    for (std::size_t i = 0; i < count; ++i) {
      const SisoController controller{options_.controller, group[i]};
      const PlantLoopAnalysis loop = analyze_plant_loop(controller, scenarios_.front().scenario().plant.transfer,
                                                        scenarios_.front().sample_time_s(), /*with_discrete=*/false,
                                                        kConstraintPointsPerDecade);
      const LoopMargins& m = loop.continuous;
      double violation = 0.0;
      if (!m.nyquist.stable || !std::isfinite(m.max_sensitivity)) {
        violation = kInfeasibleViolation;
      } else {
        violation = std::max(0.0, m.max_sensitivity / *max_sensitivity_ - 1.0);
      }
      if (violation > 0.0) costs[first + i] = ceiling_ + 1.0 + violation;
    }
  });
}

}  // namespace fopid
