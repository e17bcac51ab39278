#include <iostream>
#include <optional>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "interruptible_figures.hpp"
#include "output_plan.hpp"
#include "program.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/outputs/deployability_report.hpp"
#include "fopid/outputs/loop_figures.hpp"
#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/outputs/stability_report.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "stop_signal.hpp"

namespace fopid::cli {

void add_analyze_command(CLI::App& app, AnalyzeCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "analyze", "loop margins (continuous and discrete) and the long-horizon probe of given gains");
  command.model.add_to(*sub);
  command.plant.add_to(*sub);
  sub->add_option("--gains", command.gains,
                  "paper (Table-1 optimum), initial, Kp=..,Ki=..,Kd=..,a=..,b=.., the five values Kp,Ki,Kd,a,b, "
                  "or a JSON file (gains, a result of tune, or a metrics file of simulate)")
      ->capture_default_str();
  sub->add_option("--probe-horizon", command.probe_horizon_s,
                  "seconds each scenario's reference is continued for the probe, in [100, 100000]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--threads", command.threads, "threads for the probes (0: all cores)")
      ->check(whole_number_of<int>(threads_rule()))
      ->capture_default_str();
  sub->add_option("--out", command.out_file, "analysis JSON file (-: standard output)")->check(not_empty());
  sub->add_option("--markdown", command.markdown_file, "also write the tables as Markdown (-: standard output)")
      ->check(not_empty());
  command.verdict.add_to(*sub);
  sub->add_option("--plot", command.plot_dir,
                  "also draw the Bode, Nyquist and probe figures into this folder (PNG and SVG, gnuplot)")
      ->check(not_empty());
  command.gnuplot_option =
      sub->add_option("--gnuplot", command.gnuplot, "the gnuplot program for --plot (a name on PATH or a path)")
          ->check(not_empty())
          ->capture_default_str();
}

namespace {

// analyze --plant: the margins of C(jω)G(jω) and of the discrete loop; the table on stdout (or
// --markdown), the record in --out.
int run_analyze_plant(const AnalyzeCommand& command, const std::string& command_line) {
  if (command.plant.loop_options[0]->count() > 0) {
    throw InputError("--task = \"" + command.plant.task + "\": analyze studies the loop, not a task's response; leave it out");
  }
  const SisoScenario scenario = command.plant.scenarios().front();
  const SisoOptions options = command.plant.options(command.model);
  const SisoController controller = plant_gains(command.plant, command.gains, options.controller);
  OutputPlan outputs;
  if (!command.out_file.empty()) outputs.file("--out", command.out_file);
  if (!command.markdown_file.empty()) outputs.file("--markdown", command.markdown_file);
  outputs.input("--plant", command.plant.plant);
  outputs.check();
  const PlantLoopAnalysis analysis = analyze_plant_loop(controller, scenario.plant.transfer, scenario.timing.sample_time_s);
  nlohmann::json result;
  result["schema"] = kPlantAnalysisSchema;
  result["version"] = std::string(version());
  result["command"] = command_line;
  result["plant"] = siso_plant_to_json(scenario.plant);
  result["controller"] = {{"form", std::string(to_string(controller.spec.form))},
                          {"derivative_filter_s", controller.spec.derivative_filter_s
                                                      ? nlohmann::json(*controller.spec.derivative_filter_s)
                                                      : nlohmann::json()}};
  nlohmann::json gains = nlohmann::json::object();
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    gains[std::string(siso_parameter_names(controller.spec.form)[i])] = controller.gains[i];
  }
  result["gains"] = gains;
  result["margins"] = plant_loop_analysis_to_json(analysis);
  const std::string table = "Plant: " + plant_label(scenario.plant) + "\n" + plant_loop_table(controller, analysis);
  if (!command.out_file.empty()) write_output(command.out_file, result.dump(2) + "\n", "--out");
  if (!command.markdown_file.empty()) write_output(command.markdown_file, table, "--markdown");
  if (!outputs.uses_standard_output()) std::cout << table;
  return 0;
}

}  // namespace

namespace {

// --plot: the figures of the analysis, drawn after its files are written; Ctrl-C while drawing
// leaves no figure folder (exit status 130), the files stay complete.
int draw_analysis_figures(const AnalyzeCommand& command, const AnalysisFigureSubject& subject) {
  PlotOptions options;
  options.gnuplot = command.gnuplot;
  options.what = "--plot";
  const std::optional<std::vector<std::string>> files = draw_unless_interrupted(
      options, [&](const PlotOptions& o) { return plot_analysis_figures(subject, command.plot_dir, o); });
  if (!files) return kInterruptedStatus;
  std::cerr << "wrote " << files->size() << " figures to " << command.plot_dir << "\n";
  return 0;
}

}  // namespace

