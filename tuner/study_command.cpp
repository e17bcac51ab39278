// `fopid_tune study`: K seeds of several optimisers (and controller variants) on one problem,
// with COCO's statistics, the IOHanalyzer CSV and the study figures.
#include <chrono>
#include <iostream>
#include <mutex>

#include "commands.hpp"
#include "optimizer_list.hpp"
#include "flag_checks.hpp"
#include "mpi_startup.hpp"
#include "interruptible_figures.hpp"
#include "output_plan.hpp"
#include "program.hpp"
#include "stop_signal.hpp"
#include "fopid/outputs/iohanalyzer_csv.hpp"
#include "fopid/outputs/study_figures.hpp"
#include "fopid/outputs/study_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/study.hpp"

namespace fopid::cli {

namespace {

// A line per finished run (unless --quiet), and Ctrl-C or SIGTERM as a stop request. The job
// serialises the calls (study.hpp).
class StudyObserver final : public RunObserver {
 public:
  StudyObserver(bool quiet, std::int64_t planned, const StopOnSignal& stop)
      : quiet_(quiet), planned_(planned), stop_(stop) {}

  void run_finished(const RunResult& result) override {
    if (result.stop_reason == StopReason::interrupted) return;
    ++finished_;
    if (quiet_) return;
    std::cerr << "[study] " << finished_ << "/" << planned_ << " runs  " << result.brief_report() << "\n";
  }
  bool stop_requested() override { return stop_.requested(); }

