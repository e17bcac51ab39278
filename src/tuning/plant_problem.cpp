#include "fopid/tuning/plant_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/batch_kind.hpp"
#include "engine/lane_batch.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/stability_constraints.hpp"
#include "fopid/tuning/validation.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

constexpr double kInfeasibleViolation = 1000.0;
constexpr double kUnstablePhaseMargin = 180.0;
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

void PlantConstraints::validate() const {
  if (max_sensitivity && !(*max_sensitivity > 1.0 && *max_sensitivity <= kMaxSensitivityLimit)) {
    throw InputError("StabilityConstraints::max_sensitivity = " + format_double(*max_sensitivity) + ": must be in (1, " +
                     format_double(kMaxSensitivityLimit) + "]");
  }
  if (min_phase_margin_deg && !(*min_phase_margin_deg > 0.0 && *min_phase_margin_deg <= kMaxPhaseMarginDeg)) {
    throw InputError("StabilityConstraints::min_phase_margin_deg = " + format_double(*min_phase_margin_deg) +
                     ": must be in (0, " + format_double(kMaxPhaseMarginDeg) + "] degrees");
  }
}

double plant_constraint_violation(const PlantConstraints& constraints, const LoopMargins& m) {
  const bool stable = m.nyquist.stable;
  double violation = 0.0;
  if ((constraints.require_stable || constraints.max_sensitivity) && !stable) violation += kInfeasibleViolation;
  if (constraints.max_sensitivity && stable) {
    violation += std::isfinite(m.max_sensitivity) ? std::max(0.0, m.max_sensitivity / *constraints.max_sensitivity - 1.0)
                                                  : kInfeasibleViolation;
  }
  if (constraints.min_phase_margin_deg) {
    double g = *constraints.min_phase_margin_deg - m.phase_margin_deg.value_or(-180.0);
    if (!stable) g = std::max(g, 0.0) + kUnstablePhaseMargin;
    violation += std::max(g, 0.0);
  }
  return violation;
}

namespace {

using PlantBatch = LaneBatch<PlantLoop>;

// The constraints' loop analyses of a batch of candidates as work items, one a candidate; an
// item's result is its violation (one number). Description: BatchKind::plant_constraints, then
// 5 numbers a candidate.
class ConstraintBatch final : public WorkBatch {
 public:
  ConstraintBatch(std::function<double(const ParameterVector&)> violation, std::vector<ParameterVector> points)
      : violation_(std::move(violation)), points_(std::move(points)), violations_(points_.size(), 0.0) {}

  std::size_t item_count() const override { return points_.size(); }
  double estimated_cost(std::size_t) const override { return 1.0; }
  void run(std::size_t item) override { violations_[item] = violation_(points_[item]); }
  std::size_t result_size(std::size_t) const override { return 1; }
  void write_result(std::size_t item, std::span<double> out) const override { out[0] = violations_[item]; }
  void read_result(std::size_t item, std::span<const double> in) override { violations_[item] = in[0]; }
  std::vector<double> description() const override {
    std::vector<double> numbers(1 + points_.size() * kParameterCount);
    numbers[0] = static_cast<double>(BatchKind::plant_constraints);
    for (std::size_t c = 0; c < points_.size(); ++c) {
      std::copy(points_[c].begin(), points_[c].end(), numbers.begin() + static_cast<std::ptrdiff_t>(1 + c * kParameterCount));
    }
    return numbers;
  }
  const std::vector<double>& violations() const { return violations_; }

 private:
  std::function<double(const ParameterVector&)> violation_;
  std::vector<ParameterVector> points_;
  std::vector<double> violations_;
};

// A held-out batch's header: the first draw and the count, whole numbers.
std::pair<std::size_t, std::size_t> validation_header(std::span<const double> description) {
  if (description.size() < 3 || !(description[1] >= 0 && description[2] >= 1) ||
      description[1] != std::floor(description[1]) || description[2] != std::floor(description[2]) ||
      description[1] + description[2] > 9007199254740992.0) {
    throw std::invalid_argument("PlantTuningProblem: no held-out batch's header");
  }
  return {static_cast<std::size_t>(description[1]), static_cast<std::size_t>(description[2])};
}

}  // namespace

