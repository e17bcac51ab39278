#include "fopid/tuning/study_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

constexpr int kMaxBootstrapResamples = 1'000'000;

std::string run_label(std::size_t index, const StudyRun& run) {
  return "runs[" + std::to_string(index) + "] (" + run.optimizer + ", seed " + std::to_string(run.seed) + ")";
}

// "" if the run keeps the rules of StudyRun, otherwise the first rule it breaks.
std::string run_error(const StudyRun& run) {
  if (run.optimizer.empty()) return "optimizer: must not be empty";
  for (char c : run.optimizer) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return "optimizer: must not hold control characters";
  }
  if (run.budget < 1) return "budget = " + std::to_string(run.budget) + ": must be >= 1";
  if (run.evaluations < 1 || run.evaluations > run.budget) {
    return "evaluations = " + std::to_string(run.evaluations) + ": must lie in [1, the budget " +
           std::to_string(run.budget) + "]";
  }
  if (!std::isfinite(run.best_cost))
    return "best_cost = " + format_double(run.best_cost) + ": must be finite";
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    if (!std::isfinite(run.best_point[i])) {
      return "best_point." + std::string(kParameterNames[i]) + ": must be finite";
    }
  }
  if (run.history.empty()) return "history: must not be empty (a run makes at least one evaluation)";
  for (std::size_t i = 0; i < run.history.size(); ++i) {
    const StudyImprovement& h = run.history[i];
    const std::string entry = "history entry " + std::to_string(i) + ": ";
    if (h.evaluation < 1 || h.evaluation > run.evaluations) {
      return entry + "evaluation = " + std::to_string(h.evaluation) + ": must lie in [1, evaluations " +
             std::to_string(run.evaluations) + "]";
    }
    if (!std::isfinite(h.best_cost))
      return entry + "best_cost = " + format_double(h.best_cost) + ": must be finite";
    if (i > 0) {
      const StudyImprovement& before = run.history[i - 1];
      if (h.evaluation <= before.evaluation) {
        return entry + "evaluation = " + std::to_string(h.evaluation) +
               ": must be after the previous entry's " + std::to_string(before.evaluation);
      }
      if (h.best_cost > before.best_cost) {
        return entry + "best_cost = " + format_double(h.best_cost) +
               ": must not exceed the previous entry's " + format_double(before.best_cost);
      }
    }
  }
  if (run.history.back().best_cost != run.best_cost) {
    return "best_cost = " + format_double(run.best_cost) + ": must be the last history entry's " +
           format_double(run.history.back().best_cost);
  }
  return "";
}

// The runs' runtimes for each target (none = never reached), runs in the outer index.
std::vector<std::vector<std::optional<std::int64_t>>> runtimes(std::span<const StudyRun> runs,
                                                               std::span<const double> targets) {
  std::vector<std::vector<std::optional<std::int64_t>>> out(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (double target : targets) out[r].push_back(evaluations_to_reach(runs[r], target));
  }
  return out;
}

std::optional<double> finite_or_none(double value) {
  if (std::isinf(value)) return std::nullopt;
  return value;
}

}  // namespace

void validate_study_runs(std::span<const StudyRun> runs, const std::string& where) {
  if (runs.empty()) throw InputError(where + ": no runs");
  std::set<std::pair<std::string, std::uint64_t>> seen;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string error = run_error(runs[i]);
    if (!error.empty()) throw InputError(where + ": " + run_label(i, runs[i]) + ": " + error);
    if (!seen.insert({runs[i].optimizer, runs[i].seed}).second) {
      throw InputError(where + ": " + run_label(i, runs[i]) +
                       ": repeats an earlier run (each optimiser's seeds must differ)");
    }
  }
}

CounterKey bootstrap_key(std::uint64_t study_seed, const std::string& optimizer) {
  return CounterKey(study_seed).then(text_word(optimizer));
}

