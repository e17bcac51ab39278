// The statistics of an optimiser study (study_statistics.hpp) on hand-made run histories: ERT
// with all, some or no successes, recomputed directly from the histories; the bootstrap interval;
// fixed-budget quartiles; the win-rate identities; the rank-sum tests; the grids; bad runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fopid/support/errors.hpp"
#include "fopid/support/counter_random.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/study_statistics.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_problems.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;

StudyRun make_run(const std::string& optimizer, std::uint64_t seed, std::int64_t evaluations,
                  std::vector<StudyImprovement> history, std::int64_t budget = 0) {
  StudyRun run;
  run.optimizer = optimizer;
  run.seed = seed;
  run.evaluations = evaluations;
  run.budget = budget > 0 ? budget : evaluations;
  run.history = std::move(history);
  run.best_cost = run.history.empty() ? 0.0 : run.history.back().best_cost;
  run.best_point = {1, 2, 3, 0.5, 0.5};
  return run;
}

// A deterministic pseudo-random run: improvements at random evaluations, costs falling towards 1.
StudyRun random_run(const std::string& optimizer, std::uint64_t seed, std::int64_t budget) {
  const CounterKey key = CounterKey(seed).then(text_word(optimizer));
  std::uint64_t drawn = 0;
  struct {
    const CounterKey& key;
    std::uint64_t& drawn;
    std::uint64_t below(std::uint64_t n) { return key.then(drawn++).bits() % n; }  // bias ~n/2^64
  } g{key, drawn};
  std::vector<StudyImprovement> history;
  double cost = 5.0 + static_cast<double>(g.below(1000)) / 100.0;
  history.push_back({1, cost});
  std::int64_t e = 1;
  while (true) {
    e += 1 + static_cast<std::int64_t>(g.below(static_cast<std::uint64_t>(budget / 8)));
    if (e > budget) break;
    cost = 1.0 + (cost - 1.0) * static_cast<double>(g.below(1000)) / 1000.0;
    history.push_back({e, cost});
  }
  return make_run(optimizer, seed, budget, history);
}

// The runtime of a run for a target, found the slow way: evaluation by evaluation, the best cost
// so far from the history entries at or before it.
std::optional<std::int64_t> runtime_by_scanning(const StudyRun& run, double target) {
  for (std::int64_t e = 1; e <= run.evaluations; ++e) {
    double best = std::numeric_limits<double>::infinity();
    for (const StudyImprovement& h : run.history) {
      if (h.evaluation <= e) best = std::min(best, h.best_cost);
    }
    if (best <= target) return e;
  }
  return std::nullopt;
}

TEST(StudyTargets, RelativeAboveAPositiveOrNegativeBestAndAbsoluteAtZero) {
  EXPECT_DOUBLE_EQ(target_cost(10.0, 0.1), 11.0);
  EXPECT_DOUBLE_EQ(target_cost(12.32467, 1e-3), 12.32467 * 1.001);
  EXPECT_DOUBLE_EQ(target_cost(-10.0, 0.1), -9.0);  // above the best, not below it
  EXPECT_EQ(target_cost(0.0, 0.01), 0.01);
}

TEST(StudyErt, AllRunsSucceed) {
  const std::vector<StudyRun> runs = {make_run("a", 1, 10, {{1, 10}, {5, 2}, {8, 1}}),
                                      make_run("a", 2, 10, {{1, 5}, {3, 1.05}})};
  // Target 1.1: reached at evaluations 8 and 3.
  const auto table = ert_table(runs, 1.0, std::vector<double>{0.1}, 200, CounterKey(1));
  ASSERT_EQ(table.size(), 1u);
  EXPECT_DOUBLE_EQ(table[0].target, 1.1);
  EXPECT_EQ(table[0].successes, 2);
  EXPECT_EQ(table[0].runs, 2);
  ASSERT_TRUE(table[0].ert);
  EXPECT_EQ(*table[0].ert, 5.5);
  // Target 1.01: only the first run, at 8; the second adds its 10 evaluations.
  const auto finer = ert_table(runs, 1.0, std::vector<double>{0.01}, 200, CounterKey(1));
  EXPECT_EQ(finer[0].successes, 1);
  EXPECT_EQ(*finer[0].ert, 18.0);
}

