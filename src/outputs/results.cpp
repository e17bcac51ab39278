#include "fopid/outputs/results.hpp"

#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/table1.hpp"
#include "fopid/support/version.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "outputs/problem_json.hpp"
#include "outputs/robust_report.hpp"

namespace fopid {

namespace {

nlohmann::json scenario_metrics(const TuneJob& job, const std::vector<SimResult>& results) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < results.size(); ++i) {
    out[job.scenarios[i].id] = metrics_to_json(results[i].metrics, results[i].cost);
  }
  return out;
}

nlohmann::json run_json(const TuneJob& job, const OptimizerRun& run) {
  const RunResult& r = run.result;
  nlohmann::json history = nlohmann::json::array();
  for (const HistoryEntry& h : r.history) {
    history.push_back({{"evaluation", h.evaluation},
                       {"best_cost", h.best_cost},
                       {"gains", gains_to_json(Gains::from_vector(h.point))}});
  }
  nlohmann::json generations = nlohmann::json::array();
  for (const GenerationStats& g : r.generations) {
    generations.push_back({{"generation", g.generation},
                           {"evaluations", g.evaluations},
                           {"best", g.best},
                           {"median", g.median},
                           {"worst", g.worst}});
  }
  nlohmann::json out = {{"optimizer", r.optimizer},
                        {"best_gains", gains_to_json(Gains::from_vector(r.best_point))},
                        {"best_cost", r.best_cost},
                        {"evaluations", r.evaluations},
                        {"population", r.population},
                        {"wall_seconds", r.wall_seconds},
                        {"stop_reason", std::string(to_string(r.stop_reason))},
                        {"stop_message", r.stop_message},
                        {"history", history},
                        {"generations", generations},
                        {"scenarios", scenario_metrics(job, run.scenarios)}};
  if (!r.details.empty()) out["details"] = r.details;  // an EA run has none
  if (job.constraints.any()) out["constraints"] = constraint_check_to_json(run.constraints);
  return out;
}

nlohmann::json robust_json(const TuneJob& job, const TuneOutcome& outcome) {
  if (!job.robust) return nullptr;
  nlohmann::json gain_sets = nlohmann::json::array();
  for (const GainSetValidation& v : outcome.validation) {
    gain_sets.push_back({{"label", v.label},
                         {"gains", gains_to_json(v.gains)},
                         {"mean", v.summary.mean},
                         {"p50", v.summary.p50},
                         {"p90", v.summary.p90},
                         {"cvar90", v.summary.cvar90},
                         {"worst", v.summary.worst},
                         {"diverged_fraction", v.diverged_fraction}});
  }
  nlohmann::json robust = job.robust->objective_json();
  robust["draw_seed"] = job.draw_seed();
  robust["validation"] = {{"draws", outcome.validation_draws}, {"gain_sets", gain_sets}};
  return robust;
}

nlohmann::json objectives_json(const std::vector<std::string>& names, double first, double second) {
  return {{names[0], first}, {names[1], second}};
}

nlohmann::json pareto_json(const TuneJob& job, const TuneOutcome& outcome) {
  if (!outcome.pareto) return nullptr;
  const std::vector<std::string> names = job.objectives->names();
  nlohmann::json front = nlohmann::json::array();
  for (const ParetoPoint& p : outcome.pareto->front) {
    front.push_back({{"gains", gains_to_json(Gains::from_vector(p.point))},
                     {"objectives", objectives_json(names, p.objectives[0], p.objectives[1])}});
  }
  return front;
}

