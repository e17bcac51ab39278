#include <iostream>
#include <optional>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/outputs/draw_report.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/output_folder.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "fopid/tuning/validation.hpp"
#include "mpi_startup.hpp"
#include "stop_signal.hpp"

namespace fopid::cli {

void add_simulate_command(CLI::App& app, SimulateCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "simulate", "simulate the closed loop for given gains; write traces and metrics");
  command.model.add_to(*sub);
  sub->add_option("--gains", command.gains,
                  "paper (Table-1 optimum), initial, Kp=..,Ki=..,Kd=..,a=..,b=.., the five values Kp,Ki,Kd,a,b, "
                  "or a JSON file (gains, a result of tune, or a metrics file of simulate)")
      ->capture_default_str();
  sub->add_option("--out", command.out_dir,
                  "folder for <scenario>.csv and metrics.json (none: print the table only); the files an "
                  "earlier simulate wrote there and this one does not are removed")
      ->check(not_empty());
  command.draws_option =
      sub->add_option("--draws", command.draws,
                      "with --uncertainty: score the gains on this many held-out draws (the validation "
                      "stream of --seed) and write draws.csv (every draw's cost) and draws.json (the "
                      "summary) to --out instead of traces (default with --uncertainty: 1000)")
          ->check(whole_number_of<std::int64_t>());
  command.seed_option = sub->add_option("--seed", command.seed, "seed of the draws (with --uncertainty)")
                            ->check(unsigned_whole_number())
                            ->capture_default_str();
  command.threads_option =
      sub->add_option("--threads", command.threads, "threads for the draws (0: all cores; with --uncertainty)")
          ->check(whole_number_of<int>())
          ->capture_default_str();
  command.rank_timeout_option = add_rank_timeout_flag(*sub, command.rank_timeout_s);
}

namespace {

int interrupted() {
  std::cerr << "fopid_tune: interrupted; nothing written\n";
  return kInterruptedStatus;
}

}  // namespace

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
int run_simulate_draws(const SimulateCommand& command, const Gains& gains, const ModelRun& run, const std::string& source) {
  const std::vector<Scenario>& scenarios = run.scenarios;
  const SimOptions& options = run.options;
  const UncertaintySet& set = *run.uncertainty;
  const std::int64_t draws = command.draws_option->count() > 0 ? command.draws : kDefaultValidationDraws;
  if (draws < 1 || draws > kMaxValidationDraws) {
    throw InputError("--draws = " + std::to_string(draws) + ": must be in [1, " +
                     std::to_string(kMaxValidationDraws) + "]");
  }
  print_warnings(run);
  const std::uint64_t seed = draw_seed(command, run, source);
  const TuningProblem problem(scenarios, options, command.threads, set,
                              job_evaluator(command.threads, command.rank_timeout_s));
  const StopOnSignal stop;  // Ctrl-C: nothing written
  std::optional<OutputFolder> folder;
  if (!command.out_dir.empty()) folder.emplace(command.out_dir, "simulate", "--out");
  const GainSetValidation scored =
      validate_gain_sets(problem, seed, static_cast<std::size_t>(draws), {{"gains", gains}})[0];
  if (stop.requested()) return interrupted();
  if (folder) {
    folder->write("draws.csv", draw_costs_csv(scored));
    nlohmann::json settings = command.model.to_json(scenarios, options);
    folder->write("draws.json", draw_summary_json(scored, set, seed, settings).dump(2) + "\n");
    if (stop.requested()) return interrupted();
    folder->commit();
  }
  std::cout << "Gains: " << to_string(gains) << "\nUncertainty: " << set.file << ", seed " << seed
            << ", validation stream\n\n"
            << draw_summary_table(scored);
  return 0;
}

int run_simulate(const SimulateCommand& command) {
  // Everything is checked and simulated before the first file is written.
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
  if (set) return run_simulate_draws(command, gains, model_run, recorded.source);
  print_warnings(model_run);
  const StopOnSignal stop;  // Ctrl-C: nothing written
  // The folder is checked (and made) before the work, and filled all at once after it; the
  // files an earlier simulate wrote there and this one does not (another scenario selection)
  // are removed then.
  std::optional<OutputFolder> folder;
  if (!command.out_dir.empty()) folder.emplace(command.out_dir, "simulate", "--out");
  SimOptions options = base;
  options.record_trace = !command.out_dir.empty();
  std::vector<ScenarioRun> runs;
  for (const Scenario& s : scenarios) {
    runs.push_back({s.id, simulate(CompiledScenario(s), gains, options)});
    if (stop.requested()) return interrupted();
  }
  if (folder) {
    for (const ScenarioRun& run : runs) folder->write(run.id + ".csv", trace_csv(run.result.trace));
    const nlohmann::json metrics =
        simulation_metrics_json(gains, command.model.to_json(scenarios, base), runs);
    folder->write("metrics.json", metrics.dump(2) + "\n");
    if (stop.requested()) return interrupted();
    folder->commit();
  }
  std::cout << "Gains: " << to_string(gains) << "\n\n" << metrics_table(runs, base.criterion);
  return 0;
}

}  // namespace fopid::cli
