#pragma once
// The statistics of an optimiser study: K runs (seeds) of each optimiser on one problem, compared
// by fixed-target and fixed-budget measures as COCO and IOHprofiler practice has it. Pure
// functions of the runs' histories: nothing here simulates.
//
// Definitions (references at the end):
//
// best_known  the best final cost over every run of the study, or a value the user gives.
// target      cost(precision) = best_known + precision |best_known|: best_known (1 + precision)
//             for the positive costs of this project (COCO's relative precision); for a negative
//             best_known the same distance above it (best_known (1 + precision) would lie below
//             the best known cost); for best_known = 0 the absolute precision, cost = precision.
// runtime     of a run for a target: the evaluation count (1-based) of the first history entry
//             whose best cost is <= the target; none if no entry is.
// ERT         COCO's expected running time [1, section "Averaging runtime"; 2]: the evaluations
//             of all runs until they reach the target (the runtime), or their whole spent
//             evaluations where they never do, summed and divided by the number of successes;
//             none (JSON null) without a success.
// ERT ci95    percentile bootstrap over runs [3]: kBootstrapResamples resamples of the
//             optimiser's n runs (taken in the order of their seeds) drawn with replacement; one
//             set of resamples serves every precision. Slot i of resample r is run
//             bits mod n, bits = key.then(r).then(i).bits() (counter_random.hpp; key =
//             bootstrap_key(study seed, optimiser name), so an optimiser's interval does not
//             depend on the other optimisers of the study), the lowest 2^64 mod n values of bits
//             rejected and redrawn as key.then(r).then(i).then(attempt) so that every run is
//             exactly as likely: integer arithmetic only, the same draws on every platform.
//             The ERT of each resample, +infinity for a resample without a success; the type-7
//             quantiles 0.025 and 0.975 of those (statistics.hpp). An end that is +infinity
//             (more than about 2.5 % of the resamples, or 97.5 %, have no success) is reported
//             as none: the interval is unbounded above.
// fixed budget the best-so-far cost of a run at b evaluations: that of the last history entry
//             with evaluation <= b; none before its first entry (that run is left out at b). A
//             run that stopped before b (interrupted) counts with its final best cost. Quartiles
//             over the runs with a value, type 7 [4, "fixed-budget"]. The budgets: 10, 20, 50,
//             100, 200, 500, ... (1-2-5 per decade, from 10) below the study's budget (the largest
//             run budget), then that budget.
// regret      best-so-far cost - best_known (negative only below a given best_known).
// win rate    W(A, B) = share of all seed pairs (A's run with seed s, B's run with seed t, every
//             s and t) in which A's final cost is lower than B's; a tie counts one half. Hence
//             W(A, B) + W(B, A) = 1 and W(A, A) = 1/2.
// rank sum    rank_sum_test (statistics.hpp) of an optimiser's final costs (x) against the
//             reference optimiser's (y, default "ea"): U counts the pairs where x's cost is
//             higher, so a small U means x is better. Not computed for the reference itself, nor
//             when the study has no reference run.
// ECDF        COCO's runtime distribution over (runs x targets) [1, "Empirical distribution
//             functions"]: at e evaluations, the share of the pairs (run, target) whose runtime
//             is <= e. The targets: 51 precisions 1e-4 ... 10, ten per decade as the R10
//             preferred numbers (ISO 3: 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8; log-spaced to
//             within 1 %, each a correctly rounded product of two constants), i.e. from within 0.01 % of best_known to 11
//             times it. The evaluations: the R10 numbers times powers of ten, rounded down to
//             whole evaluations, without repeats, up to the budget, then the budget.
//
// [1] N. Hansen, A. Auger, D. Brockhoff, D. Tusar, T. Tusar, "COCO: Performance Assessment",
//     arXiv:1605.03560, 2016 (numbbo.github.io/coco-doc/perf-assessment).
// [2] A. Auger, N. Hansen, "Performance evaluation of an advanced local search evolutionary
//     algorithm", IEEE CEC 2005 (the "SP1" estimator; IOHanalyzer's ERT estimator is SP()).
// [3] B. Efron, R. Tibshirani, "An Introduction to the Bootstrap", 1993, ch. 13 (percentile
//     intervals).
// [4] C. Doerr, H. Wang, F. Ye, S. van Rijn, T. Baeck, "IOHprofiler: A Benchmarking and Profiling
//     Tool for Iterative Optimization Heuristics", arXiv:1810.05281, 2018.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fopid/control/gains.hpp"
#include "fopid/support/counter_random.hpp"
#include "fopid/support/statistics.hpp"

