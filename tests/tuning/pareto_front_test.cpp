// The Pareto archive against a brute-force filter, the knee on fronts worked by hand, and the
// whole multi-objective path (nsga2 through an ArchivingProblem) on Schaffer's analytic problem.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "fopid/tuning/archiving_problem.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/pareto_front.hpp"

namespace fopid {
namespace {

struct Evaluated {
  ParameterVector point{};
  std::vector<double> objectives;
  bool admissible = true;
  std::int64_t evaluation = 0;
};

// The non-dominated set of the admissible candidates by brute force: every pair compared, the
// first of equal objective vectors kept, sorted as the archive sorts.
std::vector<Evaluated> brute_force_front(const std::vector<Evaluated>& log) {
  std::vector<Evaluated> front;
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (!log[i].admissible) continue;
    bool keep = true;
    for (std::size_t j = 0; j < log.size() && keep; ++j) {
      if (!log[j].admissible || j == i) continue;
      if (dominates(log[j].objectives, log[i].objectives)) keep = false;
      if (j < i && log[j].objectives == log[i].objectives) keep = false;
    }
    if (keep) front.push_back(log[i]);
  }
  std::sort(front.begin(), front.end(),
            [](const Evaluated& a, const Evaluated& b) { return a.objectives < b.objectives; });
  return front;
}

void expect_archive_is(const ParetoArchive& archive, const std::vector<Evaluated>& expected) {
  ASSERT_EQ(archive.points().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(archive.points()[i].objectives, expected[i].objectives) << i;
    EXPECT_EQ(archive.points()[i].point, expected[i].point) << i;
    EXPECT_EQ(archive.points()[i].evaluation, expected[i].evaluation) << i;
  }
}

TEST(Dominance, AllNoWorseAndOneBetter) {
  EXPECT_TRUE(dominates(std::vector<double>{1, 2}, std::vector<double>{1, 3}));
  EXPECT_TRUE(dominates(std::vector<double>{0, 2}, std::vector<double>{1, 3}));
  EXPECT_FALSE(dominates(std::vector<double>{1, 2}, std::vector<double>{1, 2}));  // equal
  EXPECT_FALSE(dominates(std::vector<double>{0, 4}, std::vector<double>{1, 3}));  // a trade-off
  EXPECT_FALSE(dominates(std::vector<double>{2, 3}, std::vector<double>{1, 3}));
  EXPECT_THROW(dominates(std::vector<double>{1}, std::vector<double>{1, 2}), std::logic_error);
}

TEST(ParetoArchive, EqualsTheBruteForceFrontOfAnyStream) {
  std::mt19937_64 engine(7);
  for (int trial = 0; trial < 20; ++trial) {
    // Coarse values (a grid of 12 × 12, or 3 objectives) make ties and repeats common.
    const std::size_t m = trial % 4 == 3 ? 3 : 2;
    std::uniform_int_distribution<int> level(0, 11);
    std::vector<Evaluated> log;
    ParetoArchive archive(m);
    for (int i = 0; i < 400; ++i) {
      Evaluated e;
      e.point = {static_cast<double>(i), 0, 0, 0, 0};
      for (std::size_t k = 0; k < m; ++k) e.objectives.push_back(level(engine) + (trial % 2 == 0 ? 0.0 : 0.5 * static_cast<double>(k)));
      e.evaluation = i + 1;
      log.push_back(e);
      archive.add({e.point, e.objectives, e.evaluation});
    }
    expect_archive_is(archive, brute_force_front(log));
    // Non-dominated and in order.
    const auto& points = archive.points();
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (std::size_t j = 0; j < points.size(); ++j) {
        EXPECT_FALSE(dominates(points[i].objectives, points[j].objectives));
      }
      if (i > 0) {
        EXPECT_LT(points[i - 1].objectives, points[i].objectives);
      }
    }
  }
}

