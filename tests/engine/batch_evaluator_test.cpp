// The evaluator seam: work items of TuningProblem's batch, their transport as numbers (what
// travels between MPI ranks) and the order evaluators hand them out in.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

#include "engine/draw_batch.hpp"
#include "engine/simulation_batch.hpp"
#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "fopid/tuning/validation.hpp"
#include "support/loopback_evaluator.hpp"

namespace fopid {
namespace {

using testing_support::LoopbackEvaluator;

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

RobustSettings default_robust(std::int64_t samples) {
  RobustSettings settings;
  settings.uncertainty = resolve_uncertainty("default");
  settings.samples = samples;
  settings.risk = parse_risk("cvar:0.9", "risk");
  return settings;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// A robust batch run elsewhere: the other process has only the scenarios and the uncertainty
// set (what an MPI worker builds from the command line) and makes the draws again from the keys
// in the description; every cost, the risk over the draws and the validation are the threads'
// own bit for bit.
TEST(BatchEvaluator, DrawsRunElsewhereGiveTheCostsOfTheThreadsBitForBit) {
  const auto scenarios = resolve_scenarios("all");
  const RobustSettings settings = default_robust(6);
  const std::uint64_t seed = 0xfedcba9876543210u;  // both 32-bit halves matter
  const TuningProblem worker(scenarios, {}, 1, settings.uncertainty);
  LoopbackEvaluator loopback(worker);
  TuningProblem via_loopback(scenarios, {}, paper_bounds(), 100, 1, settings, seed, &loopback);
  TuningProblem on_threads(scenarios, {}, paper_bounds(), 100, 3, settings, seed);
  EXPECT_EQ(via_loopback.ranks(), 2);

  std::vector<ParameterVector> points;
  for (const Gains& g : candidates(7)) points.push_back(paper_bounds().clamp(g.to_vector()));
  std::vector<double> a(points.size()), b(points.size());
  via_loopback.evaluate(points, a);
  on_threads.evaluate(points, b);
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(bits(a[i]), bits(b[i])) << i;
  // 7 candidates × 6 draws = 42 runs: groups of 8 (6 of them), on each of the 5 scenarios.
  EXPECT_EQ(loopback.items(), 30u);

  const std::vector<LabelledGains> sets = {{"paper", paper_optimal_gains()}, {"diverging", candidates(4)[3]}};
  const auto far = validate_gain_sets(via_loopback, seed, 150, sets);  // two chunks: 128 + 22
  const auto near = validate_gain_sets(on_threads, seed, 150, sets);
  for (std::size_t g = 0; g < sets.size(); ++g) {
    ASSERT_EQ(far[g].costs.size(), 150u);
    for (std::size_t d = 0; d < 150; ++d) {
      EXPECT_EQ(bits(far[g].costs[d]), bits(near[g].costs[d])) << g << ", draw " << d;
      EXPECT_EQ(far[g].diverged[d], near[g].diverged[d]) << g << ", draw " << d;
    }
  }
  EXPECT_GT(std::count(near[1].diverged.begin(), near[1].diverged.end(), 1), 0) << "a diverging run is covered";
}

TEST(DrawBatch, ADescriptionNamesTheDrawsAndCandidatesExactly) {
  const auto scenarios = resolve_scenarios("circle,line");
  std::vector<CompiledScenario> compiled(scenarios.begin(), scenarios.end());
  const UncertaintySet set = resolve_uncertainty("default");
  const std::uint64_t seed = UINT64_MAX;
  const DrawSet draws(compiled, set, seed, DrawStream::validation, 1000, 3);
  const std::vector<Gains> gains = candidates(3);
  const DrawBatch batch(compiled, {}, gains, draws);
  EXPECT_EQ(batch.item_count(), 2u * 2u) << "9 runs: groups of 8 and 1, on 2 scenarios";
  const DrawBatchKey key = DrawBatch::key_from_description(batch.description());
  EXPECT_EQ(key.seed, seed);
  EXPECT_EQ(key.stream, DrawStream::validation);
  EXPECT_EQ(key.first, 1000u);
  EXPECT_EQ(key.count, 3u);
  EXPECT_EQ(key.gains, gains);

  const std::vector<double> good = batch.description();
  const auto refused = [&](std::size_t at, double value) {
    std::vector<double> numbers = good;
    numbers[at] = value;
    EXPECT_THROW((void)DrawBatch::key_from_description(numbers), std::invalid_argument) << at << " = " << value;
  };
  refused(0, 1.0);           // the nominal kind
  refused(1, 4294967296.0);  // a seed half beyond 32 bits
  refused(2, 0.5);           // not whole
  refused(3, 3.0);           // no stream
  refused(5, 0.0);           // no draws
  refused(4, -1.0);
  std::vector<double> short_candidate = good;
  short_candidate.pop_back();
  EXPECT_THROW((void)DrawBatch::key_from_description(short_candidate), std::invalid_argument);
  // A process without an uncertainty set cannot make the draws.
  const TuningProblem nominal(scenarios, {}, Bounds{}, 0, 1);
  EXPECT_THROW((void)nominal.rebuild(good), std::invalid_argument);
  const TuningProblem with_set(scenarios, {}, 1, set);
  EXPECT_EQ(with_set.rebuild(good)->item_count(), batch.item_count());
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
  std::vector<double> seven(8, 1.0);  // the kind (nominal), then 7 numbers
  EXPECT_THROW((void)problem.rebuild(seven), std::invalid_argument);
  std::vector<double> two_candidates(11, 0.5);
  two_candidates[0] = 1.0;  // nominal
  EXPECT_EQ(problem.rebuild(two_candidates)->item_count(), 1u) << "one group of 2 on one scenario";
  EXPECT_THROW((void)problem.rebuild({}), std::invalid_argument) << "no kind";
  two_candidates[0] = 7.0;
  EXPECT_THROW((void)problem.rebuild(two_candidates), std::invalid_argument) << "an unknown kind";
}

}  // namespace
}  // namespace fopid
