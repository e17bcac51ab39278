#include "fopid/tuning/tuning_problem.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "engine/batch_kind.hpp"
#include "engine/draw_batch.hpp"
#include "engine/parallel_for.hpp"
#include "engine/simulation_batch.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {

TuningProblem::TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options,
                             Bounds bounds, std::int64_t budget, int threads,
                             BatchEvaluator* evaluator)
    : Problem(bounds, budget),
      options_(options),
      threads_(resolve_thread_count(threads, "TuningProblem::threads")),
      own_evaluator_(evaluator == nullptr ? std::make_unique<ThreadEvaluator>(threads_) : nullptr),
      evaluator_(evaluator == nullptr ? own_evaluator_.get() : evaluator) {
  if (scenarios.empty()) throw InputError("TuningProblem: no scenario given");
  for (const Scenario& s : scenarios) {
    options.validate(s.sample_time_s);
    scenarios_.emplace_back(s);
  }
  plain_scenarios_ = scenarios;
  options_.record_trace = false;
  longest_first_.resize(scenarios_.size());
  std::iota(longest_first_.begin(), longest_first_.end(), 0);
  // The longest runs start first, so no thread is left with a long one at the end.
  std::stable_sort(longest_first_.begin(), longest_first_.end(), [&](std::size_t a, std::size_t b) {
    return scenarios_[a].sample_count() > scenarios_[b].sample_count();
  });
}

TuningProblem::TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options,
                             Bounds bounds, std::int64_t budget, int threads,
                             const RobustSettings& robust, std::uint64_t seed, BatchEvaluator* evaluator)
    : TuningProblem(scenarios, options, bounds, budget, threads, evaluator) {
  robust.validate();
  robust.uncertainty.check_for_run(scenarios);
  robust_ = robust;
  seed_ = seed;
  uncertainty_ = robust.uncertainty;
  training_ = std::make_unique<DrawSet>(scenarios_, robust_.uncertainty, seed, DrawStream::training, 0,
                                        static_cast<std::size_t>(robust.samples));
}

TuningProblem::TuningProblem(const std::vector<Scenario>& scenarios, const SimOptions& options, int threads,
                             const UncertaintySet& set, BatchEvaluator* evaluator)
    : TuningProblem(scenarios, options, Bounds{}, 0, threads, evaluator) {
  set.check_for_run(scenarios);
  uncertainty_ = set;
}

std::unique_ptr<WorkBatch> TuningProblem::rebuild(std::span<const double> description) const {
  if (!description.empty() && description[0] == static_cast<double>(BatchKind::nominal)) {
    return std::make_unique<SimulationBatch>(BatchKind::nominal, std::vector<double>{}, scenarios_, options_,
                                             SimulationBatch::candidates_from_description(description.subspan(1)));
  }
  DrawBatchKey key = DrawBatch::key_from_description(description);
  if (!uncertainty_) {
    throw std::invalid_argument("TuningProblem: a batch of draws, but this problem has no uncertainty set");
  }
  if (training_ != nullptr && training_->holds(key.seed, key.stream, key.first, key.count)) {
    return std::make_unique<DrawBatch>(scenarios_, options_, std::move(key.gains), *training_);
  }
  std::shared_ptr<const DrawSet>& kept = rebuilt_draws_[key.stream == DrawStream::training ? 0 : 1];
  if (kept == nullptr || !kept->holds(key.seed, key.stream, key.first, key.count)) {
    kept.reset();  // let the old draws go with their last batch, before the new ones are made
    kept = std::make_shared<const DrawSet>(scenarios_, *uncertainty_, key.seed, key.stream, key.first, key.count);
  }
  return std::make_unique<DrawBatch>(scenarios_, options_, std::move(key.gains), *kept, kept);
}

std::vector<SimResult> TuningProblem::simulate_batch_all(std::span<const Gains> gains) const {
  SimulationBatch batch(BatchKind::nominal, {}, scenarios_, options_, std::vector<Gains>(gains.begin(), gains.end()));
  evaluator_->run(batch);
  return std::move(batch.results());
}

std::vector<DrawRun> TuningProblem::simulate_draws_all(std::span<const Gains> gains, const DrawSet& draws) const {
  if (!uncertainty_) throw std::logic_error("TuningProblem::simulate_draws_all: no uncertainty set");
  DrawBatch batch(scenarios_, options_, std::vector<Gains>(gains.begin(), gains.end()), draws);
  evaluator_->run(batch);
  return std::move(batch.runs());
}

DrawCosts TuningProblem::draw_costs(std::span<const Gains> gains, const DrawSet& draws) const {
  return draw_costs(simulate_draws_all(gains, draws), gains.size(), draws.draws());
}

DrawCosts TuningProblem::draw_costs(std::span<const DrawRun> runs_by_scenario, std::size_t candidates,
                                    std::size_t draws) const {
  const std::size_t runs = candidates * draws;
  DrawCosts out{draws, std::vector<double>(runs, 0.0), std::vector<char>(runs, 0)};
  for (std::size_t p = 0; p < runs; ++p) {
    double total = 0.0;  // in scenario order
    for (std::size_t s = 0; s < scenarios_.size(); ++s) {
      total += runs_by_scenario[s * runs + p].cost;
      out.diverged[p] = out.diverged[p] || runs_by_scenario[s * runs + p].diverged;
    }
    out.cost[p] = total;
  }
  return out;
}

