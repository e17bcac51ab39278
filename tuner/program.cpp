#include "program.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "flag_names.hpp"
#include "output_plan.hpp"
#include "shell_words.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#if FOPID_HAVE_MPI
#include "fopid/engine/mpi_evaluator.hpp"
#endif

namespace fopid::cli {

namespace {

bool checks_only_mode = false;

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

// The program as typed (build/fopid_tune, or fopid_tune from PATH), for the recorded commands.
std::string program_name(int argc, char** argv) { return argc > 0 && argv[0] != nullptr ? argv[0] : "fopid_tune"; }

// The command as typed, for the result file: shell-quoted, so that it can be run again.
std::string command_line(int argc, char** argv) {
  return shell_command(program_name(argc, argv), std::vector<std::string>(argv + std::min(argc, 1), argv + argc));
}

// The exit status when a rank was lost under mpirun.
[[maybe_unused]] constexpr int kLostRankStatus = 3;

constexpr int kBadInputStatus = 2;

int report_bad_input(const std::string& message) {
  std::cerr << "fopid_tune: " << one_line(message) << "\n";
  return kBadInputStatus;
}

// A broken invariant of the program (a bug): status 1.
int report_internal_error(const std::exception& e) {
  std::cerr << "fopid_tune: internal error: " << one_line(e.what()) << "\n";
  return 1;
}

}  // namespace

void set_checks_only(bool on) { checks_only_mode = on; }
bool checks_only() { return checks_only_mode; }

int run_program(int argc, char** argv, MpiStartup& mpi) {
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
      "docs/stability.md, docs/studies.md, docs/pareto.md, docs/mpi.md, docs/eval.md, docs/python.md, docs/export.md, "
      "docs/deploying.md, docs/figures.md, docs/files.md, docs/bad-input.md, docs/inputs.md, docs/speed.md, "
      "docs/results.md, docs/install.md, docs/testing.md, docs/design.md; the model's equations in docs/model.md "
      "(transfer-function plants: docs/plants.md; published benchmarks: docs/benchmarks.md), the paper's errata in docs/errata.md.");
  app.require_subcommand(1);
  TuneCommand tune;
  add_tune_command(app, tune);
  SimulateCommand simulate;
  add_simulate_command(app, simulate);
  PlotCommand plot;
  add_plot_command(app, plot);
  EvalCommand eval;
  add_eval_command(app, eval);
  ReportCommand report;
  add_report_command(app, report);
  StudyCommand study;
  add_study_command(app, study);
  AnalyzeCommand analyze;
  add_analyze_command(app, analyze);
  ExportCommand export_command;
  add_export_command(app, export_command);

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
    // A command that finished but could not write an output (write_output kept its content
    // elsewhere and said where) ends as bad input does.
    if (status == 0 && some_output_failed()) status = kBadInputStatus;
    mpi.finish(status);
    return status;
  };
  if (argc <= 1) {
    // No arguments: the usage, rather than a default tuning run the user did not ask for.
    std::cout << app.help();
    std::cerr << "fopid_tune: no command given: choose one of the commands above (the main job: fopid_tune "
                 "--scenario all --budget 4000)\n";
    return finish(kBadInputStatus);
  }
  try {
    app.parse(args);
    refuse_non_utf8_values(app);
  } catch (const CLI::CallForHelp& e) {
    return finish(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return finish(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return finish(app.exit(e));
  } catch (const CLI::ValidationError& e) {
    return finish(report_bad_input(flag_error_message(e.what())));
  } catch (const CLI::ConversionError& e) {
    return finish(report_bad_input(flag_error_message(e.what())));
  } catch (const CLI::ExtrasError& e) {
    return finish(report_bad_input(unexpected_words_message(app, e.what())));
  } catch (const CLI::ParseError& e) {
    return finish(report_bad_input(e.what()));
  } catch (const InputError& e) {
    return finish(report_bad_input(e.what()));
  } catch (const std::exception& e) {
    return finish(report_internal_error(e));
  }
  try {
    if (app.got_subcommand("simulate")) return finish(run_simulate(simulate));
    if (app.got_subcommand("plot")) return finish(run_plot(plot));
    if (app.got_subcommand("eval")) return finish(run_eval(eval));
    if (app.got_subcommand("report")) return finish(run_report(report, program_name(argc, argv)));
    if (app.got_subcommand("study")) return finish(run_study(study, command_line(argc, argv)));
    if (app.got_subcommand("analyze")) return finish(run_analyze(analyze, command_line(argc, argv)));
    if (app.got_subcommand("export")) return finish(run_export(export_command));
    return finish(run_tune(tune, command_line(argc, argv)));
#if FOPID_HAVE_MPI
  } catch (const EvaluatorFailure& e) {
    // A lost rank never reaches MPI_Finalize: every rank ends now. The files written so far
    // (the last checkpoint) stay as they are.
    std::cerr << "fopid_tune: " << one_line(e.what()) << "\n" << std::flush;
    mpi.abort(kLostRankStatus);
#endif
  } catch (const InputError& e) {
    // The library names its fields; the user sees the flags that set them.
    return finish(report_bad_input(in_flag_names(e.what())));
  } catch (const std::exception& e) {
    return finish(report_internal_error(e));
  }
}

}  // namespace fopid::cli