TEST(StudyErt, SomeRunsFailAndAddTheirWholeEvaluations) {
  const std::vector<StudyRun> runs = {make_run("a", 1, 10, {{1, 10}, {5, 2}, {8, 1}}),
                                      make_run("a", 2, 10, {{1, 5}, {3, 1}}),
                                      make_run("a", 3, 7, {{1, 4}, {6, 3}}, 10)};  // stopped at 7
  const auto table = ert_table(runs, 1.0, std::vector<double>{0.1}, 200, CounterKey(1));
  EXPECT_EQ(table[0].successes, 2);
  EXPECT_EQ(*table[0].ert, (8.0 + 3.0 + 7.0) / 2.0);  // the evaluations spent, not the budget
}

TEST(StudyErt, NoSuccessIsNoneWithAnUnboundedInterval) {
  const std::vector<StudyRun> runs = {make_run("a", 1, 10, {{1, 10}, {5, 2}}),
                                      make_run("a", 2, 10, {{1, 5}, {3, 3}})};
  const auto table = ert_table(runs, 1.0, std::vector<double>{0.1, 1e-4}, 500, CounterKey(3));
  for (const ErtEntry& e : table) {
    EXPECT_EQ(e.successes, 0);
    EXPECT_FALSE(e.ert);
    EXPECT_FALSE(e.ci_low);
    EXPECT_FALSE(e.ci_high);
  }
}

TEST(StudyErt, ATargetReachedExactlyAtTheLastEvaluationIsASuccess) {
  // The cost equal to the target counts (<=), at the run's very last evaluation.
  const std::vector<StudyRun> runs = {make_run("a", 1, 10, {{1, 5}, {10, 1.1}})};
  const auto table = ert_table(runs, 1.0, std::vector<double>{0.1}, 100, CounterKey(1));
  EXPECT_DOUBLE_EQ(table[0].target, 1.1);
  EXPECT_EQ(table[0].successes, 1);
  EXPECT_EQ(*table[0].ert, 10.0);
  // One run: every resample is that run, so the interval is the point.
  EXPECT_EQ(*table[0].ci_low, 10.0);
  EXPECT_EQ(*table[0].ci_high, 10.0);
}

TEST(StudyErt, EqualsADirectRecomputationFromTheHistories) {
  std::vector<StudyRun> runs;
  for (std::uint64_t seed = 1; seed <= 15; ++seed) runs.push_back(random_run("ea", seed, 4000));
  const double best_known = best_final_cost(runs);
  const std::vector<double> precisions = {1e-1, 1e-2, 1e-3, 1e-4, 0.5, 2.0};
  const auto table = ert_table(runs, best_known, precisions, 100, CounterKey(1));
  int some_success = 0;
  for (std::size_t k = 0; k < precisions.size(); ++k) {
    EXPECT_DOUBLE_EQ(table[k].target, best_known * (1.0 + precisions[k]));
    const double target = table[k].target;
    std::int64_t sum = 0;
    int successes = 0;
    for (const StudyRun& run : runs) {
      const auto t = runtime_by_scanning(run, target);
      EXPECT_EQ(t, evaluations_to_reach(run, target));
      sum += t ? *t : run.evaluations;
      successes += t ? 1 : 0;
    }
    EXPECT_EQ(table[k].successes, successes) << "precision " << precisions[k];
    if (successes == 0) {
      EXPECT_FALSE(table[k].ert);
    } else {
      ++some_success;
      EXPECT_EQ(*table[k].ert, static_cast<double>(sum) / successes) << "precision " << precisions[k];
    }
  }
  EXPECT_GE(some_success, 3);  // the test data exercise the successful path
}

TEST(StudyErt, BootstrapIntervalHoldsThePointAndRepeatsFromItsSeed) {
  std::vector<StudyRun> runs;
  for (std::uint64_t seed = 1; seed <= 15; ++seed) runs.push_back(random_run("ea", seed, 4000));
  const double best_known = best_final_cost(runs);
  const std::vector<double> precisions = {1e-1, 1e-2, 1e-3, 0.5, 2.0};
  const auto first = ert_table(runs, best_known, precisions, kBootstrapResamples, CounterKey(42));
  const auto again = ert_table(runs, best_known, precisions, kBootstrapResamples, CounterKey(42));
  const auto other = ert_table(runs, best_known, precisions, kBootstrapResamples, CounterKey(43));
  bool differs = false;
  for (std::size_t k = 0; k < precisions.size(); ++k) {
    EXPECT_EQ(first[k].ci_low, again[k].ci_low);
    EXPECT_EQ(first[k].ci_high, again[k].ci_high);
    if (!first[k].ert) continue;
    ASSERT_TRUE(first[k].ci_low) << "precision " << precisions[k];
    EXPECT_LE(*first[k].ci_low, *first[k].ert) << "precision " << precisions[k];
    if (first[k].ci_high) {
      EXPECT_GE(*first[k].ci_high, *first[k].ert) << "precision " << precisions[k];
    }
    differs = differs || first[k].ci_low != other[k].ci_low || first[k].ci_high != other[k].ci_high;
  }
  EXPECT_TRUE(differs);  // the seed matters
}