int run_analyze(const AnalyzeCommand& command, const std::string& command_line) {
  std::vector<std::string> robot_only = robot_model_flags();
  robot_only.insert(robot_only.end(), {"--probe-horizon", "--threads", "--plot", "--gnuplot"});
  command.plant.check_mode(command.model, robot_only);
  if (command.plant.given()) return run_analyze_plant(command, command_line);
  // Everything is checked before the probes run, and the files are written after them.
  command.model.refuse_uncertainty(
      "analyze studies the nominal loop (the margins of the idealised channel, probes of the nominal robot), not "
      "draws; score draws with simulate --uncertainty, or leave it out");
  const RecordedController recorded = read_recorded_controller(command.gains, "--gains", paper_gains_names());
  const Gains gains = recorded.gains;
  check_simulation_gains(gains, "--gains");
  // A robust tuning's recorded set is not used: the analysis is of the nominal loop.
  const ModelRun run = command.model.run(recorded);
  const std::vector<Scenario>& scenarios = run.scenarios;
  const SimOptions& options = run.options;
  ProbeSettings probe;
  probe.horizon_s = command.probe_horizon_s;
  for (const Scenario& s : scenarios) probe.validate(s);
  const int threads = resolve_thread_count(command.threads, "TuningProblem::threads");
  common_sample_time(scenarios, "--scenario");
  const DeploymentThresholds thresholds = command.verdict.deployment();
  const DeploymentCase judged{scenarios, options, gains, tuned_box(command.gains, recorded), std::nullopt, std::nullopt};
  check_plot_program(command.plot_dir, command.gnuplot, command.gnuplot_option->count());
  OutputPlan outputs;
  if (!command.out_file.empty()) outputs.file("--out", command.out_file);
  if (!command.markdown_file.empty()) outputs.file("--markdown", command.markdown_file);
  if (!command.plot_dir.empty()) outputs.folder("--plot", command.plot_dir, /*create=*/false);  // drawn at the end
  outputs.input("--gains", command.gains);
  outputs.input("--robot", command.model.robot_file);
  for (const std::string& file : scenario_files(command.model.scenario)) outputs.input("--scenario", file);
  outputs.check();
  print_warnings(run);
  if (checks_only()) return 0;

  const StopOnSignal stop;  // Ctrl-C: nothing written, within a second (the probes poll it)
  SimOptions probed = options;
  probed.stop = &stop.flag();
  std::optional<StabilityAnalysis> analysis;
  std::optional<Deployability> verdict;
  try {
    analysis = analyze_stability(scenarios, gains, probed, probe, true, threads);
    // The verdict after the analysis; its own probes do not poll the stop (a second at most).
    if (!stop.requested()) verdict = judge_deployability(judged, thresholds, threads);
  } catch (const SimulationStopped&) {
  }
  if (stop.requested()) {
    std::cerr << "fopid_tune: interrupted; nothing written\n";
    return kInterruptedStatus;
  }
  nlohmann::json result = stability_to_json(*analysis);
  result["schema"] = kAnalysisSchema;
  result["version"] = std::string(version());
  result["command"] = command_line;
  result["gains"] = gains_to_json(gains);
  result["controller"] = options.controller.to_json();
  result["sample_time_s"] = analysis->sample_time_s;
  result["probe_horizon_s"] = probe.horizon_s;
  result["settings"] = command.model.to_json(scenarios, options);
  result["deployability"] = deployability_to_json(*verdict);
  const std::string markdown =
      stability_markdown(*analysis, options) + "\n" + deployability_markdown(*verdict, "these gains");
  // The tables first: an output that cannot be written then loses nothing the screen has not shown.
  if (!outputs.uses_standard_output()) std::cout << markdown << std::flush;
  if (!command.out_file.empty()) write_output(command.out_file, result.dump(2) + "\n", "--out");
  if (!command.markdown_file.empty()) write_output(command.markdown_file, markdown, "--markdown");
  if (command.plot_dir.empty()) return 0;
  return draw_analysis_figures(command, analysis_figures_of(gains, analysis->sample_time_s, scenarios, options, probe));
}

}  // namespace fopid::cli