std::optional<double> best_cost_after(const StudyRun& run, std::int64_t evaluations) {
  const auto after =
      std::upper_bound(run.history.begin(), run.history.end(), evaluations,
                       [](std::int64_t e, const StudyImprovement& h) { return e < h.evaluation; });
  if (after == run.history.begin()) return std::nullopt;
  return std::prev(after)->best_cost;
}

std::optional<std::int64_t> evaluations_to_reach(const StudyRun& run, double target) {
  for (const StudyImprovement& h : run.history) {
    if (h.best_cost <= target) return h.evaluation;
  }
  return std::nullopt;
}

double best_final_cost(std::span<const StudyRun> runs) {
  if (runs.empty()) throw std::invalid_argument("best_final_cost: no runs");
  double best = std::numeric_limits<double>::infinity();
  for (const StudyRun& run : runs) best = std::min(best, run.best_cost);
  return best;
}

double target_cost(double best_known, double precision) {
  if (best_known == 0.0) return precision;
  return best_known + precision * std::fabs(best_known);
}

std::vector<std::int64_t> fixed_budget_grid(std::int64_t budget) {
  if (budget < 1) throw std::invalid_argument("fixed_budget_grid: budget must be >= 1");
  std::vector<std::int64_t> grid;
  for (std::int64_t decade = 10; decade < budget && decade <= std::numeric_limits<std::int64_t>::max() / 10;
       decade *= 10) {
    for (std::int64_t step : {1, 2, 5}) {
      if (step * decade < budget) grid.push_back(step * decade);
    }
  }
  grid.push_back(budget);
  return grid;
}

namespace {
// The R10 preferred numbers (ISO 3) times 100, in one decade.
constexpr std::int64_t kR10Hundredths[] = {100, 125, 160, 200, 250, 315, 400, 500, 630, 800};
}  // namespace

std::vector<std::int64_t> ecdf_evaluation_grid(std::int64_t budget) {
  if (budget < 1) throw std::invalid_argument("ecdf_evaluation_grid: budget must be >= 1");
  std::vector<std::int64_t> grid;
  for (std::int64_t decade = 1; decade < budget && decade <= std::numeric_limits<std::int64_t>::max() / 1000;
       decade *= 10) {
    for (std::int64_t hundredths : kR10Hundredths) {
      const std::int64_t value = hundredths * decade / 100;
      if (value < budget && (grid.empty() || value > grid.back())) grid.push_back(value);
    }
  }
  grid.push_back(budget);
  return grid;
}

std::vector<double> ecdf_precisions() {
  std::vector<double> out;
  for (double decade : {1e-4, 1e-3, 1e-2, 1e-1, 1.0}) {
    for (std::int64_t hundredths : kR10Hundredths) {
      out.push_back(static_cast<double>(hundredths) / 100.0 * decade);
    }
  }
  out.push_back(10.0);
  return out;
}

