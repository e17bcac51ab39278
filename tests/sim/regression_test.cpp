// Pins the costs of fixed gains on every scenario to 1e-12 relative: a faster evaluation that
// computes something else cannot land. Printed with %.17g.
//
// History of the numbers. First pinned from the straightforward scalar simulator (before any
// speed work); the lock-step simulator matched them to 1e-12. Re-derived when the plant became
// classic RK4 (cos and sin of every stage's own heading instead of cos θ and sin θ carried as
// RK4 states, docs/model.md §3): that is a different fourth-order method, whose truncation error
// differs most where the heading turns fast, so converged runs moved by up to 5.2e-7 relative
// (our optimum on s_shape), diverged ones by up to 3.8e-6, the τmax, gl_short and Oustaloup
// rows by up to 8e-9. The new values agree with a plain classic RK4 written with std::sin and
// std::cos (tests/support/classic_rk4.hpp) to 1e-12 (tests/sim/simulate_test.cpp). Then
// re-printed after two rounding-level changes, which moved them by up to 1e-13 relative: the
// plant's sin and cos rotated from one sample start to the next, and every long sum of the
// controller in one order (eight partial sums, src/control/summation.hpp, so that a lone
// candidate vectorises along its history).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {
namespace {

struct Pinned {
  Gains gains;
  std::array<double, 5> costs;  // circle, s_shape, lemniscate, line, line_disturbed
};

const Pinned kDefaultSettings[] = {
    {{5.7632, 0.005596, 3.296, 0.893, 0.394},  // the paper's optimum
     {7.8980179029725992, 6.1185157480334382, 3.6161415928011005, 2.9843102544466866, 10.731228033796095}},
    {{1, 1, 1, 0.7, 0.1},  // the paper's initial values: every scenario diverges
     {1242.0164727651459, 2437.8154486095714, 871.46591043559681, 1029.5593134006144, 1189.8617680503039}},
    {{20, 5, 9.5068304510184056, 3.0943804479733745e-14, 0.67235029850521533},  // our optimum
     {3.4146548962495391, 1.7171705522335645, 3.3596428063519879, 1.3920044818736121, 2.4411955643838965}},
    {{1.8408417196936167, 0.59892012866589139, 9.9954797440901526, 0.3358506451081264, 0.28606808092064229},
     {4.9376947461631477, 3.1421121589368184, 2.1767030162748719, 2.5199722846848855, 6.6838159687604639}},
    {{10, 0.5, 5, 0.5, 0.5},
     {5.6985189840672286, 4.6671468434348311, 4.2330455348207909, 2.6159475161206682, 5.2324536175002159}},
    {{3, 2, 1, 1, 1},  // the integer PID; some scenarios diverge, some do not
     {830.22500374811113, 862.15294509497267, 655.09934337345464, 15.647749560985169, 88.651415624349511}},
};

void expect_pinned(double actual, double pinned, const std::string& what) {
  EXPECT_NEAR(actual, pinned, 1e-12 * pinned) << what;
}

TEST(Regression, DefaultSettingsCostsArePinned) {
  for (const Pinned& p : kDefaultSettings) {
    for (std::size_t i = 0; i < 5; ++i) {
      const std::string& id = paper_scenario_ids()[i];
      expect_pinned(simulate(CompiledScenario(builtin_scenario(id)), p.gains, {}).cost, p.costs[i],
                    id + " " + to_string(p.gains));
    }
  }
}

TEST(Regression, BatchEvaluationGivesThePinnedCosts) {
  // The tuner's path (batches, threads) must compute the same as the single runs.
  std::vector<ParameterVector> points;
  for (const Pinned& p : kDefaultSettings) points.push_back(p.gains.to_vector());
  for (int threads : {1, 2}) {
    for (std::size_t i = 0; i < 5; ++i) {
      TuningProblem problem({builtin_scenario(paper_scenario_ids()[i])}, {}, paper_bounds(), 100, threads);
      std::vector<double> costs(points.size());
      problem.evaluate(points, costs);
      for (std::size_t j = 0; j < points.size(); ++j) {
        expect_pinned(costs[j], kDefaultSettings[j].costs[i], paper_scenario_ids()[i]);
      }
    }
  }
}

TEST(Regression, TorqueLimitAndFastOperatorsArePinned) {
  const Gains tau_optimum{1.8408417196936167, 0.59892012866589139, 9.9954797440901526, 0.3358506451081264,
                          0.28606808092064229};
  const std::array<double, 5> limited = {6.9978042871767183, 5.2927978518932175, 2.1767030162748719,
                                         2.3788673855643183, 5.4481166239660013};
  const std::array<double, 5> gl_short = {7.8842435365494321, 6.1189126607971467, 3.6214066268677456,
                                          2.9813002964990201, 10.732077178226746};
  const std::array<double, 5> oustaloup = {10.488359899308215, 5.9853096514810318, 3.9019158618547065,
                                           4.786382427852204, 13.092523839258781};
  for (std::size_t i = 0; i < 5; ++i) {
    const std::string& id = paper_scenario_ids()[i];
    Scenario s = builtin_scenario(id);
    s.robot.tau_max_N_m = 0.5;
    expect_pinned(simulate(CompiledScenario(s), tau_optimum, {}).cost, limited[i], id + " tau_max");
    SimOptions options;
    options.fractional.method = FractionalMethod::gl_short;
    const CompiledScenario paper(builtin_scenario(id));
    expect_pinned(simulate(paper, paper_optimal_gains(), options).cost, gl_short[i], id + " gl_short");
    options.fractional.method = FractionalMethod::oustaloup;
    expect_pinned(simulate(paper, paper_optimal_gains(), options).cost, oustaloup[i], id + " oustaloup");
  }
}

}  // namespace
}  // namespace fopid
