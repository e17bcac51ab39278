#include <algorithm>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/outputs/deployability_report.hpp"
#include "fopid/outputs/draw_report.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/output_folder.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "fopid/tuning/validation.hpp"
#include "mpi_startup.hpp"
#include "program.hpp"
#include "progress_line.hpp"
#include "stop_signal.hpp"

namespace fopid::cli {

void add_simulate_command(CLI::App& app, SimulateCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "simulate", "simulate the closed loop for given gains; write traces and metrics");
  command.model.add_to(*sub);
  command.plant.add_to(*sub);
  sub->add_option("--gains", command.gains,
                  "paper (Table-1 optimum), initial, Kp=..,Ki=..,Kd=..,a=..,b=.., the five values Kp,Ki,Kd,a,b, "
                  "or a JSON file (gains, a result of tune, or a metrics file of simulate); with --plant: "
                  "Kp=..,Ki=..,Kd=..,a=..,b=.. (fopid) or Kp=..,Ti=..,Td=..,nu=..,N=.. (fopid_series), or the "
                  "five values in that order")
      ->capture_default_str();
  sub->add_option("--out", command.out_dir,
                  "folder for <scenario>.csv (with --plant: <task>.csv) and metrics.json (none: print the table "
                  "only); the files an earlier simulate wrote there and this one does not are removed")
      ->check(not_empty());
  command.draws_option =
      sub->add_option("--draws", command.draws,
                      "with --uncertainty: score the gains on this many held-out draws (the validation "
                      "stream of --seed) and write draws.csv (every draw's cost) and draws.json (the "
                      "summary) to --out instead of traces (default with --uncertainty: 1000)")
          ->check(whole_number_of<std::int64_t>(whole_number_rule(1, kMaxValidationDraws)));
  command.seed_option = sub->add_option("--seed", command.seed, "seed of the draws (with --uncertainty)")
                            ->check(unsigned_whole_number())
                            ->capture_default_str();
  command.threads_option =
      sub->add_option("--threads", command.threads, "threads for the draws (0: all cores; with --uncertainty)")
          ->check(whole_number_of<int>(threads_rule()))
          ->capture_default_str();
  command.rank_timeout_option = add_rank_timeout_flag(*sub, command.rank_timeout_s);
  command.verdict.add_to(*sub);
}

namespace {

int interrupted() {
  std::cerr << "fopid_tune: interrupted; nothing written\n";
  return kInterruptedStatus;
}

}  // namespace

// --draws, or its default. Throws InputError for a count out of range.
std::int64_t draw_count(const SimulateCommand& command) {
  const std::int64_t draws = command.draws_option->count() > 0 ? command.draws : kDefaultValidationDraws;
  if (draws < 1 || draws > kMaxValidationDraws) {
    throw InputError("--draws = " + std::to_string(draws) + ": must be in [1, " +
                     std::to_string(kMaxValidationDraws) + "]");
  }
  return draws;
}

// The seed of the draws: --seed, or the draw seed a recorded robust objective stands with.
std::uint64_t draw_seed(const SimulateCommand& command, const ModelRun& run, const std::string& source) {
  if (!run.robust) return command.seed;
  if (command.seed_option->count() == 0) return run.robust->draw_seed;
  if (command.seed != run.robust->draw_seed) {
    std::cerr << "fopid_tune: warning: --seed = " << command.seed << " overrides the draw seed "
              << run.robust->draw_seed << " recorded in " << source << "\n";
  }
  return command.seed;
}