std::vector<ErtEntry> ert_table(std::span<const StudyRun> runs, double best_known,
                                std::span<const double> precisions, int resamples, const CounterKey& key) {
  if (runs.empty()) throw std::invalid_argument("ert_table: no runs");
  if (resamples < 1) throw std::invalid_argument("ert_table: resamples must be >= 1");
  std::vector<double> targets;
  for (double p : precisions) targets.push_back(target_cost(best_known, p));
  const auto times = runtimes(runs, targets);
  // What run r adds to the sum of evaluations for target k, and whether it is a success.
  auto spent = [&](std::size_t r, std::size_t k) { return times[r][k].value_or(runs[r].evaluations); };

  std::vector<ErtEntry> table;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    ErtEntry e;
    e.precision = precisions[k];
    e.target = targets[k];
    e.runs = static_cast<int>(runs.size());
    std::int64_t sum = 0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      sum += spent(r, k);
      if (times[r][k]) ++e.successes;
    }
    if (e.successes > 0) e.ert = static_cast<double>(sum) / e.successes;
    table.push_back(e);
  }

  // One set of resamples for every target: resample i draws n run indices with replacement.
  const auto n = static_cast<std::uint64_t>(runs.size());
  const std::uint64_t rejected = (0 - n) % n;  // 2^64 mod n: below it, bits mod n would favour low runs
  std::vector<std::vector<double>> resampled(targets.size(), std::vector<double>(resamples));
  std::vector<std::size_t> draw(runs.size());
  for (int i = 0; i < resamples; ++i) {
    const CounterKey resample = key.then(static_cast<std::uint64_t>(i));
    for (std::size_t slot = 0; slot < draw.size(); ++slot) {
      const CounterKey at = resample.then(slot);
      std::uint64_t bits = at.bits();
      for (std::uint64_t attempt = 0; bits < rejected; ++attempt) bits = at.then(attempt).bits();
      draw[slot] = static_cast<std::size_t>(bits % n);
    }
    for (std::size_t k = 0; k < targets.size(); ++k) {
      std::int64_t sum = 0;
      int successes = 0;
      for (std::size_t r : draw) {
        sum += spent(r, k);
        if (times[r][k]) ++successes;
      }
      resampled[k][i] =
          successes > 0 ? static_cast<double>(sum) / successes : std::numeric_limits<double>::infinity();
    }
  }
  for (std::size_t k = 0; k < targets.size(); ++k) {
    std::sort(resampled[k].begin(), resampled[k].end());
    table[k].ci_low = finite_or_none(quantile_type7(resampled[k], 0.025));
    table[k].ci_high = finite_or_none(quantile_type7(resampled[k], 0.975));
  }
  return table;
}

std::vector<BudgetQuartiles> fixed_budget_quartiles(std::span<const StudyRun> runs,
                                                    std::span<const std::int64_t> budgets, double offset) {
  std::vector<BudgetQuartiles> out;
  for (std::int64_t budget : budgets) {
    std::vector<double> values;
    for (const StudyRun& run : runs) {
      if (const auto cost = best_cost_after(run, budget)) values.push_back(*cost - offset);
    }
    BudgetQuartiles q;
    q.budget = budget;
    q.runs = static_cast<int>(values.size());
    if (!values.empty()) q.cost = quartiles(std::move(values));
    out.push_back(q);
  }
  return out;
}