// One success (runtime 4) and one failure (10 evaluations): a resample is {s, s} with
// probability 1/4 (ERT 4), {s, f} 1/2 (ERT 14) or {f, f} 1/4 (no success: +infinity). The 2.5 %
// quantile is 4; the 97.5 % one lies among the infinite resamples: no upper end.
TEST(StudyErt, ResamplesWithoutSuccessMakeTheUpperEndUnbounded) {
  const std::vector<StudyRun> runs = {make_run("a", 1, 10, {{1, 5}, {4, 1}}),
                                      make_run("a", 2, 10, {{1, 5}, {3, 3}})};
  const auto table = ert_table(runs, 1.0, std::vector<double>{0.1}, kBootstrapResamples, CounterKey(9));
  EXPECT_EQ(*table[0].ert, 14.0);
  ASSERT_TRUE(table[0].ci_low);
  EXPECT_EQ(*table[0].ci_low, 4.0);
  EXPECT_FALSE(table[0].ci_high);
}

// The interval recomputed from the documented draws: slot i of resample r is run
// key.then(r).then(i).bits() mod n (a rejection needs bits < 2^64 mod n: never, in practice).
TEST(StudyErt, BootstrapDrawsAreTheDocumentedCounterKeys) {
  std::vector<StudyRun> runs;
  for (std::uint64_t seed = 1; seed <= 7; ++seed) runs.push_back(random_run("ea", seed, 400));
  const double best_known = best_final_cost(runs);
  const double target = target_cost(best_known, 0.5);
  const CounterKey key = bootstrap_key(3, "ea");
  EXPECT_EQ(key, CounterKey(3).then(text_word("ea")));
  EXPECT_FALSE(key == bootstrap_key(3, "eb"));
  EXPECT_FALSE(key == bootstrap_key(4, "ea"));
  const int resamples = 300;
  std::vector<double> erts;
  for (int r = 0; r < resamples; ++r) {
    std::int64_t sum = 0;
    int successes = 0;
    for (std::uint64_t i = 0; i < runs.size(); ++i) {
      const StudyRun& run = runs[key.then(static_cast<std::uint64_t>(r)).then(i).bits() % runs.size()];
      const auto t = evaluations_to_reach(run, target);
      sum += t ? *t : run.evaluations;
      successes += t ? 1 : 0;
    }
    erts.push_back(successes > 0 ? static_cast<double>(sum) / successes
                                 : std::numeric_limits<double>::infinity());
  }
  std::sort(erts.begin(), erts.end());
  const auto table = ert_table(runs, best_known, std::vector<double>{0.5}, resamples, key);
  ASSERT_TRUE(std::isfinite(quantile_type7(erts, 0.975)));
  EXPECT_EQ(*table[0].ci_low, quantile_type7(erts, 0.025));
  EXPECT_EQ(*table[0].ci_high, quantile_type7(erts, 0.975));
}