// The gains on N validation draws: the summary on stdout, draws.csv and draws.json in --out.
// Ctrl-C stops after the current chunk of draws; the draws scored until then are printed and
// written, marked interrupted (none scored: nothing written), without a verdict (it needs them all).
int run_simulate_draws(const SimulateCommand& command, const RecordedController& recorded, const ModelRun& run,
                       const DeploymentThresholds& thresholds) {
  const Gains& gains = recorded.gains;
  const std::string& source = recorded.source;
  const std::vector<Scenario>& scenarios = run.scenarios;
  const SimOptions& options = run.options;
  const UncertaintySet& set = *run.uncertainty;
  const std::int64_t draws = draw_count(command);
  print_warnings(run);
  const std::uint64_t seed = draw_seed(command, run, source);
  const TuningProblem problem(scenarios, options, command.threads, set,
                              job_evaluator(command.threads, command.rank_timeout_s));
  if (checks_only()) return 0;
  const StopOnSignal stop;
  std::optional<OutputFolder> folder;
  if (!command.out_dir.empty()) folder.emplace(command.out_dir, "simulate", "--out");
  const auto requested = static_cast<std::size_t>(draws);
  ProgressLine line;
  const ValidationProgress progress = [&](std::size_t done, std::size_t total) {
    if (requested >= 2 * kValidationChunkDraws) line.update_validation(done, total);  // not for a second's work
    return done == total || !stop.requested();
  };
  const GainSetValidation scored = validate_gain_sets(problem, seed, requested, {{"gains", gains}}, progress)[0];
  line.finish();
  if (scored.costs.empty()) return interrupted();
  const bool cut = scored.costs.size() < requested;
  std::optional<Deployability> verdict;
  if (!cut) {
    const DeploymentCase judged{scenarios, options, gains, tuned_box(command.gains, recorded), set,
                                HeldOutScore{draws, scored.summary.worst, scored.diverged_fraction}};
    verdict = judge_deployability(judged, thresholds, problem.threads());
    if (stop.requested()) return interrupted();
  }
  // The table first: a folder that cannot be written then loses nothing the screen has not shown.
  std::cout << "Gains: " << to_string(gains) << "\nUncertainty: " << set.file << ", seed " << seed
            << ", validation stream\n\n"
            << draw_summary_table(scored) << (verdict ? "\n" + deployability_text(*verdict, "these gains") : "")
            << std::flush;
  if (folder) {
    folder->write("draws.csv", draw_costs_csv(scored));
    nlohmann::json settings = command.model.to_json(scenarios, options);
    nlohmann::json summary = draw_summary_json(scored, set, seed, settings, requested);
    if (verdict) summary["deployability"] = deployability_to_json(*verdict);
    folder->write("draws.json", summary.dump(2) + "\n");
    folder->commit();
  }
  if (!cut) return 0;
  std::cerr << "fopid_tune: interrupted after " << scored.costs.size() << " of " << requested
            << " draws; the table" << (folder ? " and the files" : "") << " hold those (\"interrupted\": true)\n";
  return kInterruptedStatus;
}

// The simulate flags of the robot alone, refused with --plant (--uncertainty, --draws, --seed and
// --threads are a plant's too: its parameter draws).
std::vector<std::string> simulate_robot_flags() {
  std::vector<std::string> flags = robot_model_flags();
  flags.erase(std::find(flags.begin(), flags.end(), "--uncertainty"));
  flags.push_back("--rank-timeout");
  return flags;
}

