// The Monte Carlo objective (issue 10): common random numbers, risk measures over the draws,
// held-out validation on its own stream, the same bits for any thread count, and the nominal
// objective bit for bit when nothing is spread.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "fopid/engine/draw_set.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "fopid/tuning/validation.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;

RobustSettings settings_of(const std::string& set, std::int64_t samples, const std::string& risk) {
  RobustSettings s;
  s.uncertainty = set == "default" ? resolve_uncertainty("default")
                                   : uncertainty_from_json(nlohmann::json::parse(set), "test set");
  s.samples = samples;
  s.risk = parse_risk(risk, "risk");
  return s;
}

const char* const kNoSpread = R"({"schema": "fopid-tune/uncertainty/1", "default": {
  "mass_scale": {"type": "fixed", "value": 1}, "inertia_scale": {"type": "fixed", "value": 1},
  "wheel_radius_right_scale": {"type": "fixed", "value": 1},
  "pose_noise": {"x_m": 0, "y_m": 0, "theta_rad": 0}}})";

std::vector<Gains> some_gains() {
  return {paper_optimal_gains(), paper_initial_gains(), {5, 0.5, 3, 0.8, 0.4}, {20, 5, 9.51, 0, 0.672},
          {2.61, 0.631, 10.0, 0.329, 0.296}};
}

TEST(RobustObjective, NoSpreadIsTheNominalObjectiveBitForBit) {
  // Every draw's cost is the nominal cost bit for bit, and so are the worst, a CVaR and the mean
  // of one draw. (The mean of five equal costs, (5 c)/5, may round to a neighbour of c: that is
  // the arithmetic of the mean, not a difference of the draws.)
  const std::vector<Scenario> scenarios = resolve_scenarios("all");
  const TuningProblem nominal(scenarios, {}, paper_bounds(), 100, 2);
  const std::vector<Gains> gains = some_gains();
  for (const char* risk : {"cvar:0.9", "worst"}) {
    const TuningProblem robust(scenarios, {}, paper_bounds(), 100, 2, settings_of(kNoSpread, 5, risk), 1);
    const DrawCosts costs = robust.draw_costs(gains, robust.training_draws());
    for (std::size_t c = 0; c < gains.size(); ++c) {
      const double expected = nominal.objective(gains[c]);
      EXPECT_EQ(robust.objective(gains[c]), expected) << risk;
      for (std::size_t d = 0; d < 5; ++d) EXPECT_EQ(costs.cost[5 * c + d], expected);
    }
  }
  const TuningProblem one_draw(scenarios, {}, paper_bounds(), 100, 2, settings_of(kNoSpread, 1, "mean"), 1);
  for (const Gains& g : gains) EXPECT_EQ(one_draw.objective(g), nominal.objective(g));
}

TEST(RobustObjective, TheRiskMeasureOfTheDrawCostsInDrawOrder) {
  const std::vector<Scenario> scenarios = resolve_scenarios("line,circle");
  const std::vector<Gains> gains = some_gains();
  for (const char* risk : {"mean", "cvar:0.75", "worst"}) {
    const TuningProblem problem(scenarios, {}, paper_bounds(), 100, 2, settings_of("default", 16, risk), 4);
    const DrawCosts costs = problem.draw_costs(gains, problem.training_draws());
    ASSERT_EQ(costs.draws, 16u);
    for (std::size_t c = 0; c < gains.size(); ++c) {
      std::vector<double> mine(costs.cost.begin() + c * 16, costs.cost.begin() + (c + 1) * 16);
      double expected = 0.0;
      if (std::string(risk) == "mean") {
        for (const double x : mine) expected += x;  // in draw order
        expected /= 16.0;
      } else {
        std::sort(mine.rbegin(), mine.rend());
        // cvar:0.75 of 16: the mean of the worst ⌈0.25 · 16⌉ = 4.
        expected = std::string(risk) == "worst" ? mine[0] : (((mine[0] + mine[1]) + mine[2]) + mine[3]) / 4.0;
      }
      EXPECT_DOUBLE_EQ(problem.objective(gains[c]), expected) << risk << " " << c;
    }
  }
}