PlantTuningProblem::PlantTuningProblem(const std::vector<SisoScenario>& scenarios, SisoOptions options, Bounds bounds,
                                       std::int64_t budget, int threads, PlantConstraints constraints,
                                       std::optional<PlantRobustSettings> robust, BatchEvaluator* evaluator)
    : Problem(bounds, budget), options_(options), threads_(threads), constraints_(constraints), robust_(std::move(robust)) {
  options_.validate();
  options_.record_trace = false;
  if (threads < 1) throw InputError("TuningProblem::threads = " + std::to_string(threads) + ": must be >= 1");
  set_evaluator(evaluator);
  constraints_.validate();
  for (const SisoScenario& s : scenarios) {
    scenarios_.emplace_back(s);
    ceiling_ += largest_cost(options_.criterion, options_.error_cap, s.timing.horizon_s());
  }
  // The constraints analyse every candidate's loop: a plant that cannot be analysed is refused here.
  if (constraints_.any() && !scenarios.empty()) {
    check_plant_analysable(scenarios.front().plant.transfer, scenarios.front().timing.sample_time_s);
  }
  if (!robust_) return;
  robust_->validate();
  ceiling_ = 0.0;
  for (std::int64_t d = 0; d < robust_->samples; ++d) {
    const DrawKey key{robust_->draw_seed, DrawStream::training, static_cast<std::uint64_t>(d)};
    double draw_ceiling = 0.0;
    for (const SisoScenario& s : draw_siso_scenarios(scenarios, robust_->uncertainty, key, robust_->grid)) {
      draw_ceiling += largest_cost(options_.criterion, options_.error_cap, s.timing.horizon_s());
      training_.emplace_back(s);
    }
    ceiling_ = std::max(ceiling_, draw_ceiling);
  }
}

void PlantTuningProblem::set_evaluator(BatchEvaluator* evaluator) {
  if (evaluator == nullptr && own_evaluator_ == nullptr) own_evaluator_ = std::make_unique<ThreadEvaluator>(threads_);
  evaluator_ = evaluator == nullptr ? own_evaluator_.get() : evaluator;
}

std::vector<SisoResult> PlantTuningProblem::simulate(const ParameterVector& gains) const {
  std::vector<SisoResult> out;
  for (const CompiledSisoScenario& s : scenarios_) out.push_back(simulate_siso(s, gains, options_));
  return out;
}

std::pair<double, bool> PlantTuningProblem::draw_cost(std::span<const CompiledSisoScenario> tasks,
                                                      const ParameterVector& gains) const {
  double cost = 0.0;
  bool diverged = false;
  for (const CompiledSisoScenario& s : tasks) {
    const SisoResult r = simulate_siso(s, gains, options_);
    cost += r.cost;
    diverged = diverged || r.metrics.diverged;
  }
  return {cost, diverged};
}

std::vector<double> PlantTuningProblem::training_costs(const ParameterVector& gains) const {
  std::vector<double> out;
  const std::size_t tasks = scenarios_.size();
  for (std::size_t first = 0; first < training_.size(); first += tasks) {
    out.push_back(draw_cost(std::span<const CompiledSisoScenario>(training_).subspan(first, tasks), gains).first);
  }
  return out;
}

std::vector<CompiledSisoScenario> PlantTuningProblem::validation_draws(std::size_t first, std::size_t count) const {
  std::vector<SisoScenario> nominal;
  for (const CompiledSisoScenario& s : scenarios_) nominal.push_back(s.scenario());
  std::vector<CompiledSisoScenario> out;
  for (std::size_t i = 0; i < count; ++i) {
    const DrawKey key{robust_->draw_seed, DrawStream::validation, first + i};
    for (const SisoScenario& s : draw_siso_scenarios(nominal, robust_->uncertainty, key, robust_->grid)) out.emplace_back(s);
  }
  return out;
}

PlantValidation PlantTuningProblem::validate(const ParameterVector& gains,
                                             const std::function<bool(std::size_t, std::size_t)>& progress) const {
  const auto total = static_cast<std::size_t>(robust_->validation_draws);
  const std::size_t tasks = scenarios_.size();
  std::vector<double> costs;
  std::vector<char> diverged;
  for (std::size_t first = 0; first < total; first += kValidationChunkDraws) {
    if (progress && !progress(first, total)) break;
    const std::size_t count = std::min(kValidationChunkDraws, total - first);
    const std::vector<CompiledSisoScenario> drawn = validation_draws(first, count);
    PlantBatch batch(BatchKind::plant_validation, {static_cast<double>(first), static_cast<double>(count)}, drawn,
                     options_, {gains});
    evaluator_->run(batch);
    for (std::size_t i = 0; i < count; ++i) {
      double cost = 0.0;  // in task order from 0, as draw_cost sums
      bool broke = false;
      for (std::size_t t = 0; t < tasks; ++t) {
        const SisoResult& r = batch.results()[i * tasks + t];
        cost += r.cost;
        broke = broke || r.metrics.diverged;
      }
      costs.push_back(cost);
      diverged.push_back(broke ? 1 : 0);
    }
  }
  if (progress) progress(costs.size(), total);
  return summarize_plant_validation(std::move(costs), std::move(diverged));
}

