#include <algorithm>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "optimizer_list.hpp"
#include "stop_signal.hpp"
#include "flag_checks.hpp"
#include "flag_names.hpp"
#include "mpi_startup.hpp"
#include "output_plan.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/outputs/deployability_report.hpp"
#include "fopid/outputs/recorded_controller.hpp"
#include "fopid/outputs/result_file.hpp"
#include "program.hpp"
#include "progress_line.hpp"
#include "fopid/outputs/results.hpp"
#include "fopid/outputs/table1.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/fixed_parameters.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/optimizers/pagmo.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/run_observer.hpp"
#include "fopid/tuning/tuning.hpp"

namespace fopid::cli {

namespace {

// What `tune` watches its runs for: the progress line (unless --quiet), through the runs and the
// held-out validation, and Ctrl-C or SIGTERM as a stop request.
class TuneObserver final : public RunObserver {
 public:
  TuneObserver(bool quiet, const StopOnSignal& stop) : quiet_(quiet), stop_(stop) {}

  void run_started(const RunStart& start) override { optimizer_ = std::string(start.optimizer); }
  void batch_evaluated(const Progress& progress) override {
    if (!quiet_) line_.update(optimizer_, progress);
  }
  void validation_progress(std::size_t done, std::size_t total) override {
    if (!quiet_) line_.update_validation(done, total);
  }
  bool stop_requested() override { return stop_.requested(); }
  void finish() { line_.finish(); }