TEST(RobustObjective, EveryCandidateIsScoredOnTheSameDraws) {
  // Common random numbers: a candidate's cost does not depend on the batch it is in, its place
  // in it, or which candidates were scored before: every one meets draws 0 … M − 1.
  const std::vector<Scenario> scenarios = resolve_scenarios("line,lemniscate");
  TuningProblem problem(scenarios, {}, paper_bounds(), 100, 2, settings_of("default", 8, "cvar:0.9"), 11);
  const std::vector<Gains> g = some_gains();
  std::vector<ParameterVector> forward, backward;
  for (std::size_t i = 0; i < 3; ++i) forward.push_back(g[i].to_vector());
  for (std::size_t i = 3; i-- > 0;) backward.push_back(g[i].to_vector());
  std::vector<double> a(3), b(3);
  problem.evaluate(forward, a);
  problem.evaluate(backward, b);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a[i], b[2 - i]);
    EXPECT_EQ(a[i], problem.objective(g[i]));
    EXPECT_EQ(a[i], problem.evaluate(g[i].to_vector()));
  }
  // A candidate's draw costs are the costs of each draw alone, on the nominal robot of the draw.
  const DrawCosts costs = problem.draw_costs(std::vector<Gains>{g[0], g[1]}, problem.training_draws());
  const DrawCosts alone = problem.draw_costs(std::vector<Gains>{g[1]}, problem.training_draws());
  for (std::size_t d = 0; d < 8; ++d) EXPECT_EQ(costs.cost[8 + d], alone.cost[d]);
  EXPECT_EQ(problem.evaluations(), 9);  // candidates are counted, not draws
}

TEST(RobustObjective, TheSameBitsForAnyThreadCountAndForADrawMadeTwice) {
  const std::vector<Scenario> scenarios = resolve_scenarios("all");
  const RobustSettings settings = settings_of("default", 6, "mean");
  const TuningProblem one(scenarios, {}, paper_bounds(), 100, 1, settings, 2);
  const TuningProblem three(scenarios, {}, paper_bounds(), 100, 3, settings, 2);
  const std::vector<Gains> gains = some_gains();
  const DrawCosts a = one.draw_costs(gains, one.training_draws());
  const DrawCosts b = three.draw_costs(gains, three.training_draws());
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.diverged, b.diverged);
  // A draw made again (another set, another problem) is the same plant and noise.
  const DrawSet again(one.scenarios(), settings.uncertainty, 2, DrawStream::training, 3, 2);
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const DrawnScenario& first = one.training_draws().at(3, s);
    const DrawnScenario& second = again.at(0, s);
    EXPECT_EQ(first.draw().plant, second.draw().plant);
    EXPECT_EQ(first.pose_noise_at_sample(100)[2], second.pose_noise_at_sample(100)[2]);
  }
}

TEST(Validation, TheHeldOutStreamIsNotTheTrainingStream) {
  const std::vector<Scenario> scenarios = resolve_scenarios("line,circle");
  const RobustSettings settings = settings_of("default", 8, "mean");
  const TuningProblem problem(scenarios, {}, paper_bounds(), 100, 2, settings, 5);
  const DrawSet validation(problem.scenarios(), settings.uncertainty, 5, DrawStream::validation, 0, 8);
  for (std::size_t d = 0; d < 8; ++d) {
    EXPECT_NE(validation.at(d, 0).draw().plant.mass_kg, problem.training_draws().at(d, 0).draw().plant.mass_kg);
  }
  const std::vector<GainSetValidation> scored =
      validate_gain_sets(problem, 5, 8, {{"paper", paper_optimal_gains()}});
  const DrawCosts training = problem.draw_costs(std::vector<Gains>{paper_optimal_gains()}, problem.training_draws());
  ASSERT_EQ(scored[0].costs.size(), 8u);
  EXPECT_NE(scored[0].costs, training.cost);
  // The held-out draws are the validation stream's, whatever the chunking: scoring 200 draws
  // agrees with 8 on the first 8.
  const std::vector<GainSetValidation> more =
      validate_gain_sets(problem, 5, 200, {{"paper", paper_optimal_gains()}});
  EXPECT_TRUE(std::equal(scored[0].costs.begin(), scored[0].costs.end(), more[0].costs.begin()));
  EXPECT_EQ(more[0].summary, summarize_costs(more[0].costs));
  EXPECT_EQ(more[0].costs[more[0].worst_draw], more[0].summary.worst);
}

TEST(Validation, DivergedFractionCountsDrawsOnWhichSomeScenarioDiverged) {
  const std::vector<Scenario> scenarios = resolve_scenarios("line,s_shape");
  const RobustSettings settings = settings_of("default", 2, "mean");
  SimOptions tight;
  tight.error_cap = 0.05;  // most runs of the weak initial gains pass 5 cm somewhere
  const TuningProblem problem(scenarios, tight, paper_bounds(), 100, 2, settings, 5);
  const std::vector<GainSetValidation> scored =
      validate_gain_sets(problem, 5, 20, {{"initial", paper_initial_gains()}});
  const auto diverged = std::count(scored[0].diverged.begin(), scored[0].diverged.end(), 1);
  EXPECT_GT(diverged, 0);
  EXPECT_EQ(scored[0].diverged_fraction, static_cast<double>(diverged) / 20.0);
}

