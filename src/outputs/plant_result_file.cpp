#include "fopid/outputs/plant_result_file.hpp"

#include <cmath>
#include <sstream>

#include "fopid/analysis/plant_loop.hpp"
#include "fopid/model/plant_uncertainty.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/sim/siso_draw.hpp"
#include "fopid/support/version.hpp"
#include "fopid/tuning/pareto_front.hpp"

namespace fopid {

namespace {

// The result's "robust": the settings, the optimum's training draw costs (its cost is their risk)
// and its held-out validation with the worst draw's plant and grid.
nlohmann::json robust_json(const PlantTuningProblem& problem, const ParameterVector& best, const PlantValidation& v,
                           const SisoPlant& nominal) {
  const PlantRobustSettings& r = *problem.robust();
  nlohmann::json j = r.to_json();
  j["training_costs"] = problem.training_costs(best);
  nlohmann::json validation = {{"draws", v.costs.size()},
                               {"mean", v.summary.mean},
                               {"p50", v.summary.p50},
                               {"p90", v.summary.p90},
                               {"cvar90", v.summary.cvar90},
                               {"worst", v.summary.worst},
                               {"diverged_fraction", v.diverged_fraction},
                               {"costs", v.costs}};
  if (!v.costs.empty()) {
    const DrawKey key{r.draw_seed, DrawStream::validation, v.worst_draw};
    const PlantDraw draw = draw_plant(r.uncertainty, nominal.transfer, key);
    SisoPlant plant = nominal;
    plant.transfer = draw.transfer;
    const SisoTiming timing = drawn_siso_timing(draw.transfer, r.grid);
    nlohmann::json factors = nlohmann::json::object();
    for (std::size_t k = 0; k < draw.factors.size(); ++k) factors[r.uncertainty.parameters[k].name] = draw.factors[k];
    validation["worst_draw"] = {{"index", v.worst_draw},
                                {"cost", v.costs[v.worst_draw]},
                                {"factors", factors},
                                {"plant", siso_plant_to_json(plant)},
                                {"sample_time_s", timing.sample_time_s},
                                {"steps", timing.steps}};
  } else {
    validation["worst_draw"] = nullptr;
  }
  j["validation"] = validation;
  return j;
}

nlohmann::json named(const ParameterVector& values, SisoControllerForm form) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < kParameterCount; ++i) j[std::string(siso_parameter_names(form)[i])] = values[i];
  return j;
}

// The free parameters of the best point within 1 % of the box's width from a bound.
std::vector<std::string> bounds_hit(const ParameterVector& best, const Bounds& bounds, SisoControllerForm form) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const double width = bounds.upper[i] - bounds.lower[i];
    if (width <= 0) continue;
    const std::string name(siso_parameter_names(form)[i]);
    if (best[i] - bounds.lower[i] <= 0.01 * width) out.push_back(name + " at its lower bound");
    if (bounds.upper[i] - best[i] <= 0.01 * width) out.push_back(name + " at its upper bound");
  }
  return out;
}

// The result's "pareto": the objectives' names, the front (gains, objectives, the evaluation that
// found each point) by the first objective, the knee's index and the candidates left out.
nlohmann::json pareto_json(const PlantParetoProblem& problem, const TrackingEffortObjectives& objectives,
                           SisoControllerForm form) {
  const auto& front = problem.archive().points();
  nlohmann::json points = nlohmann::json::array();
  const std::vector<std::string> names = objectives.names();
  for (const ParetoPoint& p : front) {
    points.push_back({{"gains", named(p.point, form)}, {names[0], p.objectives[0]}, {names[1], p.objectives[1]},
                      {"evaluation", p.evaluation}});
  }
  return {{"objectives", names},
          {"front", points},
          {"knee", front.empty() ? nlohmann::json() : nlohmann::json(knee_of(front).index)},
          {"inadmissible", problem.inadmissible()}};
}

