// The outputs `tune` makes at the end of a run besides its result file: figures (--plot) and
// deployable gains (--export, --export-header).
#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "interruptible_figures.hpp"
#include "output_plan.hpp"
#include "stop_signal.hpp"
#include "fopid/control/export.hpp"
#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/result_export.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid::cli {

namespace {

// A flag that only changes another output is refused without it: it would be ignored, and a
// user who gives --export-memory surely expects a header (a forgotten or misspelt
// --export-header). Refusing says so before the run; a warning would come easily unseen.
void require_companion(const CLI::Option* option, const std::string& value, const std::string& needed,
                       const std::string& what_for) {
  if (option == nullptr || option->count() == 0) return;
  throw InputError(option->get_name() + " = " + value + ": only used with " + needed + " (it sets " +
                   what_for + "); give " + needed + " too, or leave it out");
}

void report_written(const TuneCommand& command, const std::string& path) {
  if (!command.quiet && path != "-") std::cerr << "wrote " << path << "\n";
}

std::size_t memory_length(const TuneCommand& command) {
  return ControllerExport::checked_memory_length(command.export_memory);
}

}  // namespace

void add_tune_output_flags(CLI::App& tune, TuneCommand& command) {
  tune.add_option("--plot", command.plot_dir, "also draw the figures of the result into this folder (gnuplot)")
      ->check(not_empty());
  command.gnuplot_option =
      tune.add_option("--gnuplot", command.gnuplot, "the gnuplot program for --plot (a name on PATH or a path)")
          ->check(not_empty())
          ->capture_default_str();
  tune.add_option("--export", command.export_file,
                  "also write the best gains alone as JSON, readable by --gains FILE (-: standard output)")
      ->check(not_empty());
  tune.add_option("--export-header", command.export_header_file,
                  "also write the best controller as a C99 header: gains, orders, T0, robot, GL weights "
                  "(-: standard output)")
      ->check(not_empty());
  command.export_memory_option =
      tune.add_option("--export-memory", command.export_memory,
                      "--export-header: samples of error history M in the header's GL sums")
          ->check(whole_number_of<int>(
              whole_number_rule(1, static_cast<long long>(ControllerExport::kMaxMemoryLength))))
          ->capture_default_str();
}

void check_tune_outputs(const TuneCommand& command, const std::vector<Scenario>& scenarios) {
  if (command.plot_dir.empty()) {
    require_companion(command.gnuplot_option, command.gnuplot, "--plot", "the program that draws the figures");
  } else {
    require_gnuplot(command.gnuplot);
  }
  if (command.export_header_file.empty()) {
    require_companion(command.export_memory_option, std::to_string(command.export_memory), "--export-header",
                      "the header's memory length");
  } else {
    // Checks T0 and robot agree across the scenarios with any gains, before the run.
    controller_export_for(scenarios, paper_initial_gains(), memory_length(command), "");
  }
}

bool write_tune_outputs(const TuneCommand& command, const std::vector<Scenario>& scenarios,
                        const nlohmann::json& result) {
  const ResultFile parsed = result_file_from_json(result, command.out_file);
  if (!command.export_file.empty()) {
    if (write_output(command.export_file, exported_gains_json(parsed), "--export")) {
      report_written(command, command.export_file);
    }
  }
  if (!command.export_header_file.empty()) {
    const ControllerExport e =
        controller_export_for(scenarios, parsed.optimal, memory_length(command), tuned_with_line(parsed),
                              parsed.options.controller);
    if (write_output(command.export_header_file, controller_c_header(e), "--export-header")) {
      report_written(command, command.export_header_file);
    }
  }
  if (!command.plot_dir.empty()) {
    PlotOptions options;
    options.gnuplot = command.gnuplot;
    options.what = "--plot";
    // Ctrl-C while drawing (or during the search: the stop flag is the run's) stops gnuplot and
    // leaves no partial figure folder, as `plot` does; the result file and the exports above are
    // already complete.
    const auto files = draw_unless_interrupted(options, [&](const PlotOptions& o) {
      return plot_result(parsed, command.plot_dir, o);
    });
    if (!files) return false;
    if (!command.quiet) std::cerr << "wrote " << files->size() << " figures to " << command.plot_dir << "\n";
  }
  return true;
}

}  // namespace fopid::cli