TEST(ParetoArchive, KeepsTheFirstOfEqualPointsAndRefusesBadOnes) {
  ParetoArchive archive(2);
  EXPECT_TRUE(archive.add({{1, 0, 0, 0, 0}, {1, 1}, 1}));
  EXPECT_FALSE(archive.add({{2, 0, 0, 0, 0}, {1, 1}, 2}));  // the same objectives: the first stays
  EXPECT_FALSE(archive.add({{3, 0, 0, 0, 0}, {1, 2}, 3}));  // dominated
  EXPECT_TRUE(archive.add({{4, 0, 0, 0, 0}, {0, 3}, 4}));   // a trade-off
  EXPECT_TRUE(archive.add({{5, 0, 0, 0, 0}, {0, 0.5}, 5}));  // dominates both
  ASSERT_EQ(archive.points().size(), 1u);
  EXPECT_EQ(archive.points()[0].evaluation, 5);
  EXPECT_THROW(archive.add({{}, {1}, 6}), std::logic_error);
  EXPECT_THROW(archive.add({{}, {1, NAN}, 6}), std::logic_error);
  archive.clear();
  EXPECT_TRUE(archive.points().empty());
}

std::vector<ParetoPoint> front_of(const std::vector<std::vector<double>>& objectives) {
  std::vector<ParetoPoint> front;
  for (const auto& f : objectives) front.push_back({{}, f, 0});
  return front;
}

TEST(Knee, TheFarthestPointFromTheLineThroughTheEndsInNormalisedObjectives) {
  // Normalised as they are: 1 − u − v = 0, 0.5, 0.4, 0.
  const Knee knee = knee_of(front_of({{0, 1}, {0.2, 0.3}, {0.5, 0.1}, {1, 0}}));
  EXPECT_EQ(knee.index, 1u);
  EXPECT_DOUBLE_EQ(knee.distance, 0.5 / std::sqrt(2.0));
  // The same front in other units: the same knee (each objective is normalised on its own).
  const Knee scaled = knee_of(front_of({{100, 0.02}, {120, 0.006}, {150, 0.002}, {200, 0}}));
  EXPECT_EQ(scaled.index, 1u);
  EXPECT_NEAR(scaled.distance, 0.5 / std::sqrt(2.0), 1e-12);
  // A concave front bulges away from the ideal point: no interior point beats the ends.
  const Knee concave = knee_of(front_of({{0, 1}, {0.6, 0.8}, {0.9, 0.3}, {1, 0}}));
  EXPECT_EQ(concave.index, 0u);
  EXPECT_EQ(concave.distance, 0.0);
  // Equal distances: the first.
  EXPECT_EQ(knee_of(front_of({{0, 1}, {0.25, 0.25}, {0.5, 0}, {1, -0.25}})).index, 1u);
  EXPECT_EQ(knee_of(front_of({{0, 1}, {1, 0}})).index, 0u);
  EXPECT_EQ(knee_of(front_of({{3, 4}})).index, 0u);
  EXPECT_THROW(knee_of(std::vector<ParetoPoint>{}), std::logic_error);
}

// Schaffer's problem N.1: f1 = x², f2 = (x − 2)², x = Kp / 5 − 1 over the paper's box (x in
// [−1, 3]; the other four parameters play no part). Its Pareto set is x in [0, 2], its front
// f2 = (√f1 − 2)², f1 in [0, 4]; normalised (u = f1/4, v = f2/4) that is 1 − u − v = 2√u − 2u,
// largest at u = 1/4: the knee is x = 1, (1, 1), at distance (1 − 1/2)/√2.
// A point with Kd above 9 is "inadmissible", as a diverged closed loop is, and charged as the
// tracking-effort problem charges one: the largest double on the second objective.
class SchafferProblem final : public ArchivingProblem {
 public:
  explicit SchafferProblem(std::int64_t budget) : ArchivingProblem(paper_bounds(), budget, 2) {}
  std::vector<Evaluated> log;