// The front as a table, the knee marked.
std::string pareto_table(const PlantParetoProblem& problem, const TrackingEffortObjectives& objectives,
                         SisoControllerForm form) {
  const auto& front = problem.archive().points();
  std::ostringstream out;
  out << "\nPareto front (" << front.size() << " points, " << problem.inadmissible() << " diverged candidates left out):\n\n| # |";
  for (const auto name : siso_parameter_names(form)) out << " " << name << " |";
  const std::vector<std::string> names = objectives.names();
  out << " " << names[0] << " | " << names[1] << " | knee |\n|---|";
  for (std::size_t i = 0; i < kParameterCount + 3; ++i) out << "---|";
  out << "\n";
  const std::size_t knee = front.empty() ? 0 : knee_of(front).index;
  for (std::size_t i = 0; i < front.size(); ++i) {
    out << "| " << i << " |";
    for (const double g : front[i].point) out << " " << g << " |";
    out << " " << front[i].objectives[0] << " | " << front[i].objectives[1] << " | " << (i == knee ? "knee" : "") << " |\n";
  }
  return out.str();
}

// "--max-sensitivity 1.4, --require-stable, --min-phase-margin 45".
std::string constraints_text(const PlantConstraints& c) {
  std::string out;
  const auto add = [&](const std::string& item) { out += (out.empty() ? "" : ", ") + item; };
  const auto text = [](double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  };
  if (c.max_sensitivity) add("--max-sensitivity " + text(*c.max_sensitivity) + " with a stable loop");
  if (c.require_stable) add("--require-stable");
  if (c.min_phase_margin_deg) add("--min-phase-margin " + text(*c.min_phase_margin_deg));
  return out;
}

// The held-out summary where the user looks, with what it cannot promise.
std::string held_out_lines(const PlantRobustSettings& r, const PlantValidation& v) {
  std::ostringstream out;
  out << "\nRobust: " << r.risk.to_string() << " over " << r.samples << " training draws of --uncertainty "
      << r.uncertainty.to_string() << " (draw seed " << r.draw_seed << "); the table above is the nominal plant.\n";
  if (v.costs.empty()) {
    out << "Held-out: none (--validate 0): the gains were not checked on draws the search did not see.\n";
    return out.str();
  }
  out << "Held-out (" << v.costs.size() << " draws): mean " << v.summary.mean << ", p90 " << v.summary.p90
      << ", CVaR90 " << v.summary.cvar90 << ", worst " << v.summary.worst << " (draw " << v.worst_draw << ")\n";
  if (v.diverged_fraction > 0) {
    out << "Warning: the loop diverged on " << 100 * v.diverged_fraction
        << " % of the held-out draws: these gains do not hold the plant over the whole --uncertainty set.\n";
  }
  return out.str();
}

}  // namespace

