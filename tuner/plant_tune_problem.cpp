// The problem tune --plant searches, built from its flags: by rank 0, and by every MPI worker, so
// that a worker's problem rebuilds rank 0's batches (tuning/plant_problem.hpp).
#include <optional>

#include "commands.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"

namespace fopid::cli {

PlantConstraints plant_constraints(const TuneCommand& command) {
  PlantConstraints c;
  if (command.max_sensitivity_option->count() > 0) c.max_sensitivity = command.max_sensitivity;
  c.require_stable = command.require_stable;
  if (command.min_phase_margin_option->count() > 0) c.min_phase_margin_deg = command.min_phase_margin_deg;
  return c;
}

std::optional<PlantRobustSettings> plant_robust(const TuneCommand& command, const SisoScenario& nominal) {
  const std::string& text = command.model.uncertainty;
  if (text.empty() || text == "none") {
    command.robust.settings(std::nullopt);  // refuses a robust flag given without --uncertainty
    return std::nullopt;
  }
  PlantRobustSettings r;
  r.uncertainty = parse_plant_uncertainty(text, nominal.plant.transfer, "--uncertainty");
  const CLI::App& app = *command.plant.command;
  r.grid.horizon_s = app.get_option("--horizon")->count() > 0
                         ? command.plant.horizon_s
                         : kDefaultHorizonTimeScales * plant_time_scale_s(nominal.plant.transfer);
  if (app.get_option("--sample-time")->count() > 0) r.grid.sample_time_s = command.plant.sample_time_s;
  r.samples = command.robust.samples;
  r.risk = parse_risk(command.robust.risk, "--risk");
  r.validation_draws = command.robust.validate;
  const bool seeded = command.robust.draw_seed_option != nullptr && command.robust.draw_seed_option->count() > 0;
  r.draw_seed = seeded ? command.robust.draw_seed : command.seed;
  r.validate();
  return r;
}

std::optional<TrackingEffortObjectives> plant_objectives(const TuneCommand& command, SisoOptions& options) {
  if (command.objectives.empty()) return std::nullopt;
  const TrackingEffortObjectives objectives = parse_objectives(command.objectives, "--objectives");
  if (command.model.given("--criterion") && objectives.criterion != options.criterion) {
    throw InputError("--objectives = \"" + command.objectives + "\": its tracking objective " +
                     std::string(to_string(objectives.criterion)) + " is not --criterion " + command.model.criterion +
                     " (name the criterion once, in --objectives)");
  }
  options.criterion = objectives.criterion;
  return objectives;
}

std::unique_ptr<PlantTuningProblem> plant_tune_problem(const TuneCommand& command, BatchEvaluator* evaluator) {
  const std::vector<SisoScenario> scenarios = command.plant.scenarios();
  SisoOptions options = command.plant.options(command.model);
  plant_objectives(command, options);  // a Pareto front's criterion is the run's
  const SisoControllerForm form = options.controller.form;
  const Bounds bounds = plant_bounds(plant_default_bounds(scenarios.front().plant.transfer, form), form, command.bounds,
                                     command.fix);
  return std::make_unique<PlantTuningProblem>(scenarios, options, bounds, command.budget,
                                              resolve_thread_count(command.threads, "--threads"),
                                              plant_constraints(command), plant_robust(command, scenarios.front()),
                                              evaluator);
}

}  // namespace fopid::cli
