// The result file's schema /6 read back (a multi-objective front too, checked as it is read; a
// robust file's draw seed), and schemas /5, /4, /3 and /1 still read: the same runs, stop reasons
// and messages from both. (The controller spec it records: recorded_controller_test.cpp.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/results.hpp"
#include "fopid/outputs/robust_figures.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"
#include "fopid/tuning/tuning.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A small job of the EA and crs2, written as the program writes it (schema /2).
nlohmann::json written_result() {
  TuneJob job;
  job.scenarios = resolve_scenarios("line");
  job.run.budget = 60;
  job.run.seed = 4;
  job.optimizers = {"ea", "crs2"};
  return tune_result_json(job, run_tune_job(job), "fopid_tune --scenario line --budget 60");
}

// The same file as schema /1 wrote it: unnamed channels, no per-run population, stop message
// or details, NLopt's result code on every run.
nlohmann::json as_schema_v1(nlohmann::json j) {
  j["schema"] = kResultSchemaV1;
  j["population"] = 0;
  j.erase("metric_units");
  const auto unname = [](nlohmann::json& scenarios) {
    for (auto& [id, metrics] : scenarios.items()) {
      for (auto& [key, value] : metrics.items()) {
        if (value.is_object()) value = nlohmann::json::array({value["x"], value["y"], value["theta"]});
      }
    }
  };
  unname(j["paper"]["scenarios"]);
  for (auto& run : j["runs"]) {
    run["nlopt_result_code"] = run.contains("details") ? run["details"]["nlopt_result_code"] : nlohmann::json(0);
    for (const char* key : {"details", "population", "stop_message"}) run.erase(key);
    unname(run["scenarios"]);
  }
  return j;
}

TEST(ResultFile, SchemaTwoReadsBackItsStopReasonsAndMessages) {
  const nlohmann::json j = written_result();
  EXPECT_EQ(j["schema"], kResultSchema);
  const ResultFile r = result_file_from_json(j, "r.json");
  ASSERT_EQ(r.runs.size(), 2u);
  for (const ResultRun& run : r.runs) {
    EXPECT_EQ(run.stop_reason, StopReason::budget_spent) << run.optimizer;
    EXPECT_EQ(run.stop_message, "spent the budget of 60 evaluations") << run.optimizer;
    EXPECT_EQ(run.evaluations, 60);
  }
  nlohmann::json bad = j;
  bad["runs"][1]["stop_reason"] = "maxeval_reached";
  EXPECT_THAT([&] { result_file_from_json(bad, "r.json"); },
              ThrowsMessage<InputError>(HasSubstr(
                  "r.json: runs[1].stop_reason = \"maxeval_reached\": must be one of: budget, interrupted")));
}

TEST(ResultFile, SchemaOneIsStillReadToTheSameRuns) {
  const nlohmann::json now = written_result();
  const ResultFile expected = result_file_from_json(now, "r.json");
  nlohmann::json old = as_schema_v1(now);
  const ResultFile r = result_file_from_json(old, "old.json");
  EXPECT_EQ(r.optimal, expected.optimal);
  EXPECT_EQ(r.optimal_cost, expected.optimal_cost);
  ASSERT_EQ(r.runs.size(), expected.runs.size());
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    EXPECT_EQ(r.runs[i].optimizer, expected.runs[i].optimizer);
    EXPECT_EQ(r.runs[i].best_gains, expected.runs[i].best_gains);
    EXPECT_EQ(r.runs[i].stop_reason, expected.runs[i].stop_reason);
    EXPECT_EQ(r.runs[i].stop_message, expected.runs[i].stop_message);
    ASSERT_EQ(r.runs[i].history.size(), expected.runs[i].history.size());
    EXPECT_EQ(r.runs[i].history.back().point, expected.runs[i].history.back().point);
  }
  // NLopt's own names, as /1 wrote them, become the closed reasons with /2's messages.
  old["runs"][1]["stop_reason"] = "failure: an NLopt message";
  EXPECT_EQ(result_file_from_json(old, "old.json").runs[1].stop_reason, StopReason::failed);
  EXPECT_EQ(result_file_from_json(old, "old.json").runs[1].stop_message, "NLopt: an NLopt message");
  old["runs"][1]["stop_reason"] = "ftol_reached";
  EXPECT_EQ(result_file_from_json(old, "old.json").runs[1].stop_reason, StopReason::converged);
  old["runs"][1]["stop_reason"] = "roundoff_limited";
  EXPECT_EQ(result_file_from_json(old, "old.json").runs[1].stop_reason, StopReason::roundoff_limited);
  old["runs"][0]["stop_reason"] = "interrupted";
  EXPECT_EQ(result_file_from_json(old, "old.json").runs[0].stop_message,
            "stopped on request after 60 of 60 evaluations");
  old["runs"][1]["stop_reason"] = "sideways";
  EXPECT_THAT([&] { result_file_from_json(old, "old.json"); },
              ThrowsMessage<InputError>(HasSubstr("old.json: runs[1].stop_reason = \"sideways\": unknown stop reason")));
  old["schema"] = "fopid-tune/result/7";
  EXPECT_THAT([&] { result_file_from_json(old, "old.json"); },
              ThrowsMessage<InputError>(HasSubstr("expected \"fopid-tune/result/6\", \"fopid-tune/result/5\", "
                                                  "\"fopid-tune/result/4\", \"fopid-tune/result/3\", "
                                                  "\"fopid-tune/result/2\" or \"fopid-tune/result/1\"")));
}