  static double x_of(const ParameterVector& p) { return p[0] / 5.0 - 1.0; }

 protected:
  void evaluate_objectives(std::span<const ParameterVector> points, std::span<double> objectives,
                           std::span<char> admissible) override {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double x = x_of(points[i]);
      const bool ok = points[i][2] <= 9.0;
      objectives[2 * i] = x * x;
      objectives[2 * i + 1] = ok ? (x - 2) * (x - 2) : std::numeric_limits<double>::max();
      admissible[i] = ok ? 1 : 0;
      log.push_back({points[i], {objectives[2 * i], objectives[2 * i + 1]}, ok,
                     evaluations() + static_cast<std::int64_t>(i) + 1});
    }
  }
};

TEST(Nsga2Archive, SchaffersFrontReachedAndTheArchiveIsTheNonDominatedSetOfEveryEvaluation) {
  SchafferProblem problem(2000);
  RunOptions options;
  options.budget = 2000;
  options.seed = 3;
  const RunResult result = make_optimizer("nsga2")->run(problem, options);
  EXPECT_EQ(result.evaluations, 2000);
  ASSERT_EQ(problem.log.size(), 2000u);
  std::int64_t inadmissible = 0;
  for (const Evaluated& e : problem.log) inadmissible += e.admissible ? 0 : 1;
  EXPECT_GT(inadmissible, 0);
  EXPECT_EQ(problem.inadmissible(), inadmissible);
  // Exactly the brute-force front of the whole log (not only of the last population).
  expect_archive_is(problem.archive(), brute_force_front(problem.log));

  const std::vector<ParetoPoint>& front = problem.archive().points();
  ASSERT_GE(front.size(), 50u);
  double widest_gap = 0.0;
  for (std::size_t i = 0; i < front.size(); ++i) {
    const double x = SchafferProblem::x_of(front[i].point);
    EXPECT_GE(x, -1e-3) << i;  // on the Pareto set [0, 2], to within what 2000 evaluations find
    EXPECT_LE(x, 2 + 1e-3) << i;
    EXPECT_LE(front[i].point[2], 9.0) << "an inadmissible point on the front";
    EXPECT_NEAR(front[i].objectives[1], (std::sqrt(front[i].objectives[0]) - 2) * (std::sqrt(front[i].objectives[0]) - 2),
                1e-9);
    if (i > 0) widest_gap = std::max(widest_gap, front[i].objectives[0] - front[i - 1].objectives[0]);
  }
  // The whole front, end to end, without a hole.
  EXPECT_LT(front.front().objectives[0], 1e-3);
  EXPECT_GT(front.back().objectives[0], 4 - 1e-2);
  EXPECT_LT(widest_gap, 0.25);
  const Knee knee = knee_of(front);
  EXPECT_NEAR(front[knee.index].objectives[0], 1.0, 0.1);
  EXPECT_NEAR(knee.distance, 0.5 / std::sqrt(2.0), 0.01);
  // The problem's best is the first objective's, as for every optimiser.
  EXPECT_EQ(result.best_cost, problem.best_cost());
  // A new run forgets the archive.
  problem.reset(10);
  EXPECT_TRUE(problem.archive().points().empty());
  EXPECT_EQ(problem.inadmissible(), 0);
}

TEST(Nsga2Archive, TheSameSeedGivesTheSameArchive) {
  RunOptions options;
  options.budget = 400;
  options.seed = 11;
  SchafferProblem a(400), b(400);
  make_optimizer("nsga2")->run(a, options);
  make_optimizer("nsga2")->run(b, options);
  ASSERT_EQ(a.archive().points().size(), b.archive().points().size());
  for (std::size_t i = 0; i < a.archive().points().size(); ++i) {
    EXPECT_EQ(a.archive().points()[i].point, b.archive().points()[i].point);
  }
}

}  // namespace
}  // namespace fopid