nlohmann::json multi_objective_json(const TuneJob& job, const TuneOutcome& outcome) {
  if (!outcome.pareto) return nullptr;
  const ParetoOutcome& pareto = *outcome.pareto;
  const std::vector<std::string> names = job.objectives->names();
  nlohmann::json knee = nullptr;
  if (pareto.knee) {
    const ParetoPoint& p = pareto.front[pareto.knee->index];
    knee = {{"index", pareto.knee->index},
            {"definition", kKneeDefinition},
            {"distance", pareto.knee->distance},
            {"gains", gains_to_json(Gains::from_vector(p.point))},
            {"objectives", objectives_json(names, p.objectives[0], p.objectives[1])}};
  }
  nlohmann::json references = nlohmann::json::array();
  for (const FrontReference& r : pareto.references) {
    references.push_back({{"label", r.label},
                          {"gains", gains_to_json(r.gains)},
                          {"objectives", objectives_json(names, r.values.cost, r.values.effort)},
                          {"diverged", r.values.diverged}});
  }
  return {{"objectives", names},
          {"evaluated", pareto.evaluated},
          {"diverged", pareto.diverged},
          {"knee", knee},
          {"references", references}};
}

}  // namespace

nlohmann::json tune_result_json(const TuneJob& job, const TuneOutcome& outcome,
                                const std::string& command) {
  const nlohmann::json ids = scenario_ids_json(job.scenarios);
  const nlohmann::json definitions = scenario_definitions_json(job.scenarios);
  const nlohmann::json bounds = bounds_json(job.bounds);
  nlohmann::json runs = nlohmann::json::array();
  for (const OptimizerRun& run : outcome.runs) runs.push_back(run_json(job, run));
  const Gains initial = Gains::from_vector(job.run.start_point(job.bounds));
  nlohmann::json table1 = {{"initial", gains_to_json(initial)},
                           {"initial_cost", outcome.initial_cost},
                           {"optimal", nullptr},
                           {"optimal_cost", nullptr},
                           {"optimizer", nullptr}};
  if (!outcome.runs.empty()) {
    const RunResult& best = outcome.runs[outcome.best_run].result;
    table1["optimal"] = gains_to_json(Gains::from_vector(best.best_point));
    table1["optimal_cost"] = best.best_cost;
    table1["optimizer"] = best.optimizer;
  }
  nlohmann::json result = {{"schema", kResultSchema},
          {"version", std::string(version())},
          {"command", command},
          {"scenarios", ids},
          {"criterion", std::string(to_string(job.simulation.criterion))},
          {"fractional", std::string(to_string(job.simulation.fractional.method))},
          {"settings", job.simulation.to_json()},
          {"budget", job.run.budget},
          {"seed", job.run.seed},
          {"population", job.run.population > 0 ? nlohmann::json(job.run.population) : nullptr},
          {"optimizers", job.optimizers},
          {"threads", outcome.threads},
          {"ranks", outcome.ranks},
          {"bounds", bounds},
          {"table1", table1},
          {"paper",
           {{"gains", gains_to_json(paper_optimal_gains())},
            {"cost", outcome.paper_cost},
            {"scenarios", scenario_metrics(job, outcome.paper_scenarios)}}},
          {"runs", runs},
          {"robust", robust_json(job, outcome)},
          {"pareto", pareto_json(job, outcome)},
          {"multi_objective", multi_objective_json(job, outcome)},
          {"metric_units", metric_units_json()},
          {"scenario_definitions", definitions}};
  if (job.constraints.any()) {
    nlohmann::json constraints = job.constraints.to_json();
    constraints["rule"] =
        "a candidate that breaks a constraint costs ceiling + 1 + violation (ceiling: every sample charged "
        "e_cap), after every feasible one; isres also takes them as NLopt inequality constraints";
    constraints["ceiling"] = cost_ceiling(job.scenarios, job.simulation);
    constraints["optimum_meets_them"] =
        outcome.runs.empty() ? nlohmann::json(nullptr) : nlohmann::json(outcome.runs[outcome.best_run].constraints.met);
    result["constraints"] = constraints;
  }
  return result;
}

std::string tune_markdown(const TuneJob& job, const TuneOutcome& outcome) {
  const ResultFile result = result_file_from_json(tune_result_json(job, outcome, ""), "the run");
  const std::string heldout = heldout_validation_markdown(result);
  return table1_markdown(result) + (heldout.empty() ? "" : "\n" + heldout);
}

}  // namespace fopid