TEST(StudyFixedBudget, QuartilesOfTheBestSoFarOnKnownSamples) {
  // At 10 evaluations the best costs so far are 4, 1, 3 and 2 (quartiles 1.75, 2.5, 3.25); the
  // fifth run's first evaluation is counted after 10 (a history from elsewhere), so it has none.
  const std::vector<StudyRun> runs = {make_run("a", 1, 100, {{1, 9}, {10, 4}, {50, 0.5}}),
                                      make_run("a", 2, 100, {{2, 1}}),
                                      make_run("a", 3, 100, {{5, 3}, {11, 2}}),
                                      make_run("a", 4, 100, {{1, 2}}), make_run("a", 5, 100, {{20, 7}})};
  const std::vector<std::int64_t> budgets = {1, 10, 100};
  const auto table = fixed_budget_quartiles(runs, budgets);
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table[0].runs, 2);  // at 1: runs 1 (9) and 4 (2)
  EXPECT_DOUBLE_EQ(table[0].cost->median, 5.5);
  EXPECT_EQ(table[1].runs, 4);
  EXPECT_DOUBLE_EQ(table[1].cost->q1, 1.75);
  EXPECT_DOUBLE_EQ(table[1].cost->median, 2.5);
  EXPECT_DOUBLE_EQ(table[1].cost->q3, 3.25);
  EXPECT_EQ(table[2].runs, 5);  // 0.5, 1, 2, 2, 7
  EXPECT_EQ(table[2].cost->q1, 1.0);
  EXPECT_EQ(table[2].cost->median, 2.0);
  EXPECT_EQ(table[2].cost->q3, 2.0);
  // Before any evaluation: no run has a value.
  const auto none = fixed_budget_quartiles(runs, std::vector<std::int64_t>{0});
  EXPECT_EQ(none[0].runs, 0);
  EXPECT_FALSE(none[0].cost);
  // The regret: the same quartiles, less the offset.
  const auto regret = fixed_budget_quartiles(runs, budgets, 0.5);
  EXPECT_DOUBLE_EQ(regret[1].cost->median, 2.0);
}

TEST(StudyFixedBudget, BestSoFarIsTheLastEntryAtOrBeforeTheBudget) {
  const StudyRun run = make_run("a", 1, 100, {{3, 9}, {10, 4}, {50, 0.5}});
  EXPECT_FALSE(best_cost_after(run, 2));
  EXPECT_EQ(best_cost_after(run, 3), 9.0);
  EXPECT_EQ(best_cost_after(run, 49), 4.0);
  EXPECT_EQ(best_cost_after(run, 50), 0.5);
  EXPECT_EQ(best_cost_after(run, 1000), 0.5);  // after the run stopped: its final best
}

TEST(StudyGrids, FixedBudgetsAreOneTwoFivePerDecadeThenTheBudget) {
  EXPECT_EQ(fixed_budget_grid(4000),
            (std::vector<std::int64_t>{10, 20, 50, 100, 200, 500, 1000, 2000, 4000}));
  EXPECT_EQ(fixed_budget_grid(1000), (std::vector<std::int64_t>{10, 20, 50, 100, 200, 500, 1000}));
  EXPECT_EQ(fixed_budget_grid(11), (std::vector<std::int64_t>{10, 11}));
  EXPECT_EQ(fixed_budget_grid(10), (std::vector<std::int64_t>{10}));
  EXPECT_EQ(fixed_budget_grid(5), (std::vector<std::int64_t>{5}));
  EXPECT_THROW(fixed_budget_grid(0), std::invalid_argument);
}

TEST(StudyGrids, EcdfEvaluationsAreR10NumbersRoundedDown) {
  EXPECT_EQ(ecdf_evaluation_grid(100),
            (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 25, 31, 40, 50, 63, 80, 100}));
  const auto big = ecdf_evaluation_grid(4000);
  EXPECT_EQ(big.back(), 4000);
  EXPECT_EQ(big[big.size() - 2], 3150);
  EXPECT_TRUE(std::is_sorted(big.begin(), big.end()));
  EXPECT_EQ(ecdf_evaluation_grid(1), (std::vector<std::int64_t>{1}));
}

TEST(StudyGrids, EcdfPrecisionsAre51FromATenThousandthToTen) {
  const auto p = ecdf_precisions();
  ASSERT_EQ(p.size(), 51u);
  EXPECT_EQ(p.front(), 1e-4);
  EXPECT_EQ(p[10], 1e-3);
  EXPECT_EQ(p[40], 1.0);
  EXPECT_EQ(p.back(), 10.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Log-spaced: within 1 % of 10^((i - 40) / 10).
    const double ideal = std::pow(10.0, (static_cast<double>(i) - 40.0) / 10.0);
    EXPECT_NEAR(p[i] / ideal, 1.0, 0.01) << i;
    if (i > 0) {
      EXPECT_GT(p[i], p[i - 1]);
    }
  }
}