PlantResultFile plant_result_file(const PlantTuneOutcome& outcome, const std::string& command_line) {
  const PlantTuningProblem& problem = outcome.problem;
  const std::vector<SisoScenario>& scenarios = outcome.scenarios;
  const SisoOptions& options = outcome.options;
  const SisoControllerForm form = options.controller.form;
  const Bounds& bounds = outcome.bounds;
  const PlantConstraints& constraints = outcome.constraints;
  const RunOptions& run = outcome.run;
  const int threads = outcome.threads;
  const std::vector<RunResult>& results = outcome.results;
  const std::size_t best_run = outcome.best_run;
  const RunResult& result = results[best_run];
  const std::optional<PlantParetoProblem>& pareto = outcome.pareto;
  const std::optional<TrackingEffortObjectives>& objectives = outcome.objectives;
  const std::optional<FrequencySpecs>& specs = outcome.specs;
  const std::optional<PlantValidation>& validation = outcome.validation;
  const SisoController best{options.controller, result.best_point};
  const std::vector<SisoResult> runs = problem.simulate(result.best_point);
  const PlantLoopAnalysis loop =
      analyze_plant_loop(best, scenarios.front().plant.transfer, scenarios.front().timing.sample_time_s);
  std::vector<SisoRun> task_runs;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    task_runs.push_back({std::string(to_string(scenarios[i].task)), scenarios[i], runs[i]});
  }
  const bool feasible = specs ? result.best_cost < kSpecInfeasible : result.best_cost <= problem.ceiling();
  std::optional<FrequencySpecResiduals> residuals;
  if (specs) residuals = frequency_spec_residuals(best, scenarios.front().plant.transfer, *specs);
  const std::vector<std::string> hit = bounds_hit(result.best_point, bounds, form);

  nlohmann::json j = siso_metrics_file_json(best, options, task_runs);
  j["schema"] = kPlantTuneSchema;
  j["version"] = std::string(version());
  j["command"] = command_line;
  j["threads"] = threads;
  j["bounds"] = {{"lower", named(bounds.lower, form)}, {"upper", named(bounds.upper, form)}};
  j["max_sensitivity"] = constraints.max_sensitivity ? nlohmann::json(*constraints.max_sensitivity) : nlohmann::json();
  j["require_stable"] = constraints.require_stable;
  j["min_phase_margin_deg"] =
      constraints.min_phase_margin_deg ? nlohmann::json(*constraints.min_phase_margin_deg) : nlohmann::json();
  j["pareto"] = pareto ? pareto_json(*pareto, *objectives, form) : nlohmann::json();
  j["robust"] = validation ? robust_json(problem, result.best_point, *validation, scenarios.front().plant) : nlohmann::json();
  j["frequency_specs"] = specs ? frequency_specs_json(*specs, *residuals) : nlohmann::json();
  j["feasible"] = feasible;
  j["bounds_hit"] = hit;
  j["margins"] = plant_loop_analysis_to_json(loop);
  j["best_run"] = best_run;
  j["runs"] = nlohmann::json::array();
  for (const RunResult& r : results) {
    j["runs"].push_back({{"optimizer", r.optimizer},
                         {"seed", run.seed},
                         {"budget", run.budget},
                         {"evaluations", r.evaluations},
                         {"best_cost", r.best_cost},
                         {"gains", named(r.best_point, form)},
                         {"stop_reason", std::string(to_string(r.stop_reason))},
                         {"wall_seconds", r.wall_seconds}});
  }
  // The tables and what the gains cannot do: the terminal's text, and --markdown's.
  std::string tables = siso_metrics_table(best, options, task_runs) + "\n" + plant_loop_table(best, loop);
  if (pareto) tables += pareto_table(*pareto, *objectives, form);
  if (validation) tables += held_out_lines(*problem.robust(), *validation);
  if (specs) {
    std::ostringstream lines;
    lines << "Specifications: |ln|L(jwc)|| = " << std::abs(residuals->magnitude) << ", phase error "
          << residuals->phase_rad * 180 / 3.141592653589793 << " deg"
          << (specs->flat_phase ? ", phase slope " + std::to_string(residuals->slope_rad) + " rad per unit ln w" : "")
          << "\n";
    if (!feasible) lines << "Warning: the --noise-rejection / --disturbance-rejection bounds are not met.\n";
    if (result.best_cost > 1e-3) {
      lines << "Warning: the equalities are met only to " << result.best_cost
            << " (largest residual): these gains do not meet the specifications; widen --bounds, free a "
               "parameter or raise the budget.\n";
    }
    tables += lines.str();
  } else if (!feasible) {
    tables += "Warning: no candidate met the constraints (" + constraints_text(constraints) +
              "): these gains break them; widen --bounds or raise the budget.\n";
  }
  for (const std::string& h : hit) tables += "Warning: " + h + " (the optimum may lie outside the box: --bounds).\n";
  const std::string plant_line = "Plant: " + siso_plant_label(scenarios.front().plant) + "\n";
  return {std::move(j), std::move(tables), plant_line};
}

nlohmann::json frequency_specs_json(const FrequencySpecs& specs, const FrequencySpecResiduals& r) {
  const auto bound = [](const std::optional<FrequencyBound>& b) {
    return b ? nlohmann::json{{"omega_rad_s", b->omega_rad_s}, {"limit_db", b->limit_db}} : nlohmann::json();
  };
  return {{"crossover_rad_s", specs.crossover_rad_s},
          {"phase_margin_deg", specs.phase_margin_deg},
          {"flat_phase", specs.flat_phase},
          {"noise_rejection", bound(specs.noise_rejection)},
          {"disturbance_rejection", bound(specs.disturbance_rejection)},
          {"residuals", {{"log_magnitude", r.magnitude}, {"phase_rad", r.phase_rad}, {"phase_slope_rad", r.slope_rad},
                         {"noise_excess_db", r.noise_excess_db}, {"disturbance_excess_db", r.disturbance_excess_db}}},
          {"cost", frequency_spec_cost(r)}};
}

}  // namespace fopid