 private:
  bool quiet_;
  std::int64_t planned_;
  std::int64_t finished_ = 0;
  const StopOnSignal& stop_;
};

std::string function_id(const std::vector<Scenario>& scenarios, const SimOptions& options) {
  std::string id = "fopid_tune_" + std::string(to_string(options.criterion));
  for (const Scenario& s : scenarios) id += "_" + s.id;
  return id;
}

// The IOHanalyzer function id of a plant study: the criterion and the tasks.
std::string plant_function_id(const PlantStudy& plant) {
  std::string id = "fopid_tune_plant_" + std::string(to_string(plant.options.criterion));
  for (const SisoScenario& s : plant.scenarios) id += "_" + std::string(to_string(s.task));
  return id;
}

// The flags study takes with --plant; any other given is refused (the robot's).
const std::vector<std::string>& plant_study_flags() {
  static const std::vector<std::string> flags = {
      "--plant", "--task", "--horizon", "--sample-time", "--controller", "--derivative-filter", "--criterion",
      "--error-cap", "--optimizer", "--seeds", "--seed-base", "--budget", "--threads", "--rank-timeout", "--bounds",
      "--initial", "--population", "--fix", "--variants", "--uncertainty", "--samples", "--risk", "--draw-seed",
      "--max-sensitivity", "--require-stable", "--min-phase-margin", "--best-known", "--out", "--csv", "--plot",
      "--gnuplot", "--quiet"};
  return flags;
}

// study --plant: the runs of tune --plant (its box, start, constraints and training draws).
StudyJob plant_study_job(const StudyCommand& command) {
  refuse_flags_outside(*command.plant.command, plant_study_flags(), "study");
  command.plant.check_mode(command.model, {});
  StudyJob job;
  PlantStudy plant;
  plant.scenarios = command.plant.scenarios();
  plant.options = command.plant.options(command.model);
  const SisoControllerForm form = plant.options.controller.form;
  job.bounds = plant_bounds(plant_default_bounds(plant.scenarios.front().plant.transfer, form), form, command.bounds,
                            command.fix);
  plant.fixed = command.fix;
  if (command.constraint_options[0]->count() > 0) plant.constraints.max_sensitivity = command.max_sensitivity;
  plant.constraints.require_stable = command.require_stable;
  if (command.constraint_options[2]->count() > 0) plant.constraints.min_phase_margin_deg = command.min_phase_margin_deg;
  plant.robust = plant_robust_settings(command.plant, command.model.uncertainty, command.robust, command.seed_base,
                                       plant.scenarios.front());
  job.run.budget = command.budget;
  job.run.population = command.population;
  job.run.initial.reset();  // tune --plant's start: the optimiser's own, unless --initial
  if (command.plant.command->get_option("--initial")->count() > 0) {
    job.run.initial = parse_siso_controller(command.initial, plant.options.controller, "--initial").gains;
  }
  job.plant = std::move(plant);
  job.optimizers = optimizer_list(command.optimizer, {{"all", optimizer_names()}});
  if (!command.variants.empty()) job.variants = parse_study_variants(command.variants, "--variants");
  job.seed_base = command.seed_base;
  job.seeds = command.seeds;
  job.threads = command.threads;
  job.validate();
  return job;
}

OutputPlan output_plan(const StudyCommand& command) {
  OutputPlan plan;
  plan.file("--out", command.out_file);
  if (!command.csv_file.empty()) plan.file("--csv", command.csv_file);
  if (!command.plot_dir.empty()) plan.folder("--plot", command.plot_dir, /*create=*/false);
  plan.input("--robot", command.model.robot_file);
  plan.input("--initial", command.initial);
  plan.input("--uncertainty", command.model.uncertainty);
  plan.input("--plant", command.plant.plant);
  for (const std::string& file : scenario_files(command.model.scenario)) plan.input("--scenario", file);
  return plan;
}

}  // namespace

void add_study_command(CLI::App& app, StudyCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "study", "compare optimisers (and controller structures) over K seeds each: ERT with bootstrap "
               "intervals, fixed-budget quartiles, win rates, rank-sum tests, ECDF; study JSON, "
               "IOHanalyzer CSV, figures");
  command.model.add_to(*sub);
  command.plant.add_to(*sub);
  sub->add_option("--optimizer", command.optimizer, "comma-separated optimisers (e.g. ea,crs2), or all")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--seeds", command.seeds, "K: runs per optimiser (and variant), seeds S ... S+K-1")
      ->check(whole_number_of<int>(whole_number_rule(1, kMaxStudySeeds)))
      ->capture_default_str();
  sub->add_option("--seed-base", command.seed_base, "S: the first seed (a study's run with seed s is tune --seed s)")
      ->check(unsigned_whole_number())
      ->capture_default_str();
  sub->add_option("--budget", command.budget, "evaluations per run (exactly)")
      ->check(whole_number_of<std::int64_t>(whole_number_rule(1, kMaxBudget)))
      ->capture_default_str();
  sub->add_option("--threads", command.threads, "threads for the runs and their simulations (0: all cores)")
      ->check(whole_number_of<int>(threads_rule()))
      ->capture_default_str();
  add_rank_timeout_flag(*sub, command.rank_timeout_s);
  sub->add_option("--bounds", command.bounds, "change the box, e.g. Kp=0:30,a=0.5:1 (default: the paper's)")
      ->check(not_empty());
  sub->add_option("--initial", command.initial,
                  "initial gains: initial (the paper's 1,1,1,0.7,0.1), paper, Kp=..,.. or a JSON file")
      ->capture_default_str();
  sub->add_option("--population", command.population, "population size (0: each optimiser's default)")
      ->check(whole_number_of<int>(population_rule()))
      ->capture_default_str();
  sub->add_option("--fix", command.fix, "hold parameters at values in every run, e.g. a=1,b=1 (integer PID)")
      ->check(not_empty());
  sub->add_option("--variants", command.variants,
                  "controller structures to compare, NAME:FIXES;... e.g. \"pid:a=1,b=1;fopid:;pd_b:Ki=0,a=1\" "
                  "(a NAME alone: fopid, pid, pd_b, pi_a)")
      ->check(not_empty());
  command.robust.add_to(*sub, /*validation=*/false, /*draw_seed=*/true);
  sub->add_option("--best-known", command.best_known,
                  "the best known cost the targets are relative to (default: the study's best)")
      ->check(finite_number());
  sub->add_option("--out", command.out_file, "study JSON file (-: standard output)")
      ->check(not_empty())
      ->capture_default_str();
  sub->add_option("--csv", command.csv_file, "also write the runs as a CSV that IOHanalyzer reads (-: standard output)")
      ->check(not_empty());
  sub->add_option("--plot", command.plot_dir, "also draw the study figures into this folder (gnuplot)")
      ->check(not_empty());
  command.gnuplot_option =
      sub->add_option("--gnuplot", command.gnuplot, "the gnuplot program for --plot (a name on PATH or a path)")
          ->check(not_empty())
          ->capture_default_str();
  sub->add_flag("--quiet", command.quiet, "no progress lines on stderr");
  // Not in --help: a study's statistics are of one cost, so `tune`'s --objectives is refused here
  // with the reason, rather than as an unknown flag.
  command.objectives_option = sub->add_option("--objectives", command.objectives)->group("");
  command.best_known_option = sub->get_option("--best-known");
  command.constraint_options = {
      sub->add_option("--max-sensitivity", command.max_sensitivity,
                      "with --plant: largest Ms of the loop (with a stable loop), in (1, 1000], as tune --plant")
          ->check(finite_number()),
      sub->add_flag("--require-stable", command.require_stable,
                    "with --plant: the loop must be Nyquist-stable, as tune --plant"),
      sub->add_option("--min-phase-margin", command.min_phase_margin_deg,
                      "with --plant: smallest phase margin in degrees, in (0, 90], as tune --plant")
          ->check(finite_number())};
}