// A robust file records its draw seed (schema /5); one of /4, written before the draw seed could
// be chosen, reads as drawn from its seed, as it was. plot re-makes the held-out draws from it.
TEST(ResultFile, TheDrawSeedOfARobustFileAndOfOneOfSchemaFour) {
  TuneJob job;
  job.scenarios = resolve_scenarios("line");
  job.run.budget = 20;
  job.run.seed = 4;
  RobustSettings robust;
  robust.uncertainty = resolve_uncertainty("default");
  robust.samples = 2;
  robust.validation_draws = 3;
  robust.draw_seed = 17;
  job.robust = robust;
  const nlohmann::json j = tune_result_json(job, run_tune_job(job), "fopid_tune --uncertainty default");
  EXPECT_EQ(j["robust"]["draw_seed"], 17);
  const ResultFile r = result_file_from_json(j, "r.json");
  ASSERT_TRUE(r.robust.has_value());
  EXPECT_EQ(r.robust->draw_seed, 17u);
  EXPECT_EQ(r.seed, 4u);
  // plot's held-out figures re-make the validation draws of the draw seed: the file's scores.
  const RobustFigureData figures = robust_figure_data(r, 2);
  ASSERT_EQ(figures.validation.size(), r.robust->gain_sets.size());
  for (std::size_t i = 0; i < figures.validation.size(); ++i) {
    EXPECT_EQ(figures.validation[i].summary.cvar90, r.robust->gain_sets[i].summary.cvar90) << i;
    EXPECT_EQ(figures.validation[i].summary.worst, r.robust->gain_sets[i].summary.worst) << i;
  }
  nlohmann::json v4 = j;
  v4["schema"] = kResultSchemaV4;
  v4["robust"].erase("draw_seed");
  EXPECT_EQ(result_file_from_json(v4, "v4.json").robust->draw_seed, 4u);
}

// A multi-objective job (tune --objectives iae,effort --optimizer nsga2) on the line.
nlohmann::json written_pareto_result() {
  TuneJob job;
  job.scenarios = resolve_scenarios("line");
  job.run.budget = 120;
  job.run.seed = 2;
  job.optimizers = {"nsga2"};
  job.objectives = TrackingEffortObjectives{};
  job.reference_gains = {{"ref.json", Gains{20, 5, 9.51, 0, 0.672}}};
  return tune_result_json(job, run_tune_job(job), "fopid_tune --objectives iae,effort");
}