TEST(StudyEcdf, ShareOfRunTargetPairsReached) {
  const std::vector<StudyRun> runs = {make_run("a", 1, 100, {{1, 9}, {10, 4}, {50, 1}}),
                                      make_run("a", 2, 100, {{1, 3}})};
  // Targets 5, 2: run 1 reaches them at 10 and 50, run 2 reaches 5 at 1 and never 2.
  const auto ecdf =
      runtime_ecdf(runs, std::vector<double>{5, 2}, std::vector<std::int64_t>{1, 9, 10, 50, 100});
  EXPECT_EQ(ecdf, (std::vector<double>{0.25, 0.25, 0.5, 0.75, 0.75}));
}

TEST(StudyWinRate, HandExampleAndTheIdentities) {
  // A's final costs 1 and 3, B's 2 and 3: (1,2) win, (1,3) win, (3,2) loss, (3,3) tie.
  const std::vector<StudyRun> a = {make_run("A", 1, 5, {{1, 1}}), make_run("A", 2, 5, {{1, 3}})};
  const std::vector<StudyRun> b = {make_run("B", 1, 5, {{1, 2}}), make_run("B", 2, 5, {{1, 3}}),
                                   make_run("B", 3, 5, {{1, 3}})};
  // Against three B runs: (1: 3 wins) + (3: 1 loss, 2 ties) = (6 + 2) / 12.
  EXPECT_EQ(win_rate(a, b), 8.0 / 12.0);
  EXPECT_EQ(win_rate(b, a), 4.0 / 12.0);
  EXPECT_EQ(win_rate(a, a), 0.5);
  EXPECT_EQ(win_rate(b, b), 0.5);
  std::vector<StudyRun> x;
  std::vector<StudyRun> y;
  for (std::uint64_t s = 1; s <= 15; ++s) x.push_back(random_run("x", s, 400));
  for (std::uint64_t s = 1; s <= 11; ++s) y.push_back(random_run("y", s, 400));
  EXPECT_DOUBLE_EQ(win_rate(x, y) + win_rate(y, x), 1.0);
  EXPECT_EQ(win_rate(x, x), 0.5);
}

std::vector<StudyRun> small_study() {
  std::vector<StudyRun> runs;
  for (std::uint64_t s = 1; s <= 6; ++s) runs.push_back(random_run("ea", s, 400));
  for (std::uint64_t s = 1; s <= 5; ++s) runs.push_back(random_run("crs2", s, 400));
  for (std::uint64_t s = 1; s <= 4; ++s) runs.push_back(random_run("isres", s, 300));
  return runs;
}

TEST(StudyStatisticsAll, ComputesEveryPieceInTheOrderOfFirstAppearance) {
  const auto runs = small_study();
  const StudyStatistics s = compute_study_statistics(runs);
  EXPECT_EQ(s.best_known, best_final_cost(runs));
  EXPECT_FALSE(s.best_known_given);
  EXPECT_EQ(s.budget, 400);
  ASSERT_EQ(s.optimizers.size(), 3u);
  EXPECT_EQ(s.optimizers[0].optimizer, "ea");
  EXPECT_EQ(s.optimizers[1].optimizer, "crs2");
  EXPECT_EQ(s.optimizers[2].runs, 4);
  EXPECT_EQ(s.fixed_budgets, fixed_budget_grid(400));
  for (const OptimizerStatistics& o : s.optimizers) {
    EXPECT_EQ(o.ert.size(), 4u);
    EXPECT_EQ(o.fixed_budget.size(), s.fixed_budgets.size());
    EXPECT_EQ(o.regret.size(), s.ecdf_evaluations.size());
    EXPECT_EQ(o.ecdf.size(), s.ecdf_evaluations.size());
    EXPECT_TRUE(std::is_sorted(o.ecdf.begin(), o.ecdf.end()));
  }
  // The ERT of each optimiser is its own runs' ert_table, with the seed of its name.
  const std::vector<StudyRun> crs2(runs.begin() + 6, runs.begin() + 11);
  const auto expected =
      ert_table(crs2, s.best_known, s.precisions, kBootstrapResamples, bootstrap_key(1, "crs2"));
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(s.optimizers[1].ert[k].ert, expected[k].ert);
    EXPECT_EQ(s.optimizers[1].ert[k].ci_low, expected[k].ci_low);
    EXPECT_EQ(s.optimizers[1].ert[k].ci_high, expected[k].ci_high);
  }
  // The rank-sum tests are against ea, not of ea itself.
  EXPECT_FALSE(s.optimizers[0].rank_sum);
  ASSERT_TRUE(s.optimizers[1].rank_sum);
  std::vector<double> crs2_costs;
  std::vector<double> ea_costs;
  for (const StudyRun& r : crs2) crs2_costs.push_back(r.best_cost);
  for (int i = 0; i < 6; ++i) ea_costs.push_back(runs[i].best_cost);
  EXPECT_EQ(s.optimizers[1].rank_sum->p_value, rank_sum_test(crs2_costs, ea_costs).p_value);
  EXPECT_EQ(s.optimizers[1].reference_runs, 6);
  // The win-rate matrix.
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(s.win_rate[a][a], 0.5);
    for (std::size_t b = 0; b < 3; ++b) EXPECT_DOUBLE_EQ(s.win_rate[a][b] + s.win_rate[b][a], 1.0);
  }
}