StudyJob study_job(const StudyCommand& command) {
  if (command.objectives_option->count() > 0) {
    throw InputError("--objectives = \"" + command.objectives +
                     "\": not for study, whose statistics (ERT, win rates, rank sums) are of one cost; "
                     "a Pareto front is tune's: fopid_tune --objectives iae,effort --optimizer nsga2");
  }
  if (command.plant.given()) return plant_study_job(command);
  command.plant.check_mode(command.model, {});
  for (const CLI::Option* option : command.constraint_options) {
    if (option->count() > 0) {
      throw InputError(option->get_name() + ": a constraint of study --plant (the robot's study has none: "
                       "tune takes the robot's); give --plant too, or leave it out");
    }
  }
  StudyJob job;
  job.scenarios = command.model.scenarios();
  job.simulation = command.model.sim_options(job.scenarios);
  job.robust = command.robust.settings(command.model.uncertainty_set(job.scenarios));
  if (!command.bounds.empty()) job.bounds.apply_overrides(command.bounds, "--bounds");
  job.run.budget = command.budget;
  job.run.population = command.population;
  job.fixed = parse_fixed_parameters(command.fix, "--fix");
  job.run.initial =
      job.fixed.apply_to_point(parse_gains(command.initial, "--initial", paper_gains_names()).to_vector());
  job.optimizers = optimizer_list(command.optimizer, {{"all", optimizer_names()}});
  if (!command.variants.empty()) job.variants = parse_study_variants(command.variants, "--variants");
  job.seed_base = command.seed_base;
  job.seeds = command.seeds;
  job.threads = command.threads;
  job.validate();
  return job;
}

int run_study(const StudyCommand& command, const std::string& command_line) {
  StudyJob job = study_job(command);
  std::optional<double> best_known;
  if (command.best_known_option->count() > 0) best_known = command.best_known;
  const StudyOptions options = study_options(job, best_known);
  options.validate();
  check_plot_program(command.plot_dir, command.gnuplot, command.gnuplot_option->count());
  const OutputPlan outputs = output_plan(command);
  outputs.check();
  // Under mpirun the runs go over the ranks (the workers' start-up messages are taken here: a
  // rank that cannot build the job ends it before any work).
  job.evaluator = job_evaluator(command.threads, command.rank_timeout_s);
  if (checks_only()) return 0;

  const StopOnSignal stop;
  StudyObserver observer(command.quiet, job.run_count(), stop);
  job.observer = &observer;
  const auto start = std::chrono::steady_clock::now();
  const StudyOutcome outcome = run_study_job(job);
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<StudyRun> runs = study_runs(outcome);
  if (runs.empty()) {
    std::cerr << "fopid_tune: interrupted before any run finished; nothing written\n";
    return kInterruptedStatus;
  }
  const StudyStatistics statistics = compute_study_statistics(runs, options, "study");
  const nlohmann::json file = study_file_json(job, outcome, statistics, command_line, wall_seconds);
  const bool written = write_output(command.out_file, file.dump(2) + "\n", "--out");
  const bool csv_written =
      command.csv_file.empty() ||
      write_output(command.csv_file,
                   iohanalyzer_csv(runs, job.plant ? plant_function_id(*job.plant) : function_id(job.scenarios, job.simulation)),
                   "--csv");
  if (!command.quiet) {
    if (command.out_file != "-" && written) std::cerr << "wrote " << command.out_file << "\n";
    if (!command.csv_file.empty() && command.csv_file != "-" && csv_written) {
      std::cerr << "wrote " << command.csv_file << "\n";
    }
  }
  if (!command.plot_dir.empty() && !outcome.interrupted) {
    PlotOptions plot;
    plot.gnuplot = command.gnuplot;
    plot.what = "--plot";
    // Ctrl-C while drawing: no figure; the files above are complete.
    const auto files = draw_unless_interrupted(plot, [&](const PlotOptions& o) {
      return plot_study(statistics, command.plot_dir, o);
    });
    if (!files) return kInterruptedStatus;
    if (!command.quiet) std::cerr << "wrote " << files->size() << " figures to " << command.plot_dir << "\n";
  }
  if (outcome.interrupted) {
    std::cerr << "fopid_tune: interrupted: " << outcome.runs.size() << " of " << outcome.planned_runs
              << " runs finished and written (\"interrupted\": true)\n";
    return kInterruptedStatus;
  }
  return 0;
}

}  // namespace fopid::cli