// simulate --plant --uncertainty: the gains on N held-out draws of the plant, the validation
// stream of --seed: the draws `tune --plant --uncertainty ... --draw-seed S --validate N` judges
// its optimum on (PlantTuningProblem::validate), so the numbers are the same bit for bit. The
// summary on stdout, draws.csv and draws.json in --out; Ctrl-C as the robot's --draws.
int run_simulate_plant_draws(const SimulateCommand& command, const std::vector<SisoScenario>& scenarios,
                             const SisoOptions& options, const SisoController& controller) {
  const std::int64_t draws = draw_count(command);
  RobustFlags draw_flags;  // no robust flag of tune's: one (unused) training draw, N held out
  draw_flags.samples = 1;
  draw_flags.validate = draws;
  const PlantRobustSettings settings =
      *plant_robust_settings(command.plant, command.model.uncertainty, draw_flags, command.seed, scenarios.front());
  const int threads = resolve_thread_count(command.threads, "--threads");
  const PlantTuningProblem problem(scenarios, options, plant_default_bounds(scenarios.front().plant.transfer,
                                                                            options.controller.form),
                                   1, threads, PlantConstraints{}, settings);
  if (!command.out_dir.empty()) {
    OutputPlan outputs;
    outputs.folder("--out", command.out_dir, /*create=*/false);
    outputs.check();
    check_replaceable_file(command.out_dir + "/draws.csv", "--out");
    check_replaceable_file(command.out_dir + "/draws.json", "--out");
  }
  if (checks_only()) return 0;
  const StopOnSignal stop;
  std::optional<OutputFolder> folder;
  if (!command.out_dir.empty()) folder.emplace(command.out_dir, "simulate", "--out");
  const auto requested = static_cast<std::size_t>(draws);
  ProgressLine line;
  const PlantValidation validation = problem.validate(controller.gains, [&](std::size_t done, std::size_t total) {
    if (requested >= 2 * kValidationChunkDraws) line.update_validation(done, total);  // not for a second's work
    return done == total || !stop.requested();
  });
  line.finish();
  if (validation.costs.empty()) return interrupted();
  const GainSetValidation scored = gain_set_validation_of(validation, "gains");
  const bool cut = scored.costs.size() < requested;
  std::cout << "Plant: " << plant_label(scenarios.front().plant) << "\nGains: " << siso_gains_text(controller)
            << "\nUncertainty: " << settings.uncertainty.to_string() << ", seed " << settings.draw_seed
            << ", validation stream\n\n"
            << draw_summary_table(scored) << std::flush;
  if (validation.diverged_fraction > 0) {
    std::cout << "Warning: the loop diverged on " << 100 * validation.diverged_fraction
              << " % of the draws: these gains do not hold the plant over the whole --uncertainty set.\n";
  }
  if (folder) {
    folder->write("draws.csv", draw_costs_csv(scored));
    folder->write("draws.json",
                  plant_draw_summary_json(scored, controller, options, scenarios, settings, requested).dump(2) + "\n");
    folder->commit();
  }
  if (!cut) return 0;
  std::cerr << "fopid_tune: interrupted after " << scored.costs.size() << " of " << requested
            << " draws; the table" << (folder ? " and the files" : "") << " hold those (\"interrupted\": true)\n";
  return kInterruptedStatus;
}

// simulate --plant: every task of the plant under the given gains; the table on stdout, the
// traces and metrics.json in --out.
int run_simulate_plant(const SimulateCommand& command) {
  const std::vector<SisoScenario> scenarios = command.plant.scenarios();
  const SisoOptions base = command.plant.options(command.model);
  const SisoController controller = plant_gains(command.plant, command.gains, base.controller);
  const std::string& uncertainty = command.model.uncertainty;
  if (!uncertainty.empty() && uncertainty != "none") return run_simulate_plant_draws(command, scenarios, base, controller);
  for (const CLI::Option* option : {command.draws_option, command.seed_option, command.threads_option}) {
    if (option->count() > 0) {
      throw InputError(option->get_name() + " = \"" + option->as<std::string>() +
                       "\": only used with --uncertainty (the draws are of the plant's parameters); give "
                       "--uncertainty too, or leave it out");
    }
  }
  if (!command.out_dir.empty()) {
    OutputPlan outputs;
    outputs.folder("--out", command.out_dir, /*create=*/false);
    outputs.check();
    for (const SisoScenario& s : scenarios) check_replaceable_file(command.out_dir + "/" + std::string(to_string(s.task)) + ".csv", "--out");
    check_replaceable_file(command.out_dir + "/metrics.json", "--out");
  }
  const StopOnSignal stop;  // Ctrl-C: nothing written
  std::optional<OutputFolder> folder;
  if (!command.out_dir.empty()) folder.emplace(command.out_dir, "simulate", "--out");
  SisoOptions options = base;
  options.record_trace = !command.out_dir.empty();
  std::vector<SisoRun> runs;
  for (const SisoScenario& s : scenarios) {
    runs.push_back({std::string(to_string(s.task)), s, simulate_siso(CompiledSisoScenario(s), controller.gains, options)});
    if (stop.requested()) return interrupted();
  }
  if (folder) {
    for (const SisoRun& run : runs) folder->write(run.id + ".csv", siso_trace_csv(run.result.trace));
    folder->write("metrics.json", siso_metrics_file_json(controller, base, runs).dump(2) + "\n");
    if (stop.requested()) return interrupted();
    folder->commit();
  }
  std::cout << "Plant: " << plant_label(scenarios.front().plant) << "\n" << siso_metrics_table(controller, base, runs);
  return 0;
}