TEST(StudyStatisticsAll, IndependentOfTheRunOrderAndOfTheOtherOptimisers) {
  const auto runs = small_study();
  const StudyStatistics s = compute_study_statistics(runs);
  std::vector<StudyRun> reversed(runs.rbegin(), runs.rend());
  const StudyStatistics r = compute_study_statistics(reversed);
  ASSERT_EQ(r.optimizers[0].optimizer, "isres");
  ASSERT_EQ(r.optimizers[2].optimizer, "ea");
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(r.optimizers[2].ert[k].ert, s.optimizers[0].ert[k].ert);
    EXPECT_EQ(r.optimizers[2].ert[k].ci_low, s.optimizers[0].ert[k].ci_low);
    EXPECT_EQ(r.optimizers[2].ert[k].ci_high, s.optimizers[0].ert[k].ci_high);
  }
  EXPECT_EQ(r.win_rate[2][0], s.win_rate[0][2]);
  // ea alone, with the same best_known: the same ea intervals.
  StudyOptions given;
  given.best_known = s.best_known;
  const StudyStatistics alone =
      compute_study_statistics(std::vector<StudyRun>(runs.begin(), runs.begin() + 6), given);
  EXPECT_TRUE(alone.best_known_given);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(alone.optimizers[0].ert[k].ci_low, s.optimizers[0].ert[k].ci_low);
    EXPECT_EQ(alone.optimizers[0].ert[k].ci_high, s.optimizers[0].ert[k].ci_high);
  }
}

TEST(StudyStatisticsAll, WithoutTheReferenceThereIsNoRankSumTest) {
  StudyOptions options;
  options.reference = "missing";
  const StudyStatistics s = compute_study_statistics(small_study(), options);
  for (const OptimizerStatistics& o : s.optimizers) EXPECT_FALSE(o.rank_sum);
}

TEST(StudyStatisticsAll, AGivenBestKnownSetsTheTargets) {
  StudyOptions options;
  options.best_known = 2.0;
  const auto runs = small_study();
  const StudyStatistics s = compute_study_statistics(runs, options);
  EXPECT_EQ(s.best_known, 2.0);
  EXPECT_DOUBLE_EQ(s.optimizers[0].ert[0].target, 2.2);
  // The regret is the cost less the given best_known.
  const std::vector<StudyRun> ea(runs.begin(), runs.begin() + 6);
  const auto cost = fixed_budget_quartiles(ea, std::vector<std::int64_t>{400});
  EXPECT_DOUBLE_EQ(s.optimizers[0].regret.back().cost->median, cost[0].cost->median - 2.0);
}

