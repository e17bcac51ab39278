// The evaluator seam: work items of TuningProblem's batch, their transport as numbers (what
// travels between MPI ranks) and the order evaluators hand them out in.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

#include "fopid/tuning/batch_evaluator.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "tuning/simulation_batch.hpp"

namespace fopid {
namespace {

std::vector<Gains> candidates(std::size_t count) {
  // Stable and diverging gains mixed, so that some lanes stop early.
  std::vector<Gains> gains;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = static_cast<double>(i);
    gains.push_back(i % 4 == 3 ? Gains{200.0 + x, 150.0, 0.0, 1.9, 0.0}
                               : Gains{2.0 + 0.7 * x, 0.05 * x, 1.0 + 0.3 * x, 0.6 + 0.01 * x, 0.2});
  }
  return gains;
}

// Every number of a result, by bits: the transport must not round anything.
std::vector<std::uint64_t> bits(const SimResult& r) {
  std::vector<double> numbers(kMetricNumbers);
  write_metrics(r, numbers);
  std::vector<std::uint64_t> out;
  for (double v : numbers) out.push_back(std::bit_cast<std::uint64_t>(v));
  return out;
}

TEST(SimulationBatch, MetricsTravelAsNumbersBitForBit) {
  const auto scenarios = resolve_scenarios("all");
  const CompiledScenario compiled(scenarios[4]);  // line_disturbed
  for (const Gains& g : candidates(4)) {
    const SimResult r = simulate(compiled, g, {});
    std::vector<double> numbers(kMetricNumbers);
    write_metrics(r, numbers);
    const SimResult back = read_metrics(numbers);
    EXPECT_EQ(bits(back), bits(r));
    EXPECT_EQ(back.metrics.diverged, r.metrics.diverged);
    EXPECT_EQ(back.metrics.diverged_at_sample, r.metrics.diverged_at_sample);
    EXPECT_EQ(back.cost, r.cost);
    EXPECT_EQ(metrics_to_json(back.metrics, back.cost).dump(), metrics_to_json(r.metrics, r.cost).dump())
        << "every metric a file records";
  }
  EXPECT_TRUE(simulate(compiled, candidates(4)[3], {}).metrics.diverged) << "a diverging case is covered";
}

// What an MPI worker does, within one process: rebuild the batch from its description, run an
// item there, send its numbers back. The costs equal the threads' own, bit for bit.
class LoopbackEvaluator final : public BatchEvaluator {
 public:
  explicit LoopbackEvaluator(const WorkSource& remote) : remote_(remote) {}
  void run(WorkBatch& batch) override {
    const std::unique_ptr<WorkBatch> there = remote_.rebuild(batch.description());
    ASSERT_EQ(there->item_count(), batch.item_count());
    std::vector<std::size_t> order = longest_first(batch);
    std::reverse(order.begin(), order.end());  // any order gives the same results
    for (std::size_t item : order) {
      there->run(item);
      std::vector<double> numbers(there->result_size(item));
      there->write_result(item, numbers);
      batch.read_result(item, numbers);
      ++items_;
    }
  }
  int threads() const override { return 1; }
  int ranks() const override { return 2; }
  std::size_t items() const { return items_; }

 private:
  const WorkSource& remote_;
  std::size_t items_ = 0;
};

TEST(BatchEvaluator, ItemsRunElsewhereGiveTheCostsOfTheThreadsBitForBit) {
  const auto scenarios = resolve_scenarios("all");
  const TuningProblem worker(scenarios, {}, Bounds{}, 0, 1);  // what another rank builds
  LoopbackEvaluator loopback(worker);
  TuningProblem via_loopback(scenarios, {}, paper_bounds(), 100, 1, &loopback);
  TuningProblem on_threads(scenarios, {}, paper_bounds(), 100, 3);
  EXPECT_EQ(via_loopback.ranks(), 2);
  EXPECT_EQ(on_threads.ranks(), 1);

  std::vector<ParameterVector> points;
  for (const Gains& g : candidates(19)) points.push_back(paper_bounds().clamp(g.to_vector()));
  std::vector<double> a(points.size()), b(points.size());
  via_loopback.evaluate(points, a);
  on_threads.evaluate(points, b);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << i;
  }
  // 19 candidates: groups of 8, 8 and 3, on each of the 5 scenarios.
  EXPECT_EQ(loopback.items(), 15u);
  EXPECT_EQ(via_loopback.best_point(), on_threads.best_point());
}

TEST(BatchEvaluator, ResultsDoNotDependOnTheThreadCount) {
  const auto scenarios = resolve_scenarios("circle,line_disturbed");
  const std::vector<Gains> gains = candidates(11);
  const TuningProblem one(scenarios, {}, Bounds{}, 0, 1);
  const TuningProblem four(scenarios, {}, Bounds{}, 0, 4);
  const auto a = one.simulate_batch_all(gains);
  const auto b = four.simulate_batch_all(gains);
  ASSERT_EQ(a.size(), gains.size() * scenarios.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(bits(a[i]), bits(b[i])) << i;
    // results[s · candidates + c] is simulate(scenario s, candidate c).
    const SimResult alone = simulate(CompiledScenario(scenarios[i / gains.size()]), gains[i % gains.size()], {});
    EXPECT_EQ(bits(a[i]), bits(alone)) << i;
  }
}

// A batch whose items cost what a table says.
class TableBatch final : public WorkBatch {
 public:
  explicit TableBatch(std::vector<double> costs) : costs_(std::move(costs)), runs_(costs_.size(), 0) {}
  std::size_t item_count() const override { return costs_.size(); }
  double estimated_cost(std::size_t item) const override { return costs_[item]; }
  void run(std::size_t item) override {
    if (costs_[item] < 0) throw std::runtime_error("item " + std::to_string(item) + " failed");
    ++runs_[item];
  }
  std::size_t result_size(std::size_t) const override { return 0; }
  void write_result(std::size_t, std::span<double>) const override {}
  void read_result(std::size_t, std::span<const double>) override {}
  std::vector<double> description() const override { return costs_; }

  std::vector<double> costs_;  // before runs_, which is sized from it
  std::vector<int> runs_;      // how often each item ran
};

TEST(BatchEvaluator, HandsOutTheLongestItemsFirstTiesInIndexOrder) {
  const TableBatch batch({3, 9, 1, 9, 5, 3});
  EXPECT_EQ(longest_first(batch), (std::vector<std::size_t>{1, 3, 4, 0, 5, 2}));
}

TEST(ThreadEvaluator, RunsEveryItemOnceAndRethrowsAFailureAfterTheRest) {
  TableBatch batch(std::vector<double>(50, 1.0));
  ThreadEvaluator(3).run(batch);
  EXPECT_EQ(batch.runs_, std::vector<int>(50, 1));
  TableBatch failing({1, 2, -1, 4, 5, 6, 7});
  EXPECT_THROW(ThreadEvaluator(2).run(failing), std::runtime_error);
  EXPECT_EQ(std::count(failing.runs_.begin(), failing.runs_.end(), 1), 6) << "the others ran";
}

TEST(TuningProblem, RebuildRefusesADescriptionThatIsNoWholeNumberOfCandidates) {
  const TuningProblem problem(resolve_scenarios("circle"), {}, Bounds{}, 0, 1);
  const std::vector<double> seven(7, 1.0);
  EXPECT_THROW((void)problem.rebuild(seven), std::invalid_argument);
  const std::vector<double> two_candidates(10, 0.5);
  EXPECT_EQ(problem.rebuild(two_candidates)->item_count(), 1u) << "one group of 2 on one scenario";
}

}  // namespace
}  // namespace fopid
