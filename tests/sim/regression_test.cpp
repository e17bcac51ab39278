// Pins the costs of fixed gains on every scenario to the values of the straightforward scalar
// simulator, as first committed (before any speed work), to 1e-12 relative: a faster evaluation
// that computes something else cannot land. Printed with %.17g by that build.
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
     {7.8980178698468242, 6.1185157547551521, 3.6161415929685377, 2.9843102619751933, 10.731228025216723}},
    {{1, 1, 1, 0.7, 0.1},  // the paper's initial values: every scenario diverges
     {1242.0161479946855, 2437.8061144869098, 871.46590284510967, 1029.5587890971742, 1189.8614563978886}},
    {{20, 5, 9.5068304510184056, 3.0943804479733745e-14, 0.67235029850521533},  // our optimum
     {3.4146560845536524, 1.7171696663237692, 3.3596428087752148, 1.3920050107251569, 2.4411961262954565}},
    {{1.8408417196936167, 0.59892012866589139, 9.9954797440901526, 0.3358506451081264, 0.28606808092064229},
     {4.9376946972641669, 3.1421121273314627, 2.1767030163181937, 2.5199723124859581, 6.6838160107538851}},
    {{10, 0.5, 5, 0.5, 0.5},
     {5.6985190482021846, 4.6671468968594159, 4.2330455350893752, 2.6159475478583802, 5.2324536587216866}},
    {{3, 2, 1, 1, 1},  // the integer PID; some scenarios diverge, some do not
     {830.22500357441629, 862.15294505954989, 655.09934337215532, 15.647749558301067, 88.651415630078759}},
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
  const std::array<double, 5> limited = {6.997804299965841, 5.2927978319402005, 2.1767030163181937,
                                         2.3788673657538242, 5.4481166516203645};
  const std::array<double, 5> gl_short = {7.8842435031848446, 6.1189126676567902, 3.621406627034804,
                                          2.9813003040457549, 10.73207716963595};
  const std::array<double, 5> oustaloup = {10.488359905905146, 5.9853096499515406, 3.9019158621014212,
                                           4.786382426119701, 13.09252384555378};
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
