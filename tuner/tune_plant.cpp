// tune --plant: one optimiser's search of a plant controller's gains (tuning/plant_problem).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "frequency_spec_flags.hpp"
#include "output_plan.hpp"
#include "stop_signal.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#include "fopid/tuning/batch_evaluator.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/plant_problem.hpp"

namespace fopid::cli {

namespace {

// The flags tune takes with --plant; any other given is refused (the robot's, and the tuning
// features not yet built for plants).
const std::vector<std::string>& plant_tune_flags() {
  static const std::vector<std::string> flags = {
      "--plant",  "--task",   "--horizon", "--sample-time", "--derivative-filter", "--controller", "--criterion",
      "--error-cap", "--budget", "--optimizer", "--seed", "--threads", "--out", "--bounds", "--fix",
      "--population", "--quiet", "--max-sensitivity", "--crossover", "--phase-margin", "--flat-phase",
      "--noise-rejection", "--disturbance-rejection"};
  return flags;
}

class StopObserver final : public RunObserver {
 public:
  explicit StopObserver(const StopOnSignal& stop) : stop_(stop) {}
  bool stop_requested() override { return stop_.requested(); }

 private:
  const StopOnSignal& stop_;
};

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

}  // namespace

int run_tune_plant(const TuneCommand& command, const std::string& command_line) {
  // Everything is checked before the search, and the file written after it.
  for (const CLI::Option* option : command.plant.command->get_options()) {
    const auto& allowed = plant_tune_flags();
    if (option->count() > 0 && option->get_name().rfind("--", 0) == 0 &&
        std::find(allowed.begin(), allowed.end(), option->get_name()) == allowed.end()) {
      throw InputError(option->get_name() + " = \"" + option->as<std::string>() +
                       "\": not used with --plant (tune --plant takes --task, --horizon, --sample-time, --controller, "
                       "--derivative-filter, --criterion, --error-cap, --budget, --optimizer, --seed, --threads, --out, "
                       "--bounds, --fix, --population, --quiet, --max-sensitivity, --crossover, --phase-margin, "
                       "--flat-phase, --noise-rejection, --disturbance-rejection); leave it out");
    }
  }
  const std::vector<SisoScenario> scenarios = command.plant.scenarios();
  const SisoOptions options = command.plant.options(command.model);
  const SisoControllerForm form = options.controller.form;
  const Bounds bounds = plant_bounds(plant_default_bounds(scenarios.front().plant.transfer, form), form, command.bounds,
                                     command.fix);
  RunOptions run;
  run.budget = command.budget;
  run.seed = command.seed;
  run.population = command.population;
  run.validate();
  const std::unique_ptr<Optimizer> optimizer = make_optimizer(command.optimizer, "--optimizer");
  const int threads = resolve_thread_count(command.threads, "--threads");
  std::optional<double> max_sensitivity;
  if (command.max_sensitivity_option->count() > 0) max_sensitivity = command.max_sensitivity;
  const std::optional<FrequencySpecs> specs = frequency_specs_of(command);
  PlantTuningProblem problem(scenarios, options, bounds, run.budget, threads, max_sensitivity);
  std::optional<FrequencySpecProblem> spec_problem;
  if (specs) spec_problem.emplace(scenarios.front().plant.transfer, options.controller, *specs, bounds, run.budget);
  OutputPlan outputs;
  outputs.file("--out", command.out_file);
  outputs.input("--plant", command.plant.plant);
  outputs.check();

  const StopOnSignal stop;
  StopObserver observer(stop);
  const RunResult result =
      spec_problem ? optimizer->run(*spec_problem, run, &observer) : optimizer->run(problem, run, &observer);
  if (stop.requested()) {
    std::cerr << "fopid_tune: interrupted; nothing written\n";
    return kInterruptedStatus;
  }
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
  j["max_sensitivity"] = max_sensitivity ? nlohmann::json(*max_sensitivity) : nlohmann::json();
  j["feasible"] = feasible;
  j["frequency_specs"] = specs ? frequency_specs_json(*specs, *residuals) : nlohmann::json();
  j["bounds_hit"] = hit;
  j["margins"] = plant_loop_analysis_to_json(loop);
  j["runs"] = nlohmann::json::array({{{"optimizer", result.optimizer},
                                      {"seed", run.seed},
                                      {"budget", run.budget},
                                      {"evaluations", result.evaluations},
                                      {"best_cost", result.best_cost},
                                      {"stop_reason", std::string(to_string(result.stop_reason))},
                                      {"wall_seconds", result.wall_seconds}}});
  write_output(command.out_file, j.dump(2) + "\n", "--out");
  if (command.quiet || outputs.uses_standard_output()) return 0;
  std::cout << "Plant: " << plant_label(scenarios.front().plant) << "\n"
            << result.brief_report() << "\n\n"
            << siso_metrics_table(best, options, task_runs) << "\n"
            << plant_loop_table(best, loop);
  if (specs) {
    std::cout << "Specifications: |ln|L(jwc)|| = " << std::abs(residuals->magnitude) << ", phase error "
              << residuals->phase_rad * 180 / 3.141592653589793 << " deg"
              << (specs->flat_phase ? ", phase slope " + std::to_string(residuals->slope_rad) + " rad per unit ln w" : "")
              << "\n";
    if (!feasible) std::cout << "Warning: the --noise-rejection / --disturbance-rejection bounds are not met.\n";
    if (result.best_cost > 1e-3) {
      std::cout << "Warning: the equalities are met only to " << result.best_cost
                << " (largest residual): these gains do not meet the specifications; widen --bounds, free a "
                   "parameter or raise the budget.\n";
    }
  } else if (!feasible) {
    std::cout << "Warning: no candidate met --max-sensitivity " << *max_sensitivity
              << " (with a stable loop): these gains break it; widen --bounds or raise the budget.\n";
  }
  for (const std::string& h : hit) std::cout << "Warning: " << h << " (the optimum may lie outside the box: --bounds).\n";
  return 0;
}

}  // namespace fopid::cli
