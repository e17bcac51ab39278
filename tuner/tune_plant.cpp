// tune --plant: one optimiser's search of a plant controller's gains (tuning/plant_problem).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "flag_names.hpp"
#include "frequency_spec_flags.hpp"
#include "mpi_startup.hpp"
#include "optimizer_list.hpp"
#include "output_plan.hpp"
#include "stop_signal.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/engine/batch_evaluator.hpp"
#include "fopid/outputs/plant_record.hpp"
#include "fopid/outputs/plant_result_file.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/input_file.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/checkpoint_writer.hpp"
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
      "--phase-margin", "--flat-phase", "--noise-rejection", "--disturbance-rejection", "--checkpoint", "--resume",
      "--validate-gains"};
  return flags;
}

// The constraints of --max-sensitivity, --require-stable and --min-phase-margin.
PlantConstraints plant_constraints(const TuneCommand& command) {
  PlantConstraints c;
  if (command.max_sensitivity_option->count() > 0) c.max_sensitivity = command.max_sensitivity;
  c.require_stable = command.require_stable;
  if (command.min_phase_margin_option->count() > 0) c.min_phase_margin_deg = command.min_phase_margin_deg;
  return c;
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

// --validate-gains with --plant: each a text of the run's form (Kp=..,…, or the five values) or a
// file that records a plant's gains (a result of tune --plant, a metrics file of simulate --plant)
// of the run's form.
std::vector<std::pair<std::string, ParameterVector>> validation_gain_sets(const TuneCommand& command,
                                                                          const SisoControllerSpec& spec) {
  std::vector<std::pair<std::string, ParameterVector>> sets;
  for (const std::string& text : command.robust.validate_gains) {
    if (text.find('=') != std::string::npos || text.find(',') != std::string::npos) {
      sets.emplace_back(text, parse_siso_controller(text, spec, "--validate-gains").gains);
      continue;
    }
    const PlantRecord record = plant_record_of_json(read_json_file(text), text);
    if (record.controller.spec.form != spec.form) {
      throw InputError("--validate-gains = \"" + text + "\": gains of " + std::string(to_string(record.controller.spec.form)) +
                       ", not of this run's " + std::string(to_string(spec.form)) + " (--controller)");
    }
    sets.emplace_back(text, record.controller.gains);
  }
  return sets;
}

// The result's "validation_gains": each set's held-out judgement on the optimum's draws.
nlohmann::json validation_gains_json(const std::vector<std::pair<std::string, ParameterVector>>& sets,
                                     const std::vector<PlantValidation>& scored, const SisoControllerSpec& spec) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < scored.size(); ++i) {
    const PlantValidation& v = scored[i];
    out.push_back({{"label", sets[i].first},
                   {"gains", siso_gains_json(SisoController{spec, sets[i].second})},
                   {"draws", v.costs.size()},
                   {"mean", v.summary.mean},
                   {"p50", v.summary.p50},
                   {"p90", v.summary.p90},
                   {"cvar90", v.summary.cvar90},
                   {"worst", v.summary.worst},
                   {"worst_draw", v.worst_draw},
                   {"diverged_fraction", v.diverged_fraction},
                   {"costs", v.costs}});
  }
  return out;
}

std::string validation_gains_lines(const std::vector<std::pair<std::string, ParameterVector>>& sets,
                                   const std::vector<PlantValidation>& scored) {
  std::ostringstream out;
  for (std::size_t i = 0; i < scored.size(); ++i) {
    const PlantValidation& v = scored[i];
    out << "Held-out, --validate-gains " << sets[i].first << ": mean " << v.summary.mean << ", p90 " << v.summary.p90
        << ", CVaR90 " << v.summary.cvar90 << ", worst " << v.summary.worst << " (draw " << v.worst_draw << ")"
        << (v.diverged_fraction > 0 ? ", diverged on " + std::to_string(100 * v.diverged_fraction) + " % of the draws" : "")
        << "\n";
  }
  return out.str();
}

// The specifications as the result records them, without the residuals (the result's): what a
// checkpoint's job holds of them.
nlohmann::json spec_identity_json(const FrequencySpecs& specs) {
  nlohmann::json j = frequency_specs_json(specs, FrequencySpecResiduals{});
  j.erase("residuals");
  j.erase("cost");
  return j;
}

// --checkpoint and --resume with --plant: refused for what the checkpoint cannot hold (a Pareto
// front's archive, NLopt's or pagmo's state alone).
void check_plant_checkpoint_flags(const TuneCommand& command, const std::vector<std::string>& names) {
  if (command.checkpoint_file.empty() && command.resume_file.empty()) return;
  const std::string flag = command.resume_file.empty() ? "--checkpoint" : "--resume";
  if (!command.objectives.empty()) {
    throw InputError(flag + " with --objectives = " + command.objectives +
                     ": a Pareto front's archive is not in the checkpoint; leave one of them out");
  }
  check_checkpointable(names, !command.resume_file.empty());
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
                                              plant_constraints(command),
                                              plant_robust_settings(command.plant, command.model.uncertainty, command.robust,
                                                                    command.seed, scenarios.front()),
                                              evaluator);
}