int run_simulate(const SimulateCommand& command) {
  // Everything is checked and simulated before the first file is written.
  command.plant.check_mode(command.model, simulate_robot_flags());
  if (command.plant.given()) return run_simulate_plant(command);
  const RecordedController recorded = read_recorded_controller(command.gains, "--gains", paper_gains_names());
  const Gains gains = recorded.gains;
  check_simulation_gains(gains, "--gains");  // any gains, not only those in the paper's box
  const ModelRun model_run = command.model.run(recorded);
  const std::vector<Scenario>& scenarios = model_run.scenarios;
  const SimOptions& base = model_run.options;
  const std::optional<UncertaintySet>& set = model_run.uncertainty;
  if (!set) {
    for (const CLI::Option* option : {command.draws_option, command.seed_option, command.threads_option,
                                        command.rank_timeout_option}) {
      if (option->count() > 0) {
        throw InputError(option->get_name() + " = \"" + option->as<std::string>() +
                         "\": only used with --uncertainty (the draws are of an uncertainty set); give "
                         "--uncertainty too (or --gains of a robust tuning), or leave it out");
      }
    }
  }
  resolve_thread_count(command.threads, "--threads");
  const DeploymentThresholds thresholds = command.verdict.deployment();
  if (!command.out_dir.empty()) {
    // "-", a device or a file as the folder, and a device, FIFO or folder where one of its files
    // goes: refused now, before the simulations (OutputFolder makes the folder).
    OutputPlan outputs;
    outputs.folder("--out", command.out_dir, /*create=*/false);
    outputs.check();
    if (set) {
      check_replaceable_file(command.out_dir + "/draws.csv", "--out");
      check_replaceable_file(command.out_dir + "/draws.json", "--out");
    } else {
      for (const Scenario& s : scenarios) check_replaceable_file(command.out_dir + "/" + s.id + ".csv", "--out");
      check_replaceable_file(command.out_dir + "/metrics.json", "--out");
    }
  }
  if (set) return run_simulate_draws(command, recorded, model_run, thresholds);
  print_warnings(model_run);
  if (checks_only()) return 0;
  const StopOnSignal stop;  // Ctrl-C: nothing written
  // The folder is checked (and made) before the work, and filled all at once after it; the
  // files an earlier simulate wrote there and this one does not (another scenario selection)
  // are removed then.
  std::optional<OutputFolder> folder;
  if (!command.out_dir.empty()) folder.emplace(command.out_dir, "simulate", "--out");
  SimOptions options = base;
  options.record_trace = !command.out_dir.empty();
  options.stop = &stop.flag();  // a long scenario's run stops within a second
  std::vector<ScenarioRun> runs;
  try {
    for (const Scenario& s : scenarios) {
      runs.push_back({s.id, simulate(CompiledScenario(s), gains, options)});
      if (stop.requested()) return interrupted();
    }
  } catch (const SimulationStopped&) {
    return interrupted();
  }
  const DeploymentCase judged{scenarios, base, gains, tuned_box(command.gains, recorded), std::nullopt, std::nullopt};
  const Deployability verdict = judge_deployability(judged, thresholds, 1);
  if (stop.requested()) return interrupted();
  // The table first: a folder that cannot be written then loses nothing the screen has not shown.
  std::cout << "Gains: " << to_string(gains) << "\n\n"
            << metrics_table(runs, base.criterion) << "\n"
            << deployability_text(verdict, "these gains") << std::flush;
  if (folder) {
    for (const ScenarioRun& run : runs) folder->write(run.id + ".csv", trace_csv(run.result.trace));
    nlohmann::json metrics = simulation_metrics_json(gains, command.model.to_json(scenarios, base), runs);
    metrics["deployability"] = deployability_to_json(verdict);
    folder->write("metrics.json", metrics.dump(2) + "\n");
    folder->commit();
  }
  return 0;
}

}  // namespace fopid::cli