double win_rate(std::span<const StudyRun> a, std::span<const StudyRun> b) {
  if (a.empty() || b.empty()) throw std::invalid_argument("win_rate: no runs");
  // Twice the wins, so that a tie adds one: an integer count, divided once.
  std::int64_t twice_wins = 0;
  for (const StudyRun& x : a) {
    for (const StudyRun& y : b)
      twice_wins += x.best_cost < y.best_cost ? 2 : (x.best_cost == y.best_cost ? 1 : 0);
  }
  return static_cast<double>(twice_wins) /
         (2.0 * static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

std::vector<double> runtime_ecdf(std::span<const StudyRun> runs, std::span<const double> targets,
                                 std::span<const std::int64_t> evaluations) {
  if (runs.empty() || targets.empty()) throw std::invalid_argument("runtime_ecdf: no runs or no targets");
  std::vector<std::int64_t> reached;  // the runtimes of the pairs that reach their target, sorted
  for (const auto& per_run : runtimes(runs, targets)) {
    for (const auto& t : per_run) {
      if (t) reached.push_back(*t);
    }
  }
  std::sort(reached.begin(), reached.end());
  const double pairs = static_cast<double>(runs.size() * targets.size());
  std::vector<double> out;
  for (std::int64_t e : evaluations) {
    const auto count = std::upper_bound(reached.begin(), reached.end(), e) - reached.begin();
    out.push_back(static_cast<double>(count) / pairs);
  }
  return out;
}

void StudyOptions::validate() const {
  if (best_known && !std::isfinite(*best_known)) {
    throw InputError("StudyOptions::best_known = " + format_double(*best_known) +
                     ": must be a finite number");
  }
  if (precisions.empty()) throw InputError("precisions: at least one is needed");
  for (double p : precisions) {
    if (!std::isfinite(p) || p <= 0.0) {
      throw InputError("precision = " + format_double(p) + ": must be a finite number > 0");
    }
  }
  if (bootstrap_resamples < 1 || bootstrap_resamples > kMaxBootstrapResamples) {
    throw InputError("bootstrap resamples = " + std::to_string(bootstrap_resamples) + ": must lie in [1, " +
                     std::to_string(kMaxBootstrapResamples) + "]");
  }
  if (reference.empty()) throw InputError("reference optimizer: must not be empty");
}

StudyStatistics compute_study_statistics(std::span<const StudyRun> runs, const StudyOptions& options,
                                         const std::string& where) {
  options.validate();
  validate_study_runs(runs, where);

  StudyStatistics s;
  s.best_known_given = options.best_known.has_value();
  s.best_known = options.best_known.value_or(best_final_cost(runs));
  s.precisions = options.precisions;
  s.bootstrap_resamples = options.bootstrap_resamples;
  s.bootstrap_seed = options.bootstrap_seed;
  s.reference = options.reference;
  for (const StudyRun& run : runs) s.budget = std::max(s.budget, run.budget);
  s.fixed_budgets = fixed_budget_grid(s.budget);
  s.ecdf_evaluations = ecdf_evaluation_grid(s.budget);
  s.ecdf_precisions = ecdf_precisions();
  std::vector<double> ecdf_targets;
  for (double p : s.ecdf_precisions) ecdf_targets.push_back(target_cost(s.best_known, p));

  // The runs of each optimiser, in the order of first appearance, each group by seed.
  std::vector<std::vector<StudyRun>> groups;
  for (const StudyRun& run : runs) {
    auto named = std::find_if(s.optimizers.begin(), s.optimizers.end(),
                              [&](const OptimizerStatistics& o) { return o.optimizer == run.optimizer; });
    if (named == s.optimizers.end()) {
      s.optimizers.push_back({});
      s.optimizers.back().optimizer = run.optimizer;
      groups.emplace_back();
      groups.back().push_back(run);
    } else {
      groups[static_cast<std::size_t>(named - s.optimizers.begin())].push_back(run);
    }
  }
  for (auto& group : groups) {
    std::sort(group.begin(), group.end(),
              [](const StudyRun& a, const StudyRun& b) { return a.seed < b.seed; });
  }
  auto final_costs = [](const std::vector<StudyRun>& group) {
    std::vector<double> costs;
    for (const StudyRun& run : group) costs.push_back(run.best_cost);
    return costs;
  };
  const auto reference =
      std::find_if(s.optimizers.begin(), s.optimizers.end(),
                   [&](const OptimizerStatistics& o) { return o.optimizer == s.reference; });
  const std::vector<double> reference_costs =
      reference == s.optimizers.end()
          ? std::vector<double>{}
          : final_costs(groups[static_cast<std::size_t>(reference - s.optimizers.begin())]);

  for (std::size_t i = 0; i < groups.size(); ++i) {
    OptimizerStatistics& o = s.optimizers[i];
    const std::vector<StudyRun>& group = groups[i];
    o.runs = static_cast<int>(group.size());
    o.ert = ert_table(group, s.best_known, s.precisions, s.bootstrap_resamples,
                      bootstrap_key(s.bootstrap_seed, o.optimizer));
    o.fixed_budget = fixed_budget_quartiles(group, s.fixed_budgets);
    o.regret = fixed_budget_quartiles(group, s.ecdf_evaluations, s.best_known);
    o.ecdf = runtime_ecdf(group, ecdf_targets, s.ecdf_evaluations);
    if (!reference_costs.empty() && o.optimizer != s.reference) {
      o.rank_sum = rank_sum_test(final_costs(group), reference_costs);
      o.reference_runs = static_cast<int>(reference_costs.size());
    }
  }
  s.win_rate.assign(groups.size(), std::vector<double>(groups.size(), 0.0));
  for (std::size_t a = 0; a < groups.size(); ++a) {
    for (std::size_t b = 0; b < groups.size(); ++b) s.win_rate[a][b] = win_rate(groups[a], groups[b]);
  }
  return s;
}

}  // namespace fopid