namespace fopid {

inline constexpr int kBootstrapResamples = 2000;

// One improvement of a run's best cost (as HistoryEntry in problem.hpp, without the point).
struct StudyImprovement {
  std::int64_t evaluation = 0;  // 1-based count of the evaluation that found it
  double best_cost = 0.0;
};

// One run of a study. The study fills it from a RunResult (run_result.hpp) and its seed:
//   StudyRun run{r.optimizer, seed, r.evaluations, budget, r.best_cost, r.best_point, {}};
//   for (const HistoryEntry& h : r.history) run.history.push_back({h.evaluation, h.best_cost});
// A run that made no evaluation (stopped before its first batch) has nothing to count: leave it
// out.
struct StudyRun {
  std::string optimizer;  // the name that groups runs: an optimiser or a controller variant
  std::uint64_t seed = 0;
  std::int64_t evaluations = 0;  // spent, in [1, budget]
  std::int64_t budget = 0;       // asked for, >= 1
  double best_cost = 0.0;        // the final best cost: that of the last history entry
  ParameterVector best_point{};
  // Evaluations strictly increasing in [1, evaluations], costs finite and not increasing (an
  // entry that repeats the best cost at the last evaluation, as RunResult has it, is allowed).
  std::vector<StudyImprovement> history;
};

// Throws InputError "<where>: runs[<i>] (<optimizer>, seed <s>): <rule>" (i from 0) for the
// first run that breaks a rule above, or whose (optimizer, seed) repeats an earlier run's;
// InputError "<where>: no runs" for none.
void validate_study_runs(std::span<const StudyRun> runs, const std::string& where);

// The best-so-far cost after `evaluations` evaluations; none before the first history entry.
std::optional<double> best_cost_after(const StudyRun& run, std::int64_t evaluations);
// The runtime to `target`: the first history entry's evaluation with best cost <= target.
std::optional<std::int64_t> evaluations_to_reach(const StudyRun& run, double target);

// The key of an optimiser's bootstrap draws: CounterKey(study_seed).then(text_word(optimizer)).
CounterKey bootstrap_key(std::uint64_t study_seed, const std::string& optimizer);

// The best final cost of the runs (not empty).
double best_final_cost(std::span<const StudyRun> runs);
double target_cost(double best_known, double precision);

// The budgets of the fixed-budget table and the evaluations of the ECDF and regret series for a
// study budget >= 1 (see above), increasing, the last one the budget.
std::vector<std::int64_t> fixed_budget_grid(std::int64_t budget);
std::vector<std::int64_t> ecdf_evaluation_grid(std::int64_t budget);
// The ECDF's 51 precisions, increasing.
std::vector<double> ecdf_precisions();

struct ErtEntry {
  double precision = 0.0;
  double target = 0.0;            // target_cost(best_known, precision)
  std::optional<double> ert;      // evaluations; none without a success
  std::optional<double> ci_low;   // none: more than 97.5 % of the resamples had no success
  std::optional<double> ci_high;  // none: unbounded, more than 2.5 % had none
  int successes = 0;
  int runs = 0;
};

// ERT with its interval for each precision, from the runs of one optimiser (not empty).
std::vector<ErtEntry> ert_table(std::span<const StudyRun> runs, double best_known,
                                std::span<const double> precisions, int resamples, const CounterKey& key);

struct BudgetQuartiles {
  std::int64_t budget = 0;
  int runs = 0;                   // the runs with a value at this budget
  std::optional<Quartiles> cost;  // none when no run has a value
};

// Quartiles of best-so-far cost - offset (offset 0: the cost; best_known: the regret).
std::vector<BudgetQuartiles> fixed_budget_quartiles(std::span<const StudyRun> runs,
                                                    std::span<const std::int64_t> budgets,
                                                    double offset = 0.0);

// W(A, B) of the runs of A and of B (neither empty).
double win_rate(std::span<const StudyRun> a, std::span<const StudyRun> b);

// At each evaluation count, the share of (run, target) pairs reached (runs not empty).
std::vector<double> runtime_ecdf(std::span<const StudyRun> runs, std::span<const double> targets,
                                 std::span<const std::int64_t> evaluations);

struct StudyOptions {
  std::optional<double> best_known;  // given; else the best final cost of the study
  std::vector<double> precisions = {1e-1, 1e-2, 1e-3, 1e-4};
  int bootstrap_resamples = kBootstrapResamples;
  std::uint64_t bootstrap_seed = 1;
  std::string reference = "ea";  // the rank-sum tests are against this optimiser's runs

  // Throws InputError naming the field: a best_known or precision that is not finite, a
  // precision <= 0, no precision, resamples outside [1, 10^6], an empty reference name.
  void validate() const;
};

struct OptimizerStatistics {
  std::string optimizer;
  int runs = 0;
  std::vector<ErtEntry> ert;                  // per StudyOptions::precisions
  std::vector<BudgetQuartiles> fixed_budget;  // of the cost, at StudyStatistics::fixed_budgets
  std::vector<BudgetQuartiles> regret;        // of the regret, at ecdf_evaluations
  std::vector<double> ecdf;                   // at ecdf_evaluations
  std::optional<RankSumTest> rank_sum;        // against the reference; see above
  int reference_runs = 0;                     // the reference's runs, when rank_sum is set
};

struct StudyStatistics {
  double best_known = 0.0;
  bool best_known_given = false;
  std::int64_t budget = 0;  // the largest run budget
  std::vector<double> precisions;
  int bootstrap_resamples = 0;
  std::uint64_t bootstrap_seed = 0;
  std::string reference;
  std::vector<std::int64_t> fixed_budgets;
  std::vector<std::int64_t> ecdf_evaluations;
  std::vector<double> ecdf_precisions;
  std::vector<OptimizerStatistics> optimizers;  // in the order their first run appears
  std::vector<std::vector<double>> win_rate;    // win_rate[a][b] = W(optimizers[a], optimizers[b])
};

// Validates the runs (validate_study_runs) and the options, then computes everything above.
// Each optimiser's runs are taken in the order of their seeds, so the result depends on the runs
// and options only, not on the order they are listed in (but for the order of `optimizers`). The
// bootstrap draws are the same on every standard library; the normal-approximation p-values use
// the C library's erfc, which may differ in the last bits between C libraries.
StudyStatistics compute_study_statistics(std::span<const StudyRun> runs, const StudyOptions& options = {},
                                         const std::string& where = "study");

}  // namespace fopid