int run_tune_plant(const TuneCommand& command, const std::string& command_line) {
  // Everything is checked before the search, and the file written after it.
  refuse_flags_outside(*command.plant.command, plant_tune_flags(), "tune");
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
  const std::vector<std::string> names = optimizer_list(command.optimizer, {{"all", optimizer_names()}});
  std::vector<std::unique_ptr<Optimizer>> optimizers;
  for (const std::string& name : names) optimizers.push_back(make_optimizer(name, "--optimizer"));
  const int threads = resolve_thread_count(command.threads, "--threads");
  const PlantConstraints constraints = plant_constraints(command);
  const std::optional<FrequencySpecs> specs = frequency_specs_of(command);
  // The result records the optimum's loop analysis: a plant it cannot analyse is refused now, not
  // after the search.
  check_plant_analysable(scenarios.front().plant.transfer, scenarios.front().timing.sample_time_s);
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
  check_plant_checkpoint_flags(command, names);
  const std::vector<std::pair<std::string, ParameterVector>> gain_sets = validation_gain_sets(command, options.controller);
  if (!gain_sets.empty() && problem.robust()->validation_draws == 0) {
    throw InputError("--validate-gains = \"" + gain_sets.front().first +
                     "\": with --validate 0 there are no held-out draws to score it on");
  }
  const nlohmann::json identity =
      plant_job_identity_json(scenarios, options, bounds, run, names, constraints, problem.robust(),
                              specs ? spec_identity_json(*specs) : nlohmann::json());
  Checkpoint resumed;
  if (!command.resume_file.empty()) {
    resumed = load_checkpoint(command.resume_file);
    check_checkpoint_fits(resumed, identity, names, run, bounds, command.resume_file);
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
  if (!command.checkpoint_file.empty()) outputs.file("--checkpoint", command.checkpoint_file, false);
  outputs.input("--plant", command.plant.plant);
  outputs.input("--resume", command.resume_file, "--checkpoint");
  outputs.check();
  // Under mpirun the workers' start-up messages are taken here (a rank that cannot build the
  // problem ends the job before any work), and the batches go over the ranks from now on.
  problem.set_evaluator(job_evaluator(threads, command.rank_timeout_s));

  const StopOnSignal stop;
  StopObserver observer(stop);
  // The runs a checkpoint finished are taken as they are; the EA run it holds in progress goes on
  // from its state (checkpoint.hpp); the checkpoint is written after every generation and run.
  std::vector<RunResult> results = resumed.completed;
  std::optional<CheckpointWriter> checkpoints;
  if (!command.checkpoint_file.empty()) {
    checkpoints.emplace(command.checkpoint_file, identity, results, [](const std::string& message) {
      std::cerr << "fopid_tune: warning: " << one_line(in_flag_names(message)) << "\n";
    });
  }
  ObserverList observers{&observer, checkpoints ? &*checkpoints : nullptr};
  for (std::size_t index = results.size(); index < optimizers.size(); ++index) {
    searched.reset(run.budget);
    if (index == resumed.completed.size() && resumed.current) {
      const EaCheckpoint& saved = *resumed.current;
      results.push_back(optimizers[index]->resume(searched, run, saved.state,
                                                  {saved.problem, saved.generations, saved.wall_seconds}, &observers));
    } else {
      results.push_back(optimizers[index]->run(searched, run, &observers));
    }
    if (stop.requested()) {
      std::cerr << "fopid_tune: interrupted; nothing written"
                << (checkpoints ? " (the checkpoint " + command.checkpoint_file + " holds the run so far: --resume it)" : "")
                << "\n";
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
  std::vector<PlantValidation> gain_set_validations;
  for (const auto& set : gain_sets) {
    gain_set_validations.push_back(problem.validate(set.second, [&](std::size_t, std::size_t) { return !stop.requested(); }));
    if (stop.requested()) {
      std::cerr << "fopid_tune: interrupted; nothing written\n";
      return kInterruptedStatus;
    }
  }
  const PlantResultFile file = plant_result_file({problem, scenarios, options, bounds, constraints, run, threads, results,
                                                  best_run, pareto, objectives, specs, validation},
                                                 command_line);
  nlohmann::json j = file.json;
  std::string tables = file.tables;
  if (!gain_sets.empty()) {
    j["robust"]["validation_gains"] = validation_gains_json(gain_sets, gain_set_validations, options.controller);
    tables += validation_gains_lines(gain_sets, gain_set_validations);
  }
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