TEST(RobustJob, BadSettingsAreRefusedNamingTheField) {
  TuneJob job;
  job.scenarios = resolve_scenarios("line");
  job.robust = settings_of("default", 0, "mean");
  EXPECT_THAT([&] { job.validate(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("RobustSettings::samples = 0: must be in [1, 100000]")));
  job.robust->samples = 4;
  job.robust->validation_draws = -1;
  EXPECT_THAT([&] { job.validate(); }, ::testing::ThrowsMessage<InputError>(
                                           HasSubstr("RobustSettings::validation_draws = -1: must be in [0, 1000000]")));
  job.robust.reset();
  job.validate_gains = {{"r.json", paper_optimal_gains()}};
  EXPECT_THAT([&] { job.validate(); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("TuneJob::validate_gains = r.json: held-out")));
}

// A robust EA job on the line, seed 3, two threads, the mean of `samples` draws of the default
// set, validated on `validation_draws`.
TuneJob robust_line_job(std::int64_t budget, std::int64_t samples, std::int64_t validation_draws) {
  TuneJob job;
  job.scenarios = resolve_scenarios("line");
  job.run.budget = budget;
  job.run.seed = 3;
  job.threads = 2;
  job.robust = settings_of("default", samples, "mean");
  job.robust->validation_draws = validation_draws;
  return job;
}

TEST(RobustJob, ValidatesThePapersGainsTheInitialPointEveryOptimumAndTheGivenSets) {
  TuneJob job = robust_line_job(60, 4, 10);
  job.validate_gains = {{"given.json", Gains{2.61, 0.631, 10.0, 0.329, 0.296}}};
  const TuneOutcome outcome = run_tune_job(job);
  ASSERT_EQ(outcome.validation.size(), 4u);
  EXPECT_EQ(outcome.validation[0].label, "paper (Table 1)");
  EXPECT_EQ(outcome.validation[1].label, "initial");
  EXPECT_EQ(outcome.validation[2].label, "ea optimum");
  EXPECT_EQ(outcome.validation[3].label, "given.json");
  EXPECT_EQ(outcome.validation[2].gains, Gains::from_vector(outcome.runs[0].result.best_point));
  // The costs of the job are the robust objective.
  const TuningProblem problem(job.scenarios, {}, paper_bounds(), 100, 2, *job.robust, 3);
  EXPECT_EQ(outcome.paper_cost, problem.objective(paper_optimal_gains()));
  EXPECT_EQ(outcome.runs[0].result.best_cost, problem.objective(outcome.validation[2].gains));
  const std::vector<GainSetValidation> again =
      validate_gain_sets(problem, 3, 10, validation_gain_sets(job, outcome));
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].costs, outcome.validation[i].costs);
}

TEST(RobustJob, TheDrawSeedKeysTheTrainingAndValidationDrawsInsteadOfTheRunSeed) {
  TuneJob job = robust_line_job(40, 3, 6);
  EXPECT_EQ(job.draw_seed(), 3u);  // by default the run's seed, as before the draw seed existed
  job.robust->draw_seed = 11;
  EXPECT_EQ(job.draw_seed(), 11u);
  const TuneOutcome outcome = run_tune_job(job);
  // The objective is that of the draws of seed 11, not of the run's seed 3.
  const TuningProblem drawn(job.scenarios, {}, paper_bounds(), 100, 2, *job.robust, 11);
  const TuningProblem of_run_seed(job.scenarios, {}, paper_bounds(), 100, 2, *job.robust, 3);
  EXPECT_EQ(outcome.paper_cost, drawn.objective(paper_optimal_gains()));
  EXPECT_NE(outcome.paper_cost, of_run_seed.objective(paper_optimal_gains()));
  EXPECT_EQ(outcome.runs[0].result.best_cost,
            drawn.objective(Gains::from_vector(outcome.runs[0].result.best_point)));
  // The validation draws follow it too.
  const std::vector<GainSetValidation> again = validate_gain_sets(drawn, 11, 6, validation_gain_sets(job, outcome));
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].costs, outcome.validation[i].costs);
  // Another draw seed, another objective.
  TuneJob other = job;
  other.robust->draw_seed = 12;
  const TuneOutcome moved = run_tune_job(other);
  EXPECT_NE(moved.paper_cost, outcome.paper_cost);
}

}  // namespace
}  // namespace fopid
