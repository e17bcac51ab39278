// The transfer-function loop against its second implementation (tests/independent/plant_model.py,
// written from docs/plants.md with methods of its own: the exact ODE of integer-order loops, the
// Mittag-Leffler closed form of 1/(T s^1/2 + 1), Richardson-extrapolated Grünwald–Letnikov):
// IAE within 0.1 % at the default step for every loop of tests/independent/plant_cases.json
// (issue 23's bar), the default grid computed alike, and the method's order measured where the
// reference is exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/model/plant_expression.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using testing_support::read_file;
using testing_support::run_command;
using testing_support::source_path;

// The Python with NumPy: Debian's (python3-numpy), which the other interpreters on PATH may lack.
constexpr const char* kPython = "/usr/bin/python3";

struct Loop {
  CompiledSisoScenario scenario;
  SisoOptions options;
  ParameterVector gains;
};

std::vector<PowerTerm> terms_of(const nlohmann::json& list) {
  std::vector<PowerTerm> out;
  for (const auto& pair : list) out.push_back({pair[0].get<double>(), pair[1].get<double>()});
  return out;
}

SisoScenario scenario_of(const nlohmann::json& c, int refinement) {
  const nlohmann::json& p = c["plant"];
  SisoPlant plant;
  plant.transfer = parse_transfer_function(p["expression"].get<std::string>(), c["name"].get<std::string>());
  if (p.contains("u_min")) plant.limits.min = p["u_min"].get<double>();
  if (p.contains("u_max")) plant.limits.max = p["u_max"].get<double>();
  const std::optional<double> horizon = c.contains("horizon_s") ? std::optional<double>(c["horizon_s"].get<double>()) : std::nullopt;
  SisoScenario s = make_siso_scenario(plant, siso_task_from_string(c["task"], "task"), horizon);
  // A finer grid of the same horizon: the dead time stays a whole number of steps.
  s.timing.sample_time_s /= refinement;
  s.timing.steps *= static_cast<std::size_t>(refinement);
  return s;
}

SisoMetrics metrics_of(const nlohmann::json& c, int refinement) {
  SisoOptions options;
  options.controller.form = siso_controller_form_from_string(c["form"], "form");
  if (c.contains("derivative_filter_s")) options.controller.derivative_filter_s = c["derivative_filter_s"].get<double>();
  ParameterVector gains{};
  for (std::size_t i = 0; i < kParameterCount; ++i) gains[i] = c["gains"][i].get<double>();
  const CompiledSisoScenario scenario(scenario_of(c, refinement));
  return simulate_siso(scenario, gains, options).metrics;
}

double iae_of(const nlohmann::json& c, int refinement) { return metrics_of(c, refinement).iae; }

class SisoIndependent : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string cases_file = source_path("tests/independent/plant_cases.json");
    cases_ = nlohmann::json::parse(read_file(cases_file))["cases"];
    const auto r = run_command(std::string(kPython) + " " + source_path("tests/independent/plant_model.py") + " " + cases_file);
    ASSERT_EQ(r.exit_code, 0) << "plant_model.py failed (it needs NumPy: Debian python3-numpy)\n" << r.err;
    const nlohmann::json references = nlohmann::json::parse(r.out);
    for (const auto& c : references["cases"]) references_[c["name"].get<std::string>()] = c;
  }
  static inline nlohmann::json cases_;
  static inline std::map<std::string, nlohmann::json> references_;
};

TEST_F(SisoIndependent, TheExpressionsAreTheTermListsThePythonReads) {
  for (const auto& c : cases_) {
    SCOPED_TRACE(c["name"].get<std::string>());
    const TransferFunction g = parse_transfer_function(c["plant"]["expression"].get<std::string>(), "case");
    std::vector<PowerTerm> numerator = terms_of(c["plant"]["numerator"]), denominator = terms_of(c["plant"]["denominator"]);
    EXPECT_EQ(g.numerator, numerator);
    EXPECT_EQ(g.denominator, denominator);
    EXPECT_EQ(g.delay_s, c["plant"]["delay_s"].get<double>());
  }
}

TEST_F(SisoIndependent, TheDefaultGridIsTheDocumentedRuleComputedTwice) {
  for (const auto& c : cases_) {
    const std::string name = c["name"];
    SCOPED_TRACE(name);
    const SisoScenario s = scenario_of(c, 1);
    const nlohmann::json& ref = references_.at(name);
    EXPECT_EQ(s.timing.steps, ref["steps"].get<std::size_t>());
    EXPECT_NEAR(s.timing.sample_time_s, ref["sample_time_s"].get<double>(), 1e-14 * s.timing.sample_time_s);
  }
}