 private:
  bool quiet_;
  const StopOnSignal& stop_;
  std::string optimizer_;
  ProgressLine line_;
};

void warn(const std::string& message) { std::cerr << "fopid_tune: warning: " << message << "\n"; }

// The one line that tells a user of gains that are not deployable how to get gains that are.
std::string deployable_hint() {
  return "To tune gains that pass every check: add --deployable (the offset-point law, the default uncertainty "
         "set, these checks as constraints; docs/deploying.md).\n";
}

// A budget that only pays for the first batch searches nothing: the first generation of the EA
// and of pagmo's optimisers is their initial population (the initial point and random points),
// NLopt's first point the initial one. Random search has nothing else to do.
void warn_if_nothing_searched(const TuneJob& job) {
  const std::int64_t budget = job.run.budget;
  const std::vector<std::string>& pagmo = pagmo_optimizer_names();
  for (const std::string& name : job.optimizers) {
    if (name == "random") continue;
    const bool population_first =
        name == "ea" || std::find(pagmo.begin(), pagmo.end(), name) != pagmo.end();
    const std::int64_t first_batch =
        population_first ? make_optimizer(name)->population(job.run, job.bounds) : 1;
    if (budget > first_batch) continue;
    if (budget == 1) {
      warn("--budget = 1: " + name + " evaluates the initial point only and searches nothing");
    } else {
      warn("--budget = " + std::to_string(budget) + ": not above " + name + "'s initial population (" +
           std::to_string(first_batch) + "), so it evaluates that population only and searches " +
           "nothing (raise --budget above " + std::to_string(first_batch) + " or lower --population)");
    }
  }
}

void warn_if_best_diverges(const TuneJob& job, const TuneOutcome& outcome) {
  const OptimizerRun& best = outcome.runs[outcome.best_run];
  std::string diverged;
  for (std::size_t s = 0; s < best.scenarios.size() && s < job.scenarios.size(); ++s) {
    if (best.scenarios[s].metrics.diverged) diverged += (diverged.empty() ? "" : ", ") + job.scenarios[s].id;
  }
  if (diverged.empty()) return;
  char cost[32];
  std::snprintf(cost, sizeof cost, "%.6g", best.result.best_cost);
  warn("the best gains found (" + best.result.optimizer + ", cost " + cost + ") diverge on " + diverged +
       ", so they are no working controller (try other --bounds, a larger --budget or a larger "
       "--error-cap)");
}

// Every file and folder the run writes, and the files it reads, checked together.
OutputPlan output_plan(const TuneCommand& command) {
  OutputPlan plan;
  plan.file("--out", command.out_file);
  if (!command.markdown_file.empty()) plan.file("--markdown", command.markdown_file);
  if (!command.checkpoint_file.empty()) plan.file("--checkpoint", command.checkpoint_file, false);
  if (!command.export_file.empty()) plan.file("--export", command.export_file);
  if (!command.export_header_file.empty()) plan.file("--export-header", command.export_header_file);
  if (!command.plot_dir.empty()) plan.folder("--plot", command.plot_dir, /*create=*/false);  // drawn at the end
  plan.input("--resume", command.resume_file, "--checkpoint");
  plan.input("--robot", command.model.robot_file);
  plan.input("--initial", command.initial);
  plan.input("--uncertainty", command.model.uncertainty);
  for (const std::string& file : command.robust.validate_gains) plan.input("--validate-gains", file);
  for (const std::string& file : command.reference_gains) plan.input("--reference-gains", file);
  for (const std::string& file : scenario_files(command.model.scenario)) plan.input("--scenario", file);
  return plan;
}

}  // namespace

void add_tune_command(CLI::App& app, TuneCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "tune", "tune (Kp, Ki, Kd, a, b) by evolutionary search (the default command)");
  command.model.add_to(*sub);
  command.controller_option = sub->get_option("--controller");
  command.plant.add_to(*sub);
  sub->add_option("--budget", command.budget, "evaluations per optimiser run (exactly)")
      ->check(whole_number_of<std::int64_t>(whole_number_rule(1, kMaxBudget)))
      ->capture_default_str();
  sub->add_option("--optimizer", command.optimizer,
                  "ea, crs2, isres, esch, neldermead, sbplx, cmaes, xnes, pso, sade, de1220, gaco, "
                  "nsga2, random, or several in turn (ea,crs2); all (ea, crs2, isres, esch) or every (all of them)")
      ->capture_default_str();
  sub->add_option("--seed", command.seed, "random seed of every optimiser")
      ->check(unsigned_whole_number())
      ->capture_default_str();
  sub->add_option("--threads", command.threads, "threads for the simulations (0: all cores)")
      ->check(whole_number_of<int>(threads_rule()))
      ->capture_default_str();
  add_rank_timeout_flag(*sub, command.rank_timeout_s);
  sub->add_option("--out", command.out_file, "result JSON file (-: standard output, without Table 1)")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--markdown", command.markdown_file,
                  "also write Table 1 as Markdown to this file (-: standard output)")
      ->check(not_empty());
  sub->add_option("--bounds", command.bounds,
                  "change the box, e.g. Kp=0:30,a=0.5:1 (default: the paper's)")
      ->check(not_empty());
  sub->add_option("--checkpoint", command.checkpoint_file,
                  "save the job's state to this file after every EA generation (ea and all)")
      ->check(not_empty());
  sub->add_option("--resume", command.resume_file,
                  "go on from this checkpoint; the other flags must describe the same job")
      ->check(not_empty());
  sub->add_option("--initial", command.initial,
                  "initial gains: initial (the paper's 1,1,1,0.7,0.1), paper, Kp=..,.. or a JSON file")
      ->capture_default_str();
  sub->add_option("--population", command.population, "population size (0: the optimiser's default)")
      ->check(whole_number_of<int>(population_rule()))
      ->capture_default_str();
  sub->add_option("--fix", command.fix,
                  "hold parameters at values, e.g. a=1,b=1 (integer PID) or Ki=0,a=1 (PD^b); each inside --bounds")
      ->check(not_empty());
  sub->add_option("--objectives", command.objectives,
                  "tune a Pareto front of two objectives, a criterion then effort (iae,effort; "
                  "with --optimizer nsga2, or ea,nsga2 to start it from the EA's best tracking): the result's pareto")
      ->check(not_empty());
  sub->add_option("--reference-gains", command.reference_gains,
                  "also place these gains beside the front: a result file of tune (its "
                  "table1.optimal) or a gains file; repeatable (with --objectives)")
      ->check(not_empty());
  sub->add_flag("--quiet", command.quiet, "no progress line on stderr");
  command.robust.add_to(*sub, /*validation=*/true, /*draw_seed=*/true);
  command.require_stable_option =
      sub->add_flag("--require-stable", command.require_stable,
                    "every scenario's long-horizon probe must be stable (a probe per candidate: slow)");
  command.min_phase_margin_option =
      sub->add_option("--min-phase-margin", command.min_phase_margin_deg,
                      "smallest discrete phase margin in degrees, in (0, 90]")
          ->check(finite_number());
  command.max_sensitivity_option =
      sub->add_option("--max-sensitivity", command.max_sensitivity, "largest discrete Ms, in (1, 1000]")
          ->check(finite_number());
  command.spec_options = {
      sub->add_option("--crossover", command.crossover_rad_s,
                      "with --plant: design for this gain crossover ωc in rad/s (|L(jωc)| = 1) instead of a "
                      "criterion; needs --phase-margin (docs/benchmarks.md)")
          ->check(finite_number()),
      sub->add_option("--phase-margin", command.spec_phase_margin_deg,
                      "with --crossover: the phase margin at ωc in degrees, in (0, 180)")
          ->check(finite_number()),
      sub->add_flag("--flat-phase", command.flat_phase,
                    "with --crossover: a flat phase at ωc (d∠L/d ln ω = 0, iso-damping)"),
      sub->add_option("--noise-rejection", command.noise_rejection,
                      "with --crossover: W:A_dB, |T(jW)| <= A dB"),
      sub->add_option("--disturbance-rejection", command.disturbance_rejection,
                      "with --crossover: W:B_dB, |S(jW)| <= B dB")};
  command.probe_horizon_option =
      sub->add_option("--probe-horizon", command.probe_horizon_s,
                      "--require-stable: seconds of each probe, in [100, 100000] (--deployable: 1000)")
          ->check(finite_number())
          ->capture_default_str();
  command.max_torque_option =
      sub->add_option("--max-torque", command.max_torque_N_m,
                      "largest wheel torque (N m) the gains may demand once each run has settled (after the "
                      "verdict's settle_time_s), on the runs as tuned")
          ->check(finite_number());
  command.max_steady_error_option =
      sub->add_option("--max-steady-error", command.max_steady_error_m,
                      "largest position error (m) of each run after its settle time, on the runs as tuned")
          ->check(finite_number());
  sub->add_flag("--deployable", command.deployable,
                "tune gains to deploy: the offset-point law, the default uncertainty set with held-out validation, "
                "the robot's torque limit, and the deployability verdict's checks as constraints (docs/deploying.md)");
  command.verdict.add_to(*sub);
  add_tune_output_flags(*sub, command);
}

