// tune --plant: one optimiser's search of a plant controller's gains (tuning/plant_problem).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "frequency_spec_flags.hpp"
#include "mpi_startup.hpp"
#include "optimizer_list.hpp"
#include "output_plan.hpp"
#include "stop_signal.hpp"
#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/outputs/plant_result_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/plant_pareto_problem.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"

namespace fopid::cli {

namespace {

// The flags tune takes with --plant; any other given is refused (the robot's, and the tuning
// features not yet built for plants).
const std::vector<std::string>& plant_tune_flags() {
  static const std::vector<std::string> flags = {
      "--plant",  "--task",   "--horizon", "--sample-time", "--derivative-filter", "--controller", "--criterion",
      "--error-cap", "--budget", "--optimizer", "--seed", "--threads", "--out", "--bounds", "--fix",
      "--population", "--quiet", "--rank-timeout", "--max-sensitivity", "--require-stable", "--min-phase-margin", "--uncertainty",
      "--samples", "--risk", "--draw-seed", "--validate", "--initial", "--markdown", "--objectives", "--crossover",
      "--phase-margin", "--flat-phase", "--noise-rejection", "--disturbance-rejection"};
  return flags;
}

std::string flag_list() {
  std::string out;
  for (const std::string& flag : plant_tune_flags()) out += (out.empty() ? "" : ", ") + flag;
  return out;
}

// The constraints of --max-sensitivity, --require-stable and --min-phase-margin.
PlantConstraints plant_constraints(const TuneCommand& command) {
  PlantConstraints c;
  if (command.max_sensitivity_option->count() > 0) c.max_sensitivity = command.max_sensitivity;
  c.require_stable = command.require_stable;
  if (command.min_phase_margin_option->count() > 0) c.min_phase_margin_deg = command.min_phase_margin_deg;
  return c;
}

// --uncertainty with its --samples, --risk, --draw-seed and --validate; none without it (then
// each of those given is refused, as for the robot).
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

class StopObserver final : public RunObserver {
 public:
  explicit StopObserver(const StopOnSignal& stop) : stop_(stop) {}
  bool stop_requested() override { return stop_.requested(); }

