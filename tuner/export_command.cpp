// `fopid_tune export RESULT|GAINS --format json|c [--precision double|float] --out FILE`: the
// controller exactly as tuned, with the closed-loop check of what was written (docs/export.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "flag_checks.hpp"
#include "output_plan.hpp"
#include "fopid/outputs/controller_export.hpp"
#include "fopid/outputs/plant_controller_export.hpp"
#include "fopid/support/input_file.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid::cli {

void add_export_command(CLI::App& app, ExportCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "export", "write the controller exactly as tuned (gains, law, operator, limits, filter, latency, rate limit) "
                "from a result of tune or a gains file: JSON, or a C99 header for a microcontroller");
  sub->add_option("input", command.input,
                  "a result file of tune, a gains file (of export or tune --export) or a metrics file of simulate; "
                  "of a plant: a result of tune --plant or metrics.json of simulate --plant (none with --plant)")
      ->check(not_empty());
  command.model.add_to(*sub);
  command.plant.add_to(*sub);
  sub->add_option("--gains", command.gains,
                  "with --plant: Kp=..,Ki=..,Kd=..,a=..,b=.. (fopid) or Kp=..,Ti=..,Td=..,nu=..,N=.. (fopid_series)")
      ->check(not_empty());
  command.app = sub;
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

namespace {

// The flags `export` takes on a plant: with --plant, these; with a plant file, kPlantFileFlags.
const std::vector<std::string> kPlantFlags = {"--plant", "--task", "--horizon", "--sample-time", "--controller",
                                              "--derivative-filter", "--criterion", "--error-cap", "--gains",
                                              "--format", "--precision", "--out", "--memory"};
const std::vector<std::string> kPlantFileFlags = {"--sample-time", "--format", "--precision", "--out", "--memory"};

void refuse_other_flags(const ExportCommand& command, const std::vector<std::string>& allowed, const std::string& why) {
  for (const CLI::Option* option : command.app->get_options()) {
    const std::string& name = option->get_name();
    if (option->count() > 0 && name.rfind("--", 0) == 0 && std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      throw InputError(name + " = \"" + option->as<std::string>() + "\": " + why);
    }
  }
}

// Whether the input is a plant's file (a regular file only: a pipe is read once, by its reader).
bool is_plant_file(const std::string& input) {
  std::error_code ec;
  if (input.empty() || !std::filesystem::is_regular_file(input, ec)) return false;
  try {
    return is_plant_record_json(read_json_file(input));
  } catch (const InputError&) {
    return false;  // the robot's reader names what is wrong with it
  }
}

// The loop of a plant file at --sample-time: the recorded horizons kept (rounded up to whole steps).
void resample(PlantRecord& loop, double sample_time_s) {
  for (SisoScenario& scenario : loop.scenarios) {
    const double horizon = scenario.timing.horizon_s();
    scenario.timing = siso_timing(scenario.plant.transfer, std::nullopt, sample_time_s);
    scenario.timing.steps = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(horizon / sample_time_s - 1e-9)));
    scenario.validate("--sample-time");
  }
}

int run_export_plant(const ExportCommand& command) {
  PlantRecord loop;
  std::string tuned_with;
  if (command.plant.given()) {
    if (!command.input.empty()) {
      throw InputError("input = \"" + command.input + "\": with --plant the controller is --gains; give a file or --plant, not both");
    }
    command.plant.check_mode(command.model, robot_model_flags());
    refuse_other_flags(command, kPlantFlags, "not used with --plant (export --plant takes --plant, --task, --horizon, --sample-time, --controller, "
                       "--derivative-filter, --criterion, --error-cap, --gains, --format, --precision, --out, --memory)");
    loop = plant_record_of_flags(command.plant, command.model, command.gains);
    tuned_with = "--plant " + command.plant.plant + " --gains " + command.gains;
  } else {
    refuse_other_flags(command, kPlantFileFlags,
                       "not used with a plant file (" + command.input + " records the plant, its tasks and the controller; "
                       "export takes --sample-time, --format, --precision, --out, --memory)");
    const nlohmann::json file = read_json_file(command.input);
    loop = plant_record_of_json(file, command.input);
    if (command.app->get_option("--sample-time")->count() > 0) resample(loop, command.plant.sample_time_s);
    tuned_with = file.contains("command") && file["command"].is_string() ? file["command"].get<std::string>()
                                                                          : "exported from " + command.input;
  }
  if (command.format != "json" && command.format != "c") {
    throw InputError("--format = \"" + command.format + "\": unknown format (expected one of: json, c)");
  }
  if (precision_from_string(command.precision, "--precision") != Precision::double_precision) {
    throw InputError("--precision = \"" + command.precision + "\": a plant's controller is exported in double only");
  }
  std::size_t memory = 1;
  for (const SisoScenario& s : loop.scenarios) memory = std::max(memory, s.timing.steps + 1);
  if (command.memory_option->count() > 0) {
    if (command.memory < 1 || static_cast<std::uint64_t>(command.memory) > kMaxExportMemory) {
      throw InputError("--memory = " + std::to_string(command.memory) + ": must be in [1, " +
                       std::to_string(kMaxExportMemory) + "]");
    }
    memory = static_cast<std::size_t>(command.memory);
  }
  OutputPlan outputs;
  outputs.file("--out", command.out_file);
  outputs.input("input file", command.input);
  outputs.check();
  const PlantControllerImplementation implementation = implement_plant_controller(
      loop.controller, loop.scenarios.front().timing.sample_time_s, memory, loop.scenarios.front().plant.limits, tuned_with);
  const PlantExportCheck check = plant_closed_loop_check(loop, implementation);
  const std::string text =
      command.format == "json"
          ? plant_export_json(loop, implementation, check).dump(2) + "\n"
          : plant_controller_c_header(loop, implementation, {"Closed loop on the tasks: " + check.summary() + "."});
  write_output(command.out_file, text, "--out");
  (command.out_file == "-" ? std::cerr : std::cout)
      << (command.out_file == "-" ? "" : "wrote " + command.out_file + "; ") << "closed loop on the tasks: "
      << check.summary() << "\n";
  return 0;
}

}  // namespace

int run_export(const ExportCommand& command) {
  if (command.plant.given() || is_plant_file(command.input)) return run_export_plant(command);
  if (command.input.empty()) {
    throw InputError("input: required (a result file of tune, a gains file or a metrics file of simulate; or --plant "
                     "with --gains)");
  }
  command.plant.check_mode(command.model, {});
  if (command.app->get_option("--gains")->count() > 0) {
    throw InputError("--gains = \"" + command.gains + "\": only with --plant (the input file holds the robot's gains)");
  }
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
