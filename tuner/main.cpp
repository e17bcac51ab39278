// fopid_tune: the command-line program. It parses flags into the library's option structs and
// calls the library; every error a user can cause ends with one line on stderr and status 2.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "flag_names.hpp"
#include "mpi_startup.hpp"
#include "shell_words.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#if FOPID_HAVE_MPI
#include "fopid/tuning/mpi_evaluator.hpp"
#endif

namespace {

// Tuning is the default command: `fopid_tune --scenario all` means `fopid_tune tune --scenario all`.
std::vector<std::string> with_default_command(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const std::vector<std::string> commands = {"tune", "simulate", "plot", "eval", "report", "study", "analyze", "export"};
  const bool top_level_flag =
      !args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "--version");
  bool has_command = false;
  for (const std::string& c : commands) has_command = has_command || (!args.empty() && args[0] == c);
  if (!has_command && !top_level_flag) args.insert(args.begin(), "tune");
  return args;
}

// The command as typed, for the result file: shell-quoted, so that it can be run again.
std::string command_line(int argc, char** argv) {
  return fopid::cli::shell_command("fopid_tune", std::vector<std::string>(argv + 1, argv + argc));
}

// The exit status when a rank was lost under mpirun.
[[maybe_unused]] constexpr int kLostRankStatus = 3;

}  // namespace

int main(int argc, char** argv) {
  fopid::cli::MpiStartup mpi(argc, argv);
  CLI::App app{"fopid_tune: tune fractional-order PI^a D^b computed-torque controllers for a "
               "differential-drive robot by evolutionary search over closed-loop simulations. "
               "The default command is tune: `fopid_tune --scenario all` is `fopid_tune tune "
               "--scenario all`. Bad input gets one line on stderr and exit status 2.",
               "fopid_tune"};
  app.set_version_flag("--version", "fopid_tune " + std::string(fopid::version()));
  // Where to read on: the user guide, one page per topic (tests/cli/cli_docs_test.cpp checks that
  // it names every page of docs/ and that each is there).
  app.footer(
      "Each command's flags: fopid_tune COMMAND --help. The user guide is in the source tree: README.md, then "
      "docs/README.md (its index) and one page per topic: docs/tuning.md, docs/optimizers.md, docs/robust.md, "
      "docs/stability.md, docs/studies.md, docs/pareto.md, docs/mpi.md, docs/eval.md, docs/export.md, "
      "docs/deploying.md, docs/figures.md, docs/files.md, docs/bad-input.md, docs/speed.md, docs/results.md, "
      "docs/install.md, docs/testing.md, docs/design.md; the model's equations in docs/model.md, the paper's "
      "errata in docs/errata.md.");
  app.require_subcommand(1);
  fopid::cli::TuneCommand tune;
  fopid::cli::add_tune_command(app, tune);
  fopid::cli::SimulateCommand simulate;
  fopid::cli::add_simulate_command(app, simulate);
  fopid::cli::PlotCommand plot;
  fopid::cli::add_plot_command(app, plot);
  fopid::cli::EvalCommand eval;
  fopid::cli::add_eval_command(app, eval);
  fopid::cli::ReportCommand report;
  fopid::cli::add_report_command(app, report);
  fopid::cli::StudyCommand study;
  fopid::cli::add_study_command(app, study);
  fopid::cli::AnalyzeCommand analyze;
  fopid::cli::add_analyze_command(app, analyze);
  fopid::cli::ExportCommand export_command;
  fopid::cli::add_export_command(app, export_command);

  std::vector<std::string> args = with_default_command(argc, argv);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments in reverse order
  if (mpi.is_worker()) {
    // Rank 0 parses the same words and says what is wrong with them; a worker only listens.
    std::string parse_error;
    try {
      app.parse(args);
    } catch (const CLI::Error& e) {
      parse_error = std::string("the command line does not parse: ") + e.what();
    }
    return mpi.run_worker(app, tune, eval, simulate, study, parse_error);
  }
  const auto finish = [&mpi](int status) {
    mpi.finish(status);
    return status;
  };
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp& e) {
    return finish(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return finish(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return finish(app.exit(e));
  } catch (const CLI::ValidationError& e) {
    std::cerr << "fopid_tune: " << fopid::cli::one_line(fopid::cli::flag_error_message(e.what()))
              << "\n";
    return finish(2);
  } catch (const CLI::ConversionError& e) {
    std::cerr << "fopid_tune: " << fopid::cli::one_line(fopid::cli::flag_error_message(e.what()))
              << "\n";
    return finish(2);
  } catch (const CLI::ParseError& e) {
    std::cerr << "fopid_tune: " << fopid::cli::one_line(e.what()) << "\n";
    return finish(2);
  }
  try {
    if (app.got_subcommand("simulate")) return finish(fopid::cli::run_simulate(simulate));
    if (app.got_subcommand("plot")) return finish(fopid::cli::run_plot(plot));
    if (app.got_subcommand("eval")) return finish(fopid::cli::run_eval(eval));
    if (app.got_subcommand("report")) return finish(fopid::cli::run_report(report));
    if (app.got_subcommand("study")) return finish(fopid::cli::run_study(study, command_line(argc, argv)));
    if (app.got_subcommand("analyze")) return finish(fopid::cli::run_analyze(analyze, command_line(argc, argv)));
    if (app.got_subcommand("export")) return finish(fopid::cli::run_export(export_command));
    return finish(fopid::cli::run_tune(tune, command_line(argc, argv)));
#if FOPID_HAVE_MPI
  } catch (const fopid::EvaluatorFailure& e) {
    // A lost rank never reaches MPI_Finalize: every rank ends now. The files written so far
    // (the last checkpoint) stay as they are.
    std::cerr << "fopid_tune: " << fopid::cli::one_line(e.what()) << "\n" << std::flush;
    mpi.abort(kLostRankStatus);
#endif
  } catch (const fopid::InputError& e) {
    // The library names its fields; the user sees the flags that set them.
    std::cerr << "fopid_tune: " << fopid::cli::one_line(fopid::cli::in_flag_names(e.what())) << "\n";
    return finish(2);
  } catch (const std::exception& e) {
    std::cerr << "fopid_tune: internal error: " << fopid::cli::one_line(e.what()) << "\n";
    return finish(1);
  }
}