 private:
  const StopOnSignal& stop_;
};

// --objectives with --plant: a criterion then effort; the criterion is the run's (a different
// --criterion is refused, as for the robot).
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

// Each run's one-line report; with several, the one whose optimum is the result marked.
std::string runs_text(const std::vector<RunResult>& results, std::size_t best_run) {
  std::string out;
  for (std::size_t i = 0; i < results.size(); ++i) {
    out += results[i].brief_report() + (results.size() > 1 && i == best_run ? "   <- the best: the result" : "") + "\n";
  }
  return out;
}

}  // namespace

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

int run_tune_plant(const TuneCommand& command, const std::string& command_line) {
  // Everything is checked before the search, and the file written after it.
  for (const CLI::Option* option : command.plant.command->get_options()) {
    const auto& allowed = plant_tune_flags();
    if (option->count() > 0 && option->get_name().rfind("--", 0) == 0 &&
        std::find(allowed.begin(), allowed.end(), option->get_name()) == allowed.end()) {
      throw InputError(option->get_name() + " = \"" + option->as<std::string>() +
                       "\": not used with --plant (tune --plant takes " + flag_list() + "); leave it out");
    }
  }
  const std::vector<SisoScenario> scenarios = command.plant.scenarios();
  SisoOptions options = command.plant.options(command.model);
  const std::optional<TrackingEffortObjectives> objectives = plant_objectives(command, options);
  const SisoControllerForm form = options.controller.form;
  const Bounds bounds = plant_bounds(plant_default_bounds(scenarios.front().plant.transfer, form), form, command.bounds,
                                     command.fix);
  RunOptions run;
  run.budget = command.budget;
  run.seed = command.seed;
  run.population = command.population;
  if (command.plant.command->get_option("--initial")->count() > 0) {
    run.initial = parse_siso_controller(command.initial, options.controller, "--initial").gains;
  }
  run.validate();
  // Every optimiser of the list runs the whole budget from the same seed and start; the best of
  // their optima (the first of equal ones) is the result.
  std::vector<std::unique_ptr<Optimizer>> optimizers;
  for (const std::string& name : optimizer_list(command.optimizer, {{"all", optimizer_names()}})) {
    optimizers.push_back(make_optimizer(name, "--optimizer"));
  }
  const int threads = resolve_thread_count(command.threads, "--threads");
  const PlantConstraints constraints = plant_constraints(command);
  const std::optional<FrequencySpecs> specs = frequency_specs_of(command);
  // The problem every MPI worker builds too, on this process's threads until every check is done.
  const std::unique_ptr<PlantTuningProblem> owned_problem = plant_tune_problem(command, nullptr);
  PlantTuningProblem& problem = *owned_problem;
  if (objectives && (constraints.any() || problem.robust() || optimizers.size() > 1)) {
    throw InputError("--objectives = \"" + command.objectives +
                     "\": with --plant a Pareto front takes one optimiser and neither constraints nor --uncertainty; "
                     "leave those out");
  }
  if (specs && (objectives || problem.robust() || constraints.any())) {
    std::ostringstream crossover;
    crossover << specs->crossover_rad_s;
    throw InputError("--crossover = " + crossover.str() +
                     ": a frequency-domain design takes neither --objectives, --uncertainty, --require-stable nor "
                     "--min-phase-margin; leave those out");
  }
  std::optional<PlantParetoProblem> pareto;
  if (objectives) pareto.emplace(problem, run.budget);
  std::optional<FrequencySpecProblem> spec_problem;
  if (specs) spec_problem.emplace(scenarios.front().plant.transfer, options.controller, *specs, bounds, run.budget);
  Problem& searched = pareto         ? static_cast<Problem&>(*pareto)
                      : spec_problem ? static_cast<Problem&>(*spec_problem)
                                     : problem;
  OutputPlan outputs;
  outputs.file("--out", command.out_file);
  if (!command.markdown_file.empty()) outputs.file("--markdown", command.markdown_file);
  outputs.input("--plant", command.plant.plant);
  outputs.check();
  // Under mpirun the workers' start-up messages are taken here (a rank that cannot build the
  // problem ends the job before any work), and the batches go over the ranks from now on.
  problem.set_evaluator(job_evaluator(threads, command.rank_timeout_s));

  const StopOnSignal stop;
  StopObserver observer(stop);
  std::vector<RunResult> results;
  for (const std::unique_ptr<Optimizer>& optimizer : optimizers) {
    searched.reset(run.budget);
    results.push_back(optimizer->run(searched, run, &observer));
    if (stop.requested()) {
      std::cerr << "fopid_tune: interrupted; nothing written\n";
      return kInterruptedStatus;
    }
  }
  std::size_t best_run = 0;
  for (std::size_t i = 1; i < results.size(); ++i) {
    if (results[i].best_cost < results[best_run].best_cost) best_run = i;
  }
  const RunResult& result = results[best_run];
  std::optional<PlantValidation> validation;
  if (problem.robust()) {
    validation = problem.validate(result.best_point, [&](std::size_t, std::size_t) { return !stop.requested(); });
    if (stop.requested()) {
      std::cerr << "fopid_tune: interrupted; nothing written\n";
      return kInterruptedStatus;
    }
  }
  const PlantResultFile file = plant_result_file({problem, scenarios, options, bounds, constraints, run, threads, results,
                                                  best_run, pareto, objectives, specs, validation},
                                                 command_line);
  const nlohmann::json& j = file.json;
  const std::string& tables = file.tables;
  const std::string& plant_line = file.plant_line;
  write_output(command.out_file, j.dump(2) + "\n", "--out");
  if (!command.markdown_file.empty()) {
    write_output(command.markdown_file, "# " + command_line + "\n\n" + plant_line + "\n" + tables, "--markdown");
  }
  if (command.quiet || outputs.uses_standard_output()) return 0;
  std::cout << plant_line << runs_text(results, best_run) << "\n" << tables;
  if (const std::string traffic = mpi_traffic_summary(); !traffic.empty()) std::cerr << traffic << "\n";
  return 0;
}

}  // namespace fopid::cli