TEST_F(SisoIndependent, IaeAgreesWithinATenthOfAPercentAtTheDefaultStep) {
  ASSERT_EQ(references_.size(), cases_.size());
  ASSERT_GE(cases_.size(), 12u);
  for (const auto& c : cases_) {
    const std::string name = c["name"];
    const nlohmann::json& ref = references_.at(name);
    const double library = iae_of(c, 1), reference = ref["iae"].get<double>();
    std::printf("%-36s %-15s library %.10f  reference %.10f  relative %.2e\n", name.c_str(),
                ref["method"].get<std::string>().c_str(), library, reference, library / reference - 1.0);
    EXPECT_NEAR(library / reference, 1.0, 1e-3) << name;
  }
}

// The ISE of every loop at the default step; the effort where u stays bounded (an unfiltered
// fractional derivative of a step starts like t^−b, and ∫u² grows without bound as the step falls),
// at a step that resolves the controller's own filter (Tf, or fopid_series' Td/N) twenty times
// over: the derivative's kick dominates ∫u², and the plant's default step may not see it (MATLAB's
// PIDF, Tf = 0.00875 s, at the default 0.015 s: 79 % of it; that loop would need 140 000 steps
// here, more than a run may have, and is only printed). docs/plants.md, "Criteria".
TEST_F(SisoIndependent, IseAndEffortAgreeWithinATenthOfAPercent) {
  int efforts = 0;
  for (const auto& c : cases_) {
    const std::string name = c["name"];
    const nlohmann::json& ref = references_.at(name);
    EXPECT_NEAR(metrics_of(c, 1).ise / ref["ise"].get<double>(), 1.0, 1e-3) << name;
    if (ref["method"] == "gl_richardson") continue;
    double filter_s = 0.0;
    if (c.contains("derivative_filter_s")) filter_s = c["derivative_filter_s"].get<double>();
    if (c["form"] == "fopid_series") filter_s = c["gains"][2].get<double>() / c["gains"][4].get<double>();
    const SisoScenario s = scenario_of(c, 1);
    const int refinement = filter_s > 0 ? std::max(1, static_cast<int>(std::ceil(20.0 * s.timing.sample_time_s / filter_s))) : 1;
    if (s.timing.steps * static_cast<std::size_t>(refinement) > kMaxSisoSteps) {
      const int finest = static_cast<int>(kMaxSisoSteps / s.timing.steps);
      std::printf("%-36s effort not compared (its filter needs h/%d): %.1f %% of the reference at h, %.2f %% at h/%d\n",
                  name.c_str(), refinement, 100.0 * metrics_of(c, 1).effort / ref["effort"].get<double>(),
                  100.0 * metrics_of(c, finest).effort / ref["effort"].get<double>(), finest);
      continue;
    }
    EXPECT_NEAR(metrics_of(c, refinement).effort / ref["effort"].get<double>(), 1.0, 1e-3) << name << " at h/" << refinement;
    ++efforts;
  }
  EXPECT_GE(efforts, 8);
}

// The error against an exact reference at h, h/2 and h/4: it falls by 2² a halving (second order).
TEST_F(SisoIndependent, TheErrorFallsAsTheSquareOfTheStepAgainstExactReferences) {
  for (const auto& c : cases_) {
    const std::string name = c["name"];
    const nlohmann::json& ref = references_.at(name);
    if (ref["method"] == "gl_richardson") continue;  // its own error, ~1e-6, would hide the library's at h/4
    const double reference = ref["iae"].get<double>();
    const double e1 = std::fabs(iae_of(c, 1) - reference), e2 = std::fabs(iae_of(c, 2) - reference),
                 e4 = std::fabs(iae_of(c, 4) - reference);
    // Errors near rounding (a loop the quadrature gets almost exactly) say nothing of the order.
    if (e1 < 1e-8 * reference) {
      std::printf("%-36s error %.1e at the default step: at rounding\n", name.c_str(), e1 / reference);
      continue;
    }
    const double order = std::log2(std::sqrt(e1 / e4));
    std::printf("%-36s error %.2e, %.2e, %.2e at h, h/2, h/4: order %.2f\n", name.c_str(), e1 / reference,
                e2 / reference, e4 / reference, order);
    EXPECT_GT(order, 1.8) << name;
    EXPECT_LT(order, 2.3) << name;
  }
}

}  // namespace
}  // namespace fopid