// Real runs: the EA on a shifted sphere (costs >= 1), five seeds. The StudyRuns are filled from
// the RunResults with the two lines of study_statistics.hpp, and the ERT is recomputed from every
// cost the problem evaluated, in order: a study's ERT equals what its own runs give.
TEST(StudyFromRunResults, ErtEqualsTheEvaluatedCostSequences) {
  std::vector<StudyRun> runs;
  std::vector<std::vector<double>> evaluated;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    testing_support::RecordingProblem problem(paper_bounds(), 600, [](const ParameterVector& x) {
      return 1.0 + testing_support::shifted_sphere(x);
    });
    RunOptions options;
    options.budget = 600;
    options.seed = seed;
    const RunResult r = make_optimizer("ea")->run(problem, options);
    StudyRun run{r.optimizer, seed, r.evaluations, options.budget, r.best_cost, r.best_point, {}};
    for (const HistoryEntry& h : r.history) run.history.push_back({h.evaluation, h.best_cost});
    runs.push_back(run);
    evaluated.push_back(problem.costs);
  }
  const StudyStatistics s = compute_study_statistics(runs);
  ASSERT_EQ(s.optimizers.size(), 1u);
  for (std::size_t k = 0; k < s.precisions.size(); ++k) {
    const double target = s.optimizers[0].ert[k].target;
    std::int64_t sum = 0;
    int successes = 0;
    for (const std::vector<double>& costs : evaluated) {
      ASSERT_EQ(costs.size(), 600u);
      double best = std::numeric_limits<double>::infinity();
      std::int64_t runtime = 0;
      for (std::size_t i = 0; i < costs.size() && runtime == 0; ++i) {
        best = std::min(best, costs[i]);
        if (best <= target) runtime = static_cast<std::int64_t>(i) + 1;
      }
      sum += runtime > 0 ? runtime : 600;
      successes += runtime > 0 ? 1 : 0;
    }
    EXPECT_EQ(s.optimizers[0].ert[k].successes, successes) << s.precisions[k];
    ASSERT_GT(successes, 0) << s.precisions[k];  // the best run reaches every precision
    EXPECT_EQ(*s.optimizers[0].ert[k].ert, static_cast<double>(sum) / successes) << s.precisions[k];
  }
  // The final fixed budget is the final costs' median.
  std::vector<double> finals;
  for (const StudyRun& run : runs) finals.push_back(run.best_cost);
  EXPECT_EQ(s.optimizers[0].fixed_budget.back().cost->median, quartiles(finals).median);
}

std::string error_of(const std::vector<StudyRun>& runs) {
  try {
    validate_study_runs(runs, "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyRuns, BadRunsAreRefusedNamingTheRunAndTheRule) {
  const StudyRun good = make_run("ea", 3, 10, {{1, 5}, {4, 2}});
  EXPECT_EQ(error_of({good}), "");
  EXPECT_EQ(error_of({}), "s.json: no runs");
  auto with = [&](auto change) {
    StudyRun r = good;
    change(r);
    return error_of({good, r});
  };
  EXPECT_EQ(with([](StudyRun& r) { r.seed = 3; }),
            "s.json: runs[1] (ea, seed 3): repeats an earlier run (each optimiser's seeds must differ)");
  EXPECT_EQ(with([](StudyRun& r) { r.seed = 4, r.evaluations = 11; }),
            "s.json: runs[1] (ea, seed 4): evaluations = 11: must lie in [1, the budget 10]");
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.optimizer = ""; }),
              HasSubstr("optimizer: must not be empty"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.optimizer = "a\nb"; }), HasSubstr("control characters"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.budget = 0; }), HasSubstr("budget = 0: must be >= 1"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.history.clear(); }),
              HasSubstr("history: must not be empty"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.history[1].evaluation = 1; }),
              HasSubstr("history entry 1: evaluation = 1: must be after the previous entry's 1"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.history[1].best_cost = 6; }),
              HasSubstr("history entry 1: best_cost = 6: must not exceed the previous entry's 5"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.history[1].evaluation = 12; }),
              HasSubstr("history entry 1: evaluation = 12: must lie in [1, evaluations 10]"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.history[0].best_cost = std::nan(""); }),
              HasSubstr("history entry 0: best_cost = nan: must be finite"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.best_cost = 1; }),
              HasSubstr("best_cost = 1: must be the last history entry's 2"));
  EXPECT_THAT(with([](StudyRun& r) { r.seed = 4, r.best_point[3] = INFINITY; }),
              HasSubstr("best_point.a: must be finite"));
  // The last entry of a RunResult repeats the best cost at the last evaluation: allowed.
  EXPECT_EQ(with([](StudyRun& r) { r.seed = 4, r.history.push_back({10, 2}); }), "");
}

TEST(StudyOptionsCheck, BadOptionsAreRefused) {
  StudyOptions o;
  o.best_known = std::nan("");
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.precisions = {};
  EXPECT_THROW(o.validate(), InputError);
  o.precisions = {0.1, 0.0};
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.bootstrap_resamples = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.reference = "";
  EXPECT_THROW(o.validate(), InputError);
  EXPECT_NO_THROW(StudyOptions{}.validate());
}

}  // namespace
}  // namespace fopid
