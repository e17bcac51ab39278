#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "fopid/analysis/stability.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/outputs/loop_figures.hpp"
#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/stability_report.hpp"
#include "fopid/support/version.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/tuning_problem.hpp"
#include "stop_signal.hpp"

namespace fopid::cli {

void add_analyze_command(CLI::App& app, AnalyzeCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "analyze", "loop margins (continuous and discrete) and the long-horizon probe of given gains");
  command.model.add_to(*sub);
  sub->add_option("--gains", command.gains,
                  "paper (Table-1 optimum), initial, Kp=..,Ki=..,Kd=..,a=..,b=.., the five values Kp,Ki,Kd,a,b, "
                  "or a JSON file (gains, a result of tune, or a metrics file of simulate)")
      ->capture_default_str();
  sub->add_option("--probe-horizon", command.probe_horizon_s,
                  "seconds each scenario's reference is continued for the probe, in [100, 100000]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--threads", command.threads, "threads for the probes (0: all cores)")
      ->check(whole_number_of<int>())
      ->capture_default_str();
  sub->add_option("--out", command.out_file, "analysis JSON file (-: standard output)")->check(not_empty());
  sub->add_option("--markdown", command.markdown_file, "also write the tables as Markdown (-: standard output)")
      ->check(not_empty());
  sub->add_option("--plot", command.plot_dir,
                  "also draw the Bode, Nyquist and probe figures into this folder (PNG and SVG, gnuplot)")
      ->check(not_empty());
  command.gnuplot_option =
      sub->add_option("--gnuplot", command.gnuplot, "the gnuplot program for --plot (a name on PATH or a path)")
          ->check(not_empty())
          ->capture_default_str();
}

namespace {

// --plot: the figures of the analysis, drawn after its files are written; Ctrl-C while drawing
// (`stop`, the command's) leaves no figure folder (exit status 130), the files stay complete.
int draw_analysis_figures(const AnalyzeCommand& command, const AnalysisFigureSubject& subject,
                          const StopOnSignal& stop) {
  PlotOptions options;
  options.gnuplot = command.gnuplot;
  options.what = "--plot";
  options.stop_flag = &stop.flag();
  try {
    const std::vector<std::string> files = plot_analysis_figures(subject, command.plot_dir, options);
    std::cerr << "wrote " << files.size() << " figures to " << command.plot_dir << "\n";
  } catch (const PlotInterrupted& e) {
    std::cerr << "fopid_tune: " << e.what() << "\n";
    return kInterruptedStatus;
  }
  return 0;
}

}  // namespace

int run_analyze(const AnalyzeCommand& command, const std::string& command_line) {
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

  const StopOnSignal stop;  // Ctrl-C: nothing written
  const StabilityAnalysis analysis = analyze_stability(scenarios, gains, options, probe, true, threads);
  if (stop.requested()) {
    std::cerr << "fopid_tune: interrupted; nothing written\n";
    return kInterruptedStatus;
  }
  nlohmann::json result = stability_to_json(analysis);
  result["schema"] = kAnalysisSchema;
  result["version"] = std::string(version());
  result["command"] = command_line;
  result["gains"] = gains_to_json(gains);
  result["controller"] = options.controller.to_json();
  result["sample_time_s"] = analysis.sample_time_s;
  result["probe_horizon_s"] = probe.horizon_s;
  result["settings"] = command.model.to_json(scenarios, options);
  const std::string markdown = stability_markdown(analysis, options);
  if (!command.out_file.empty()) write_output(command.out_file, result.dump(2) + "\n", "--out");
  if (!command.markdown_file.empty()) write_output(command.markdown_file, markdown, "--markdown");
  if (!outputs.uses_standard_output()) std::cout << markdown;
  if (command.plot_dir.empty()) return 0;
  return draw_analysis_figures(command, analysis_figures_of(gains, analysis.sample_time_s, scenarios, options, probe),
                               stop);
}

}  // namespace fopid::cli
