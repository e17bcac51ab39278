// The outputs `tune` makes at the end of a run besides its result file: figures (--plot) and
// deployable gains (--export, --export-header).
#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "stop_signal.hpp"
#include "fopid/control/export.hpp"
#include "fopid/outputs/controller_export.hpp"
#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/recorded_controller.hpp"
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

// The export command that --export and --export-header are shorthands for: `fopid_tune export
// RESULT --format F` (with --memory M for --export-memory M), no model flag.
ExportCommand export_of(const TuneCommand& command, const std::string& format) {
  ExportCommand e;
  e.format = format;
  if (command.export_memory_option != nullptr && command.export_memory_option->count() > 0) {
    if (command.export_memory < 1 || static_cast<std::size_t>(command.export_memory) > kMaxExportMemory) {
      throw InputError("--export-memory = " + std::to_string(command.export_memory) + ": must be in [1, " +
                       std::to_string(kMaxExportMemory) + "]");
    }
    e.memory = command.export_memory;
    e.memory_option = command.export_memory_option;  // given: export's --memory rule applies
  }
  return e;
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
                  "also write the best controller as JSON, readable by --gains FILE: what fopid_tune export RESULT "
                  "--format json writes (-: standard output)")
      ->check(not_empty());
  tune.add_option("--export-header", command.export_header_file,
                  "also write the best controller as a C99 header: what fopid_tune export RESULT --format c writes "
                  "(-: standard output)")
      ->check(not_empty());
  command.export_memory_option =
      tune.add_option("--export-memory", command.export_memory,
                      "--export, --export-header: export's --memory (full-memory GL's history; default: the "
                      "longest run tuned on)")
          ->check(whole_number_of<int>());
}

void check_tune_outputs(const TuneCommand& command, const std::vector<Scenario>& scenarios, const SimOptions& options) {
  if (command.plot_dir.empty()) {
    require_companion(command.gnuplot_option, command.gnuplot, "--plot", "the program that draws the figures");
  } else {
    require_gnuplot(command.gnuplot);
  }
  if (command.export_header_file.empty() && command.export_file.empty()) {
    require_companion(command.export_memory_option, std::to_string(command.export_memory),
                      "--export or --export-header", "the export's memory length");
    return;
  }
  // The export of any gains (the initial point's) on these scenarios and settings, before the
  // run: T0 and robot agree across the scenarios, --export-memory fits the operator.
  const ExportCommand e = export_of(command, "json");
  implementation_for(paper_initial_gains(), scenarios, options,
                     e.memory > 0 ? static_cast<std::size_t>(e.memory) : controller_spec_of(scenarios, options).longest_run_samples,
                     Precision::double_precision, "");
  if (e.memory > 0 && options.fractional.method != FractionalMethod::gl &&
      options.fractional.method != FractionalMethod::gl_fft && options.fractional.method != FractionalMethod::gl_blocked) {
    throw InputError("--export-memory = " + std::to_string(e.memory) + ": only for full-memory GL (gl, gl_fft) and " +
                     "gl_blocked's blocks; " + std::string(to_string(options.fractional.method)) +
                     " keeps what it was tuned with");
  }
}

bool write_tune_outputs(const TuneCommand& command, const nlohmann::json& result) {
  const ResultFile parsed = result_file_from_json(result, command.out_file);
  const RecordedController recorded = recorded_controller_of(parsed);
  for (const auto& [file, format, flag] : {std::tuple{command.export_file, "json", "--export"},
                                           std::tuple{command.export_header_file, "c", "--export-header"}}) {
    if (file.empty()) continue;
    const ExportOutput out = make_export(export_of(command, format), recorded);
    write_output(file, out.text, flag);
    report_written(command, file);
    if (!command.quiet) std::cerr << out.summary << "\n";
  }
  if (!command.plot_dir.empty()) {
    PlotOptions options;
    options.gnuplot = command.gnuplot;
    options.what = "--plot";
    // Ctrl-C while drawing stops gnuplot and leaves no partial figure folder, as `plot` does;
    // the result file and the exports above are already complete.
    const StopOnSignal stop;
    options.stop_flag = &stop.flag();
    try {
      const std::vector<std::string> files = plot_result(parsed, command.plot_dir, options);
      if (!command.quiet) std::cerr << "wrote " << files.size() << " figures to " << command.plot_dir << "\n";
    } catch (const PlotInterrupted& e) {
      std::cerr << "fopid_tune: " << e.what() << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace fopid::cli