std::vector<double> TuningProblem::objectives(std::span<const Gains> gains) const {
  std::vector<double> costs(gains.size(), 0.0);
  if (training_ != nullptr) {
    const DrawCosts drawn = draw_costs(gains, *training_);
    const std::size_t D = drawn.draws;
    for (std::size_t c = 0; c < gains.size(); ++c) {
      costs[c] = robust_.risk.of(std::span<const double>(drawn.cost).subspan(c * D, D));
    }
    return costs;
  }
  const std::vector<SimResult> results = simulate_batch_all(gains);
  for (std::size_t c = 0; c < gains.size(); ++c) {
    double total = 0.0;  // in scenario order
    for (std::size_t s = 0; s < scenarios_.size(); ++s) total += results[s * gains.size() + c].cost;
    costs[c] = total;
  }
  return costs;
}

double TuningProblem::objective(const Gains& gains) const {
  return objectives(std::span<const Gains>(&gains, 1))[0];
}

void TuningProblem::evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) {
  std::vector<Gains> gains;
  gains.reserve(points.size());
  for (const ParameterVector& p : points) gains.push_back(Gains::from_vector(p));
  const std::vector<double> objective = objectives(gains);
  std::copy(objective.begin(), objective.end(), costs.begin());
  // The constraints are the nominal loop's (margins, and probes on the nominal plant), also for
  // a robust objective: every risk measure of draw costs is at most the worst draw's cost, which
  // is below the ceiling, so the feasibility rule holds for it too.
  if (!constraints_.any()) return;
  // Only a candidate that could become the best point is probed (stability_constraints.hpp).
  const std::vector<ConstraintCheck> checks = check_all(gains, costs, best_cost());
  latest_constraints_.clear();
  for (std::size_t c = 0; c < points.size(); ++c) {
    costs[c] = penalised_cost(costs[c], checks[c], cost_ceiling_);
    latest_constraints_.emplace_back(points[c], checks[c].values);
  }
}

void TuningProblem::set_constraints(const StabilityConstraints& constraints) {
  constraints.validate(plain_scenarios_);
  if (constraints.any()) common_sample_time(plain_scenarios_, "StabilityConstraints");
  constraints_ = constraints;
  cost_ceiling_ = cost_ceiling(plain_scenarios_, options_);
  latest_constraints_.clear();
}

std::vector<ConstraintCheck> TuningProblem::check_all(std::span<const Gains> gains, std::span<const double> costs,
                                                      double probe_below) const {
  // Cheapest first (stability_constraints.hpp): the margins of every candidate, then the nominal
  // runs of those that meet them, then the probes of those that meet everything else; each
  // (candidate, scenario) pair in parallel and written by index: the same checks whatever the
  // thread count.
  std::vector<ConstraintCheck> checks(gains.size());
  std::vector<char> due(gains.size(), 0);
  const double T0 = plain_scenarios_.front().sample_time_s;
  parallel_for(gains.size(), threads_, [&](std::size_t c) {
    checks[c].margins = stability_margins(gains[c], T0, options_.loop);
    due[c] = check_margin_constraints(constraints_, gains[c], T0, checks[c]) ? 1 : 0;
  });
  const std::size_t count = plain_scenarios_.size();
  // The candidates whose flag is set, and every (candidate, scenario) pair of them in parallel.
  const auto for_each_pair = [&](const auto& body) {
    std::vector<std::size_t> chosen;
    for (std::size_t c = 0; c < gains.size(); ++c) {
      if (due[c] != 0) chosen.push_back(c);
    }
    parallel_for(chosen.size() * count, threads_,
                 [&](std::size_t item) { body(chosen[item / count], item % count); });
  };
  std::vector<std::vector<RunProfile>> runs(gains.size());
  for (std::size_t c = 0; c < gains.size(); ++c) {
    if (due[c] != 0) runs[c].resize(count);
  }
  for_each_pair([&](std::size_t c, std::size_t s) {
    runs[c][s] = constraint_run(constraints_, plain_scenarios_[s], gains[c], options_);
  });
  for (std::size_t c = 0; c < gains.size(); ++c) {
    checks[c].runs = std::move(runs[c]);
    due[c] = add_run_constraints(constraints_, checks[c], count) ? 1 : 0;
    if (due[c] != 0 && !costs.empty() && !(costs[c] < probe_below)) {
      checks[c].probes_deferred = true;
      due[c] = 0;
    }
  }
  std::vector<std::vector<ProbeResult>> probes(gains.size());
  for (std::size_t c = 0; c < gains.size(); ++c) {
    if (due[c] != 0) probes[c].resize(count);
  }
  for_each_pair([&](std::size_t c, std::size_t s) {
    probes[c][s] = probe_scenario(plain_scenarios_[s], gains[c], options_, {constraints_.probe_horizon_s});
  });
  for (std::size_t c = 0; c < gains.size(); ++c) {
    checks[c].probes = std::move(probes[c]);
    add_probe_constraints(constraints_, checks[c], count);
  }
  return checks;
}

ConstraintCheck TuningProblem::check(const Gains& gains) const {
  if (!constraints_.any()) return {};
  return check_all(std::span<const Gains>(&gains, 1), {}, INFINITY).front();
}

bool TuningProblem::constraint_values(const ParameterVector& point, std::span<double> values) const {
  for (const auto& [evaluated, g] : latest_constraints_) {
    if (evaluated != point || g.size() != values.size()) continue;
    std::copy(g.begin(), g.end(), values.begin());
    return true;
  }
  return false;
}

std::vector<SimResult> TuningProblem::simulate_all(const Gains& gains, bool record_trace) const {
  std::vector<SimResult> results(scenarios_.size());
  SimOptions options = options_;
  options.record_trace = record_trace;
  // One candidate's scenarios, on this process's threads: with a trace (reports) they are no
  // work to send elsewhere.
  parallel_for(scenarios_.size(), threads_, [&](std::size_t i) {
    const std::size_t s = longest_first_[i];
    results[s] = simulate(scenarios_[s], gains, options);
  });
  return results;
}

}  // namespace fopid