int run_tune(const TuneCommand& command, const std::string& command_line) {
  command.plant.check_mode(command.model, {});
  if (command.plant.given()) return run_tune_plant(command, command_line);
  for (const CLI::Option* option : command.spec_options) {
    if (option->count() > 0) {
      throw InputError(option->get_name() + ": a frequency-domain specification of a plant's loop, only used with "
                       "--plant; give --plant too, or leave it out");
    }
  }
  TuneJob job;
  job.scenarios = command.model.scenarios();
  job.simulation = command.model.sim_options(job.scenarios);
  if (!command.bounds.empty()) job.bounds.apply_overrides(command.bounds, "--bounds");
  job.run.budget = command.budget;
  job.run.seed = command.seed;
  job.run.population = command.population;
  // A fixed parameter's box collapses to its value (fixed_parameters.hpp says why), and the
  // initial point takes the value.
  const FixedParameters fixed = parse_fixed_parameters(command.fix, "--fix");
  fixed.apply_to_bounds(job.bounds, "--fix");
  job.run.initial =
      fixed.apply_to_point(parse_gains(command.initial, "--initial", paper_gains_names()).to_vector());
  job.optimizers =
      optimizer_list(command.optimizer, {{"all", classic_optimizer_names()}, {"every", optimizer_names()}});
  job.threads = command.threads;  // 0: all cores
  job.constraints.require_stable = command.require_stable;
  if (command.min_phase_margin_option->count() > 0) job.constraints.min_phase_margin_deg = command.min_phase_margin_deg;
  if (command.max_sensitivity_option->count() > 0) job.constraints.max_sensitivity = command.max_sensitivity;
  job.constraints.probe_horizon_s = command.probe_horizon_s;
  if (command.max_torque_option->count() > 0) job.constraints.max_torque_N_m = command.max_torque_N_m;
  if (command.max_steady_error_option->count() > 0) job.constraints.max_steady_error_m = command.max_steady_error_m;
  if (command.probe_horizon_option->count() > 0 && !command.require_stable && !command.deployable) {
    throw InputError("--probe-horizon = " + command.probe_horizon_option->as<std::string>() +
                     ": only used with --require-stable or --deployable (it sets the probes' horizon); give one of "
                     "them too, or leave it out");
  }
  job.deployment = command.verdict.deployment();
  job.constraints.settle_time_s = job.deployment.settle_time_s;
  job.checkpoint_file = command.checkpoint_file;
  job.robust = command.robust.settings(deployable_uncertainty(command, job.scenarios));
  apply_deployable_preset(command, job);
  for (const std::string& file : command.robust.validate_gains) {
    // A file that records its controller (a result, a metrics or an exported gains file) is
    // validated under the law it was tuned with; plain gains under the job's.
    const RecordedController recorded = read_recorded_controller(file, "--validate-gains");
    check_simulation_gains(recorded.gains, "--validate-gains " + file);
    std::optional<ControllerSettings> law;
    if (recorded.spec) law = recorded.spec->options.controller;
    job.validate_gains.push_back({file, recorded.gains, law});
  }
  if (!command.objectives.empty()) {
    const TrackingEffortObjectives objectives = parse_objectives(command.objectives, "--objectives");
    const std::string criterion(to_string(objectives.criterion));
    if (command.model.criterion_option->count() > 0 && command.model.criterion != criterion) {
      throw InputError("--objectives = \"" + command.objectives + "\": its tracking objective " + criterion +
                       " differs from --criterion = " + command.model.criterion +
                       " (name the criterion once, in --objectives)");
    }
    job.simulation.criterion = objectives.criterion;
    job.objectives = objectives;
  }
  if (command.objectives.empty() && !command.reference_gains.empty()) {
    throw InputError("--reference-gains = \"" + command.reference_gains.front() +
                     "\": only used with --objectives (it places gains beside the Pareto front); give "
                     "--objectives too, or leave it out");
  }
  for (const std::string& file : command.reference_gains) {
    const Gains gains = parse_gains(file, "--reference-gains", {});
    check_simulation_gains(gains, "--reference-gains " + file);
    job.reference_gains.push_back({file, gains});
  }
  Checkpoint resumed;
  if (!command.resume_file.empty()) {
    resumed = load_checkpoint(command.resume_file);
    job.resume_from = &resumed;
    job.resume_file = command.resume_file;
  }
  job.validate();
  if (job.resume_from != nullptr) check_checkpoint_fits(resumed, job, job.resume_file);
  // Fail on a bad output before the long work, not after it.
  // The checks that create nothing first, so that a refused run leaves no new folder either.
  check_tune_outputs(command, job.scenarios, job.simulation);
  const OutputPlan outputs = output_plan(command);
  outputs.check();
  // Under mpirun the workers' start-up messages are taken here: a rank that cannot build the
  // problem ends the job before any work.
  job.evaluator = job_evaluator(command.threads, command.rank_timeout_s);
  if (checks_only()) return 0;
  warn_if_nothing_searched(job);

  // Ctrl-C or SIGTERM (SIGUSR1 under mpirun: mpirun passes it on to every rank and otherwise
  // leaves the job alone, where Ctrl-C makes it kill the ranks a second after SIGTERM) stops the
  // search after its batch, the validation after its chunk of draws, and the figures; what is
  // complete is written.
  const StopOnSignal stop;
  TuneObserver observer(command.quiet, stop);
  job.observer = &observer;
  job.warn = [&observer](const std::string& message) {
    observer.finish();
    warn(one_line(in_flag_names(message)));
  };
  const TuneOutcome outcome = run_tune_job(job);
  observer.finish();

  if (outcome.runs.empty()) {
    std::cerr << "fopid_tune: interrupted before any evaluation; nothing written\n";
    return kInterruptedStatus;
  }
  const nlohmann::json result = tune_result_json(job, outcome, command_line);
  // Table 1 and the verdict say what the file says (interruption, divergence, feasibility).
  const ResultFile recorded = result_file_from_json(result, "the run");
  const std::string table = tune_markdown(recorded);
  // The way out for gains that are not deployable, unless they were tuned for it already.
  const std::optional<Deployability> verdict = result_verdict(recorded);
  const bool hint = !command.deployable && verdict && !verdict->deployable;
  // Table 1 and the verdict first, so that a result that cannot be written is at least on the screen.
  if (!outputs.uses_standard_output()) {
    std::cout << table << "\n" << result_verdict_text(recorded) << (hint ? deployable_hint() : "") << std::flush;
  }
  const bool written = write_output(command.out_file, result.dump(2) + "\n", "--out");
  if (!command.markdown_file.empty()) {
    write_output(command.markdown_file,
                 table + "\n" + result_verdict_markdown(recorded) + (hint ? "\n" + deployable_hint() : ""),
                 "--markdown");
  }
  if (!command.quiet) {
    for (const OptimizerRun& run : outcome.runs) std::cerr << run.result.brief_report() << "\n";
    if (const std::string traffic = mpi_traffic_summary(); !traffic.empty()) std::cerr << traffic << "\n";
    if (command.out_file != "-" && written) std::cerr << "wrote " << command.out_file << "\n";
  }
  warn_if_best_diverges(job, outcome);
  const bool figures_drawn = write_tune_outputs(command, result);
  return outcome.interrupted || !figures_drawn ? kInterruptedStatus : 0;
}

}  // namespace fopid::cli
