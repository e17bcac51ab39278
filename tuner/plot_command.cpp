#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "interruptible_figures.hpp"
#include "output_plan.hpp"
#include "program.hpp"
#include "fopid/outputs/loop_figures.hpp"
#include "fopid/outputs/plant_figures.hpp"
#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/study_figures.hpp"
#include "fopid/outputs/study_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/input_file.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "stop_signal.hpp"

namespace fopid::cli {

namespace {

// The model flags, which say what to simulate for --gains; a file records its own.
const char* const kModelFlags[] = {"--scenario",      "--robot",      "--substeps",        "--tau-max",
                                   "--criterion",     "--fractional", "--memory-length",   "--block-length",
                                   "--oustaloup-order", "--band-low", "--band-high",       "--error-cap",
                                   "--controller",    "--lookahead",  "--derivative-filter", "--latency",
                                   "--torque-rate-limit", "--channel-weights", "--uncertainty",
                                   "--plant",         "--task",       "--horizon",         "--sample-time"};

// Draws with `draw(options)` (which returns the figure files), stopping cleanly on Ctrl-C.
template <typename Draw>
int draw_figures(const PlotCommand& command, PlotOptions& options, Draw draw) {
  require_gnuplot(options.gnuplot);
  if (checks_only()) return 0;
  const std::optional<std::vector<std::string>> files = draw_unless_interrupted(options, draw);
  if (!files) return kInterruptedStatus;
  std::cout << "wrote " << files->size() << " figures to " << command.out_dir << "\n";
  return 0;
}

// The figures of a study file (study_figures.hpp), from its runs.
int plot_study_file(const PlotCommand& command, const nlohmann::json& file, PlotOptions& options) {
  const StudyStatistics statistics = statistics_of(study_file_from_json(file, command.input_file));
  return draw_figures(command, options, [&](const PlotOptions& o) { return plot_study(statistics, command.out_dir, o); });
}

// The figures of a plant's loop (plant_figures.hpp).
int plot_plant(const PlotCommand& command, const PlantRecord& loop, PlotOptions& options) {
  return draw_figures(command, options, [&](const PlotOptions& o) { return plot_plant_figures(loop, command.out_dir, o); });
}

}  // namespace

void add_plot_command(CLI::App& app, PlotCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "plot", "draw figures with gnuplot: paths and posture errors of the gains of a result file of tune "
              "(and its convergence), of a metrics file of simulate, or of --gains on --scenario");
  sub->add_option("input", command.input_file,
                  "result JSON file of fopid_tune tune, metrics.json of simulate, a study JSON file of fopid_tune "
                  "study, or an analysis file of analyze (its Bode and Nyquist figures); of a plant: a result of "
                  "tune --plant or metrics.json of simulate --plant (its responses, Bode and Nyquist figures)")
      ->check(not_empty());
  sub->add_option("--gains", command.gains,
                  "instead of a file: paper, initial, Kp=..,Ki=..,Kd=..,a=..,b=.., Kp,Ki,Kd,a,b, or a JSON file; "
                  "simulated on --scenario with the model flags")
      ->check(not_empty());
  command.model.add_to(*sub);
  command.plant.add_to(*sub);
  sub->add_option("--out", command.out_dir, "folder for the figures (created if missing)")
      ->required()
      ->check(not_empty());
  sub->add_option("--format", command.formats, "png, svg, or png,svg")->capture_default_str();
  sub->add_option("--gnuplot", command.gnuplot, "the gnuplot program (a name on PATH or a path)")
      ->check(not_empty())
      ->capture_default_str();
  command.app = sub;
}

int run_plot(const PlotCommand& command) {
  PlotOptions options;
  options.set_formats(command.formats, "--format");
  options.gnuplot = command.gnuplot;
  options.what = "--out";
  OutputPlan outputs;  // "-", a device or a file as the folder: refused before any work
  outputs.folder("--out", command.out_dir, /*create=*/false);  // plot_figures makes it
  outputs.check();
  command.plant.check_mode(command.model, robot_model_flags());
  const bool from_file = !command.input_file.empty();
  const bool from_gains = !command.gains.empty();
  if (from_file == from_gains && !(command.plant.given() && !from_file)) {  // --plant alone: its --gains message
    throw InputError(from_file ? "plot: give a file or --gains, not both"
                               : "plot: nothing to draw (give a result file of tune, a metrics file of simulate, "
                                 "or --gains with --scenario or --plant)");
  }
  FigureSubject subject;
  if (from_file) {
    for (const char* flag : kModelFlags) {
      if (command.app->get_option(flag)->count() > 0) {
        throw InputError(std::string(flag) + ": only with --gains (" + command.input_file +
                         " records the scenarios and settings it was made with)");
      }
    }
    // Read once: the file may be a pipe (plot <(...)).
    const nlohmann::json file = read_json_file(command.input_file);
    if (is_study_json(file)) return plot_study_file(command, file, options);
    if (is_plant_record_json(file)) return plot_plant(command, plant_record_of_json(file, command.input_file), options);
    if (is_analysis_json(file)) {
      // An analysis of `analyze`: the loop figures of its gains, and its probes.
      return draw_figures(command, options, [&](const PlotOptions& o) {
        return plot_analysis_figures(analysis_figures_of_file(file, command.input_file), command.out_dir, o);
      });
    }
    subject = figures_of_json(file, command.input_file);
  } else if (command.plant.given()) {  // the plant's loop under --gains (required: plant_gains says so)
    return plot_plant(command, plant_record_of_flags(command.plant, command.model, command.gains), options);
  } else {
    const RecordedController recorded = read_recorded_controller(command.gains, "--gains", paper_gains_names());
    check_simulation_gains(recorded.gains, "--gains");
    if (!command.model.uncertainty.empty() && command.model.uncertainty != "none") {
      throw InputError("--uncertainty = \"" + command.model.uncertainty +
                       "\": plot draws the held-out figures of a robust result file (tune --uncertainty); "
                       "for given gains use simulate --uncertainty --draws");
    }
    // The figures are of the nominal runs: a robust tuning's recorded set is not drawn here.
    const ModelRun run = command.model.run(recorded);
    subject = figures_of_gains(run.scenarios, run.options, recorded.gains, "--gains " + command.gains);
    print_warnings(run);
  }
  return draw_figures(command, options, [&](const PlotOptions& o) { return plot_figures(subject, command.out_dir, o); });
}

}  // namespace fopid::cli
