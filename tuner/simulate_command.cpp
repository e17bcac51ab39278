#include <iostream>
#include <optional>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/output_folder.hpp"
#include "fopid/tuning/paper_problem.hpp"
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
}

namespace {

int interrupted() {
  std::cerr << "fopid_tune: interrupted; nothing written\n";
  return kInterruptedStatus;
}

}  // namespace

int run_simulate(const SimulateCommand& command) {
  // Everything is checked and simulated before the first file is written.
  const Gains gains = parse_gains(command.gains, "--gains", paper_gains_names());
  check_simulation_gains(gains, "--gains");  // any gains, not only those in the paper's box
  const std::vector<Scenario> scenarios = command.model.scenarios();
  const SimOptions base = command.model.sim_options(scenarios);
  if (!command.out_dir.empty()) {
    // "-", a device or a file as the folder, and a device, FIFO or folder where one of its files
    // goes: refused now, before the simulations (OutputFolder makes the folder).
    OutputPlan outputs;
    outputs.folder("--out", command.out_dir, /*create=*/false);
    outputs.check();
    for (const Scenario& s : scenarios) check_replaceable_file(command.out_dir + "/" + s.id + ".csv", "--out");
    check_replaceable_file(command.out_dir + "/metrics.json", "--out");
  }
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
