// `fopid_tune export RESULT|GAINS --format json|c [--precision double|float] --out FILE`: the
// controller exactly as tuned, with the closed-loop check of what was written (docs/export.md).
#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "fopid/outputs/controller_export.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid::cli {

void add_export_command(CLI::App& app, ExportCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "export", "write the controller exactly as tuned (gains, law, operator, limits, filter, latency, rate limit) "
                "from a result of tune or a gains file: JSON, or a C99 header for a microcontroller");
  sub->add_option("input", command.input,
                  "a result file of tune, a gains file (of export or tune --export) or a metrics file of simulate")
      ->required()
      ->check(not_empty());
  command.model.add_to(*sub);
  sub->add_option("--format", command.format,
                  "json (the gains, the controller spec, its tables and the closed-loop check) or c (a C99 header)")
      ->required();
  sub->add_option("--precision", command.precision,
                  "double, or float: every table and operation in single precision, the loss measured in closed loop")
      ->capture_default_str();
  sub->add_option("--out", command.out_file, "the file to write (-: standard output)")->required()->check(not_empty());
  command.memory_option =
      sub->add_option("--memory", command.memory,
                      "samples of error history of full-memory GL (gl, gl_fft), and how far gl_blocked's blocks reach "
                      "(default: the longest run tuned on, which the export reproduces exactly)")
          ->check(whole_number_of<std::int64_t>());
}

namespace {

// The memory the operator keeps: --memory for the operators that have one to choose, else the
// longest run tuned on (the recorded one, or the longest of the run's scenarios).
std::size_t export_memory(const ExportCommand& command, const ControllerSpec& spec, const ModelRun& run) {
  const FractionalMethod method = run.options.fractional.method;
  const bool chosen = method == FractionalMethod::gl || method == FractionalMethod::gl_fft ||
                      method == FractionalMethod::gl_blocked;
  if (command.memory_option != nullptr && command.memory_option->count() > 0) {
    if (!chosen) {
      throw InputError("--memory = " + std::to_string(command.memory) + ": only for full-memory GL (gl, gl_fft) and " +
                       "gl_blocked's blocks; " + std::string(to_string(method)) +
                       " keeps what it was tuned with (--memory-length, --oustaloup-order change it)");
    }
    if (command.memory < 1 || static_cast<std::uint64_t>(command.memory) > kMaxExportMemory) {
      throw InputError("--memory = " + std::to_string(command.memory) + ": must be in [1, " +
                       std::to_string(kMaxExportMemory) + "]");
    }
    return static_cast<std::size_t>(command.memory);
  }
  if (spec.longest_run_samples > 0) return spec.longest_run_samples;
  std::size_t longest = 1;
  for (const Scenario& s : run.scenarios) longest = std::max(longest, s.sample_count());
  return longest;
}

}  // namespace

ExportOutput make_export(const ExportCommand& command, const RecordedController& recorded) {
  if (command.format != "json" && command.format != "c") {
    throw InputError("--format = \"" + command.format + "\": unknown format (expected one of: json, c)");
  }
  const Precision precision = precision_from_string(command.precision, "--precision");
  check_simulation_gains(recorded.gains, recorded.source.empty() ? "gains" : recorded.source);
  const ModelRun run = command.model.run(recorded);
  const ControllerSpec spec = controller_spec_of(run.scenarios, run.options, run.robust);
  std::string tuned_with = recorded.source.empty() ? "" : "exported from " + recorded.source;
  if (recorded.tuned.is_object() && recorded.tuned.contains("tuned_with") && recorded.tuned["tuned_with"].is_string()) {
    tuned_with = recorded.tuned["tuned_with"].get<std::string>();
  }
  const ControllerImplementation implementation = implementation_for(
      recorded.gains, run.scenarios, run.options, export_memory(command, recorded.spec.value_or(spec), run), precision,
      tuned_with);
  const ClosedLoopCheck check = closed_loop_check(recorded.gains, implementation, run.scenarios, run.options);
  ExportOutput out;
  out.warnings = run.warnings;
  out.summary = check.summary();
  out.text = command.format == "json"
                 ? export_json(recorded.gains, spec, implementation, check, recorded.tuned)
                 : controller_c_header(implementation, {"Closed loop on the scenarios tuned on: " + out.summary + "."});
  return out;
}

int run_export(const ExportCommand& command) {
  OutputPlan outputs;
  outputs.file("--out", command.out_file);
  outputs.input("input file", command.input);
  outputs.input("--robot", command.model.robot_file);
  outputs.input("--uncertainty", command.model.uncertainty);
  for (const std::string& file : scenario_files(command.model.scenario)) outputs.input("--scenario", file);
  outputs.check();
  const RecordedController recorded = read_recorded_controller(command.input, "input");
  const ExportOutput out = make_export(command, recorded);
  for (const std::string& line : out.warnings) std::cerr << line << "\n";
  write_output(command.out_file, out.text, "--out");
  (command.out_file == "-" ? std::cerr : std::cout)
      << (command.out_file == "-" ? "" : "wrote " + command.out_file + "; ") << out.summary << "\n";
  return 0;
}

}  // namespace fopid::cli
