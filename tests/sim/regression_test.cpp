// Pins the costs of fixed gains on every scenario to 1e-12 relative: a faster evaluation that
// computes something else cannot land. Printed with %.17g.
//
// History of the numbers. First pinned from the straightforward scalar simulator (before any
// speed work); the lock-step simulator matched them to 1e-12. Re-derived when the plant became
// classic RK4 (cos and sin of every stage's own heading instead of cos θ and sin θ carried as
// RK4 states, MODEL.md §3): that is a different fourth-order method, whose truncation error
// differs most where the heading turns fast, so converged runs moved by up to 5.2e-7 relative
// (our optimum on s_shape), diverged ones by up to 3.8e-6, the τmax, gl_short and Oustaloup
// rows by up to 8e-9. The new values agree with a plain classic RK4 written with std::sin and
// std::cos (tests/support/classic_rk4.hpp) to 1e-12 (tests/sim/simulate_test.cpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {
namespace {

struct Pinned {
  Gains gains;
  std::array<double, 5> costs;  // circle, s_shape, lemniscate, line, line_disturbed
};

const Pinned kDefaultSettings[] = {
    {{5.7632, 0.005596, 3.296, 0.893, 0.394},  // the paper's optimum
     {7.8980179029726854, 6.1185157480332872, 3.616141592801049, 2.9843102544467728, 10.731228033796125}},
    {{1, 1, 1, 0.7, 0.1},  // the paper's initial values: every scenario diverges
     {1242.0164727651461, 2437.8154486095709, 871.46591043559681, 1029.559313400614, 1189.8617680503041}},
    {{20, 5, 9.5068304510184056, 3.0943804479733745e-14, 0.67235029850521533},  // our optimum
     {3.4146548962495471, 1.717170552233501, 3.3596428063520714, 1.3920044818737511, 2.4411955643838814}},
    {{1.8408417196936167, 0.59892012866589139, 9.9954797440901526, 0.3358506451081264, 0.28606808092064229},
     {4.9376947461632241, 3.1421121589367376, 2.1767030162748928, 2.5199722846848625, 6.683815968760455}},
    {{10, 0.5, 5, 0.5, 0.5},
     {5.6985189840673076, 4.6671468434348604, 4.2330455348207066, 2.6159475161207224, 5.2324536175002043}},
    {{3, 2, 1, 1, 1},  // the integer PID; some scenarios diverge, some do not
     {830.22500374811113, 862.15294509497267, 655.09934337345453, 15.647749560985247, 88.651415624349568}},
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
      TuningProblem problem({builtin_scenario(paper_scenario_ids()[i])}, {}, Bounds::paper(), 100, threads);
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
  const std::array<double, 5> limited = {6.9978042871767165, 5.2927978518931145, 2.1767030162748928,
                                         2.3788673855643241, 5.4481166239659569};
  const std::array<double, 5> gl_short = {7.8842435365495147, 6.1189126607968598, 3.6214066268677234,
                                          2.9813002964991409, 10.732077178226765};
  const std::array<double, 5> oustaloup = {10.488359899308257, 5.9853096514810114, 3.901915861854619,
                                           4.7863824278521712, 13.092523839258792};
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