TEST(ResultFile, TheFrontItsKneeAndTheReferencesReadBack) {
  const nlohmann::json j = written_pareto_result();
  const ResultFile r = result_file_from_json(j, "p.json");
  ASSERT_TRUE(r.pareto.has_value());
  const ResultPareto& p = *r.pareto;
  EXPECT_EQ(p.objectives, (std::array<std::string, 2>{"iae", "effort"}));
  ASSERT_EQ(p.front.size(), j["pareto"].size());
  ASSERT_GE(p.front.size(), 3u);
  for (std::size_t i = 0; i < p.front.size(); ++i) {
    EXPECT_EQ(p.front[i].objectives[0], j["pareto"][i]["objectives"]["iae"].get<double>());
    EXPECT_EQ(p.front[i].objectives[1], j["pareto"][i]["objectives"]["effort"].get<double>());
    EXPECT_FALSE(p.front[i].diverged);
  }
  EXPECT_EQ(p.knee, j["multi_objective"]["knee"]["index"].get<std::size_t>());
  EXPECT_EQ(p.evaluated, 120);
  ASSERT_EQ(p.references.size(), 2u);
  EXPECT_EQ(p.references[1].label, "ref.json");
  EXPECT_EQ(p.references[1].gains, (Gains{20, 5, 9.51, 0, 0.672}));
  // A single-objective file has none, and a file of schema /3 (no such fields) still reads.
  EXPECT_FALSE(result_file_from_json(written_result(), "r.json").pareto.has_value());
  nlohmann::json v3 = written_result();
  v3["schema"] = kResultSchemaV3;
  v3.erase("pareto");
  v3.erase("multi_objective");
  EXPECT_FALSE(result_file_from_json(v3, "v3.json").pareto.has_value());
}

TEST(ResultFile, AFrontThatIsNotNonDominatedInOrderIsRefused) {
  const nlohmann::json good = written_pareto_result();
  const auto refused = [](const nlohmann::json& j, const std::string& message) {
    EXPECT_THAT([&] { result_file_from_json(j, "p.json"); }, ThrowsMessage<InputError>(HasSubstr(message)))
        << message;
  };
  nlohmann::json swapped = good;
  std::swap(swapped["pareto"][0], swapped["pareto"][1]);
  refused(swapped, "p.json: pareto[1]: not after pareto[0] on a non-dominated front (iae must increase and effort "
                   "decrease along it)");
  nlohmann::json dominated = good;
  dominated["pareto"][1]["objectives"]["effort"] = dominated["pareto"][0]["objectives"]["effort"].get<double>() + 1;
  refused(dominated, "pareto[1]: not after pareto[0]");
  nlohmann::json knee = good;
  knee["multi_objective"]["knee"]["index"] = good["pareto"].size();
  refused(knee, "p.json: multi_objective.knee.index");
  nlohmann::json moved = good;
  moved["multi_objective"]["knee"]["index"] = (good["multi_objective"]["knee"]["index"].get<std::size_t>() + 1) %
                                               good["pareto"].size();
  refused(moved, "multi_objective.knee.gains: not those of pareto[");
  nlohmann::json names = good;
  names["multi_objective"]["objectives"] = {"ise", "effort"};
  refused(names, "p.json: multi_objective.objectives = [\"ise\",\"effort\"]: must be [\"iae\",\"effort\"] (the "
                 "file's criterion, then the effort)");
  nlohmann::json half = good;
  half["pareto"] = nullptr;
  refused(half, "p.json: pareto = null: must be an array");
  nlohmann::json negative = good;
  negative["multi_objective"]["references"][0]["objectives"]["effort"] = -1;
  refused(negative, "p.json: multi_objective.references[0].objectives.effort = -1: must be >= 0");
}

// simulate's metrics file: /2 names the channels, /1 (arrays) is still read to the same record.
TEST(SimulationMetrics, SchemaOneIsStillRead) {
  const std::vector<Scenario> scenarios = resolve_scenarios("line");
  const SimOptions options;
  nlohmann::json settings = options.to_json();
  settings["scenario_definitions"] = {{"line", scenario_to_json(scenarios[0])}};
  const Gains gains{5, 0.1, 3, 0.9, 0.4};
  const nlohmann::json now = simulation_metrics_json(
      gains, settings, {{"line", simulate(CompiledScenario(scenarios[0]), gains, options)}});
  EXPECT_EQ(now["schema"], kSimulationSchema);
  EXPECT_TRUE(now["scenarios"]["line"]["iae"]["theta"].is_number());
  nlohmann::json old = now;
  old["schema"] = kSimulationSchemaV1;
  old.erase("metric_units");
  for (auto& [key, value] : old["scenarios"]["line"].items()) {
    if (value.is_object()) value = nlohmann::json::array({value["x"], value["y"], value["theta"]});
  }
  for (const nlohmann::json& j : {now, old}) {
    const SimulationRecord record = simulation_record_from_json(j, "metrics.json");
    EXPECT_EQ(record.gains, gains);
    ASSERT_EQ(record.scenarios.size(), 1u);
    EXPECT_EQ(record.scenarios[0], scenarios[0]);
  }
}

}  // namespace
}  // namespace fopid