std::vector<SisoResult> PlantTuningProblem::nominal_results(std::span<const ParameterVector> points) const {
  PlantBatch batch(BatchKind::plant_nominal, {}, scenarios_, options_,
                   std::vector<ParameterVector>(points.begin(), points.end()));
  evaluator_->run(batch);
  return std::move(batch.results());
}

void PlantTuningProblem::nominal_batch(std::span<const ParameterVector> points, std::span<double> costs,
                                       std::span<double> efforts, std::span<char> diverged) const {
  const std::vector<SisoResult> results = nominal_results(points);
  for (std::size_t c = 0; c < points.size(); ++c) {
    costs[c] = efforts[c] = 0.0;  // summed in task order from 0
    diverged[c] = 0;
    for (std::size_t t = 0; t < scenarios_.size(); ++t) {
      const SisoResult& r = results[t * points.size() + c];
      costs[c] += r.cost;
      efforts[c] += r.metrics.effort;
      if (r.metrics.diverged) diverged[c] = 1;
    }
  }
}

double PlantTuningProblem::constraint_violation(const ParameterVector& gains) const {
  const SisoController controller{options_.controller, gains};
  const PlantLoopAnalysis loop = analyze_plant_loop(controller, scenarios_.front().scenario().plant.transfer,
                                                    scenarios_.front().sample_time_s(), /*with_discrete=*/false,
                                                    kConstraintPointsPerDecade, /*plant_peaks=*/false);
  return plant_constraint_violation(constraints_, loop.continuous);
}

std::unique_ptr<WorkBatch> PlantTuningProblem::rebuild(std::span<const double> description) const {
  if (description.empty()) throw std::invalid_argument("PlantTuningProblem: an empty batch description");
  const double kind = description[0];
  const auto candidates = [&](std::size_t header) {
    return PlantBatch::candidates_from_description(description.subspan(1 + header));
  };
  if (kind == static_cast<double>(BatchKind::plant_nominal)) {
    return std::make_unique<PlantBatch>(BatchKind::plant_nominal, std::vector<double>{}, scenarios_, options_,
                                        candidates(0));
  }
  if (kind == static_cast<double>(BatchKind::plant_constraints)) {
    return std::make_unique<ConstraintBatch>([this](const ParameterVector& g) { return constraint_violation(g); },
                                             candidates(0));
  }
  if (kind != static_cast<double>(BatchKind::plant_training) && kind != static_cast<double>(BatchKind::plant_validation)) {
    throw std::invalid_argument("PlantTuningProblem: no plant batch's kind: " + format_double(kind));
  }
  if (!robust_) throw std::invalid_argument("PlantTuningProblem: a batch of draws, but this problem has no uncertainty");
  if (kind == static_cast<double>(BatchKind::plant_training)) {
    return std::make_unique<PlantBatch>(BatchKind::plant_training, std::vector<double>{}, training_, options_,
                                        candidates(0));
  }
  const auto [first, count] = validation_header(description);
  auto drawn = std::make_shared<const std::vector<CompiledSisoScenario>>(validation_draws(first, count));
  return std::make_unique<PlantBatch>(BatchKind::plant_validation,
                                      std::vector<double>{static_cast<double>(first), static_cast<double>(count)}, *drawn,
                                      options_, candidates(2), drawn);
}

void PlantTuningProblem::evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) {
  if (!robust_) {
    std::vector<double> efforts(points.size());
    std::vector<char> diverged(points.size());
    nominal_batch(points, costs, efforts, diverged);
  } else {
    const std::size_t tasks = scenarios_.size();
    const std::size_t draws = training_.size() / tasks;
    PlantBatch batch(BatchKind::plant_training, {}, training_, options_,
                     std::vector<ParameterVector>(points.begin(), points.end()));
    evaluator_->run(batch);
    // draw_costs[p · draws + d]: point p's cost on training draw d, summed in task order from 0.
    std::vector<double> draw_costs(points.size() * draws, 0.0);
    for (std::size_t p = 0; p < points.size(); ++p) {
      for (std::size_t d = 0; d < draws; ++d) {
        for (std::size_t t = 0; t < tasks; ++t) draw_costs[p * draws + d] += batch.results()[(d * tasks + t) * points.size() + p].cost;
      }
      costs[p] = robust_->risk.of(std::span<const double>(draw_costs.data() + p * draws, draws));
    }
  }
  if (!constraints_.any()) return;
  ConstraintBatch batch([this](const ParameterVector& g) { return constraint_violation(g); },
                        std::vector<ParameterVector>(points.begin(), points.end()));
  evaluator_->run(batch);
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (batch.violations()[p] > 0.0) costs[p] = ceiling_ + 1.0 + batch.violations()[p];
  }
}

}  // namespace fopid
