#pragma once
// The subcommands of fopid_tune: their flags (parsed by CLI11 into plain structs) and their runs.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fopid/control/siso_controller.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/siso_plant.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/outputs/plant_record.hpp"
#include "fopid/outputs/recorded_controller.hpp"
#include "fopid/sim/controller_spec.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/deployability.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/plant_robust.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/tuning/robust_settings.hpp"
#include "fopid/tuning/study.hpp"
#include "fopid/tuning/tuning.hpp"

namespace fopid::cli {

// What a command simulates: the scenarios, the settings, and the uncertainty set with, when a
// recorded robust objective stands, its training draws, risk and draw seed.
struct ModelRun {
  std::vector<Scenario> scenarios;
  SimOptions options;
  std::optional<UncertaintySet> uncertainty;
  std::optional<RobustObjective> robust;  // restored from a record (ModelFlags::run)
  // One line for each recorded value a flag overrides ("fopid_tune: warning: ..."): the command
  // prints them once its every check has passed (print_warnings), so that a refused command
  // says one line.
  std::vector<std::string> warnings;
};
// Prints `run.warnings` on stderr.
void print_warnings(const ModelRun& run);

// Flags shared by every command that simulates: which scenarios, how, and with what cost.
struct ModelFlags {
  std::string scenario = "all";
  std::string robot_file;
  int substeps = 0;
  double tau_max = 0.0;
  std::string criterion = "iae";
  std::string fractional = "gl";
  FractionalSettings fractional_settings;
  double error_cap = 10.0;
  std::string controller = "paper";
  double lookahead_m = 0.2;
  double derivative_filter_s = 0.0;  // --derivative-filter (docs/model.md §11)
  int latency_samples = 0;           // --latency
  double torque_rate_limit = 0.0;    // --torque-rate-limit; not given: none
  std::string channel_weights = "1,1,1";  // --channel-weights x,y,theta
  std::string uncertainty;  // --uncertainty: a built-in set's name, a file or none; empty: the nominal robot
  CLI::Option* substeps_option = nullptr;
  CLI::Option* tau_max_option = nullptr;
  CLI::Option* criterion_option = nullptr;  // given or not (tune --objectives names a criterion too)
  CLI::App* app = nullptr;                  // the command, to tell a flag given from its default

  void add_to(CLI::App& command);
  // The selected scenarios with --robot, --substeps and --tau-max applied. Throws InputError.
  std::vector<Scenario> scenarios() const;
  // Throws InputError for a bad criterion or operator name or value.
  SimOptions sim_options(const std::vector<Scenario>& scenarios) const;
  // Whether the model flag `name` ("--controller") was given.
  bool given(const std::string& name) const;
  // The run for gains `recorded` (read from --gains): without a recorded spec, the flags alone;
  // with one, the record with every model flag given overriding its value (issue 20, item 1):
  // the scenarios as run (a result's or metrics file's; --scenario chooses others) with the
  // recorded robot and torque limit, the recorded settings, and a recorded uncertainty set with
  // its objective. Each flag that overrides a recorded value adds one line naming both to the
  // run's warnings. Throws InputError for a scenario whose T0 is not the recorded one (the
  // kernel and filters are those of T0), and for whatever scenarios(), sim_options() and
  // uncertainty_set() refuse.
  ModelRun run(const RecordedController& recorded) const;
  // The settings as recorded in output files.
  nlohmann::json to_json(const std::vector<Scenario>& scenarios, const SimOptions& options) const;
  // The --uncertainty set, checked against the scenarios of the run; none without the flag.
  // Throws InputError (a bad file or name, a block for a scenario not in the run).
  std::optional<UncertaintySet> uncertainty_set(const std::vector<Scenario>& scenarios) const;
  // For a command that does not run draws: throws InputError "--uncertainty = "X": <why>" when
  // the flag is given (refused rather than ignored: a user who gives a set expects it to count).
  void refuse_uncertainty(const std::string& why) const;
};

// --plant and the flags of a plant's loop (plant_flags.cpp): with --plant, a command runs a
// transfer-function plant (docs/plants.md) instead of the robot; --controller then names the
// plant controller's form (fopid, the default, or fopid_series), --derivative-filter is fopid's
// filter, and --criterion and --error-cap keep their meaning (the cap's default becomes
// SisoOptions'). The robot's flags are refused with --plant and these without it (check_mode),
// before any work.
struct PlantFlags {
  std::string plant;            // --plant: a built-in name, a plant .json file or an expression in s
  std::string task = "setpoint";  // --task: setpoint, load or both
  double horizon_s = 0.0;       // --horizon; not given: docs/plants.md's default
  double sample_time_s = 0.0;   // --sample-time; not given: the default
  CLI::App* command = nullptr;
  CLI::Option* plant_option = nullptr;
  std::vector<CLI::Option*> loop_options;  // --task, --horizon, --sample-time

  void add_to(CLI::App& command);
  bool given() const { return plant_option->count() > 0; }
  // With --plant: the first of `robot_only` given is refused ("--scenario = "circle": a flag of the
  // robot, not of --plant …"), and --controller must name a plant form; without --plant, a flag of
  // the plant's loop given is refused so, and a plant form in --controller too. Throws InputError.
  void check_mode(const ModelFlags& model, const std::vector<std::string>& robot_only) const;
  // The plant and its tasks' scenarios (setpoint, load, or both in that order). Throws InputError.
  std::vector<SisoScenario> scenarios() const;
  // The loop's options from --controller, --derivative-filter, --criterion and --error-cap.
  SisoOptions options(const ModelFlags& model) const;
};

// The loop of --plant and its flags under the controller of `gains_text` (plant_gains), as a file
// of simulate --plant would record it. Throws InputError.
PlantRecord plant_record_of_flags(const PlantFlags& plant, const ModelFlags& model, const std::string& gains_text);

// The controller of `gains_text` (--gains: Kp=..,Ki=.. of the spec's form, or its five values),
// which must have been given: the robot's default, paper, names no plant's gains. Throws InputError.
SisoController plant_gains(const PlantFlags& plant, const std::string& gains_text, const SisoControllerSpec& spec);
// The plant as the terminal shows it: "fluid_tank: 66.16*exp(-1.93*s)/(…)", limits after it.
std::string plant_label(const SisoPlant& plant);

// The robot's flags of ModelFlags, which PlantFlags::check_mode refuses with --plant.
const std::vector<std::string>& robot_model_flags();

// With --plant: the first flag of `command` given that is not in `allowed` is refused, "--scenario
// = "circle": not used with --plant (<name> --plant takes --plant, …); leave it out". Throws InputError.
void refuse_flags_outside(const CLI::App& command, const std::vector<std::string>& allowed, const std::string& name);

struct RobustFlags;
// --uncertainty on a plant (model/plant_uncertainty.hpp) with the robust flags of `robust`: the
// grid of each draw at the nominal horizon (--horizon, else the default) and --sample-time as an
// upper bound, the draw seed --draw-seed, else `default_draw_seed`. None for "" or "none" (then a
// robust flag given is refused, naming it). Throws InputError.
std::optional<PlantRobustSettings> plant_robust_settings(const PlantFlags& plant, const std::string& uncertainty,
                                                         const RobustFlags& robust, std::uint64_t default_draw_seed,
                                                         const SisoScenario& nominal);

// --samples and --risk (tune, eval, study), with `validation` --validate and --validate-gains
// (tune), and with `draw_seed` --draw-seed (tune, study; eval's --seed is its draws' seed): they
// shape the robust objective, so they need --uncertainty.
struct RobustFlags {
  std::int64_t samples = kDefaultRobustSamples;
  std::string risk = default_robust_risk().to_string();
  std::int64_t validate = kDefaultValidationDraws;
  std::vector<std::string> validate_gains;
  std::uint64_t draw_seed = 1;  // --draw-seed; not given: the command's own seed (RobustSettings)
  CLI::Option* draw_seed_option = nullptr;
  std::vector<CLI::Option*> options;  // every flag added, to refuse them without --uncertainty

  void add_to(CLI::App& command, bool validation, bool draw_seed);
  // The option `name` ("--samples") among `options` if it was given; null otherwise.
  const CLI::Option* options_given(const std::string& name) const;
  // The settings for `set` (none: then every robust flag given is refused, naming it). Throws
  // InputError.
  std::optional<RobustSettings> settings(const std::optional<UncertaintySet>& set) const;
};

// --verdict-thresholds (tune, simulate, analyze): the thresholds of the deployability verdict
// (tuning/deployability.hpp), NAME=VALUE,... over the defaults.
struct VerdictFlags {
  std::string thresholds;

  void add_to(CLI::App& command);
  // The thresholds, checked. Throws InputError naming the flag, or the threshold by its key.
  DeploymentThresholds deployment() const;
};

// `fopid_tune export RESULT|GAINS --format json|c [--precision double|float] --out FILE`: the
// controller exactly as tuned (outputs/controller_export.hpp, docs/export.md).
struct ExportCommand {
  std::string input;
  ModelFlags model;  // override the recorded values (one warning each)
  PlantFlags plant;  // --plant with --gains: a plant's controller; --sample-time also on a plant file
  std::string gains;  // --gains, with --plant only
  std::string format;
  std::string precision = "double";
  std::string out_file;
  std::int64_t memory = 0;  // --memory: full-memory GL's history (0: the longest run tuned on)
  CLI::Option* memory_option = nullptr;
  CLI::App* app = nullptr;
};
void add_export_command(CLI::App& app, ExportCommand& command);
// What `export` writes for `recorded` in command.format ("json" or "c"), with the closed-loop
// check it prints. `tune --export` and `--export-header` call it on their result, with no model
// flag. Throws InputError.
struct ExportOutput {
  std::string text;
  std::string summary;  // the closed-loop check, one line
  std::vector<std::string> warnings;  // ModelRun's
};
ExportOutput make_export(const ExportCommand& command, const RecordedController& recorded);
int run_export(const ExportCommand& command);

struct SimulateCommand {
  ModelFlags model;
  VerdictFlags verdict;
  PlantFlags plant;
  std::string gains = "paper";
  std::string out_dir;
  std::int64_t draws = 0;  // --draws N: N validation-stream draws of --uncertainty (0: one nominal run)
  std::uint64_t seed = 1;  // --seed of the draws
  int threads = 0;         // with --draws
  double rank_timeout_s = 60.0;  // with --draws, under mpirun (mpi_startup.hpp)
  CLI::Option* draws_option = nullptr;
  CLI::Option* seed_option = nullptr;
  CLI::Option* threads_option = nullptr;
  CLI::Option* rank_timeout_option = nullptr;
};
void add_simulate_command(CLI::App& app, SimulateCommand& command);
int run_simulate(const SimulateCommand& command);

struct TuneCommand {
  ModelFlags model;
  VerdictFlags verdict;
  PlantFlags plant;
  std::int64_t budget = 4000;
  std::string optimizer = "ea";
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  double rank_timeout_s = 60.0;  // under mpirun (mpi_startup.hpp)
  std::string out_file = "results/tune.json";
  std::string markdown_file;
  std::string bounds;
  std::string initial = "initial";
  int population = 0;
  bool quiet = false;
  std::string fix;              // --fix: parameters held at values, e.g. a=1,b=1
  std::string checkpoint_file;  // --checkpoint: save the job's state after every EA generation
  std::string resume_file;      // --resume: go on from this checkpoint
  RobustFlags robust;           // --samples, --risk, --validate, --validate-gains
  std::string objectives;       // --objectives: e.g. iae,effort (with --optimizer nsga2); empty: one objective
  std::vector<std::string> reference_gains;  // --reference-gains: gain sets placed beside the front
  // Outputs made at the end of the run (issue 6): figures, the best gains alone, a C header.
  std::string plot_dir;
  std::string gnuplot = "gnuplot";
  std::string export_file;
  std::string export_header_file;
  int export_memory = 0;  // --export-memory: export's --memory
  // Stability constraints (issue 11).
  bool require_stable = false;
  double min_phase_margin_deg = 0.0;
  double max_sensitivity = 0.0;
  double probe_horizon_s = 3600.0;
  double max_torque_N_m = 0.0;       // --max-torque (issue 20, item 6)
  double max_steady_error_m = 0.0;   // --max-steady-error
  bool deployable = false;           // --deployable: the preset of docs/deploying.md
  CLI::Option* controller_option = nullptr;   // the model flags', to tell them given from defaults
  CLI::Option* max_torque_option = nullptr;
  CLI::Option* max_steady_error_option = nullptr;
  CLI::Option* require_stable_option = nullptr;
  CLI::Option* min_phase_margin_option = nullptr;
  CLI::Option* max_sensitivity_option = nullptr;
  CLI::Option* probe_horizon_option = nullptr;   // given: --require-stable must be too
  CLI::Option* gnuplot_option = nullptr;        // given: --plot must be too
  CLI::Option* export_memory_option = nullptr;  // given: --export or --export-header must be too
  // Frequency-domain specifications with --plant (issue 24, tuning/frequency_specs.hpp).
  double crossover_rad_s = 0.0;      // --crossover
  double spec_phase_margin_deg = 0.0;  // --phase-margin
  bool flat_phase = false;           // --flat-phase
  std::string noise_rejection;       // --noise-rejection W:A_dB
  std::string disturbance_rejection;  // --disturbance-rejection W:B_dB
  std::vector<CLI::Option*> spec_options;  // the five, in that order
};
void add_tune_command(CLI::App& app, TuneCommand& command);
// tune_outputs.cpp: --plot, --gnuplot, --export, --export-header, --export-memory.
void add_tune_output_flags(CLI::App& tune, TuneCommand& command);
// Before the run: fails at once on a missing gnuplot, a bad memory length, an export that cannot
// be made for these scenarios and settings, or --gnuplot / --export-memory without the output
// they are for. (The paths themselves are checked by run_tune's OutputPlan.)
void check_tune_outputs(const TuneCommand& command, const std::vector<Scenario>& scenarios, const SimOptions& options);
// After the result file is written: gains JSON, C header, figures; reports them unless --quiet.
// False when Ctrl-C stopped the figures (none written; the other outputs are complete).
bool write_tune_outputs(const TuneCommand& command, const nlohmann::json& result);
// `command_line` is recorded in the result file.
int run_tune(const TuneCommand& command, const std::string& command_line);
// deployable_preset.cpp: the uncertainty set of the run (--uncertainty, or with --deployable the
// default set), and the rest of the preset applied to a job built from the other flags (after
// its robust settings and thresholds). Throw InputError for a flag the preset refuses.
std::optional<UncertaintySet> deployable_uncertainty(const TuneCommand& command, const std::vector<Scenario>& scenarios);
void apply_deployable_preset(const TuneCommand& command, TuneJob& job);
// tune --plant (tune_plant.cpp): one optimiser on a plant's tasks; the result file in --out.
int run_tune_plant(const TuneCommand& command, const std::string& command_line);
// The problem tune --plant searches (tune_plant.cpp): its tasks, options, box, constraints and
// --uncertainty's training draws, with `evaluator` behind it (null: its own threads). Rank 0 and
// every MPI worker build it from the same flags, so a worker rebuilds rank 0's batches. Throws
// InputError.
std::unique_ptr<PlantTuningProblem> plant_tune_problem(const TuneCommand& command, BatchEvaluator* evaluator);

// `fopid_tune study`: K seeds of each optimiser (and variant) with the study statistics.
struct StudyCommand {
  ModelFlags model;
  PlantFlags plant;  // --plant: every run tunes a plant's controller (tune --plant's problem)
  std::string optimizer = "ea";
  int seeds = 15;
  std::uint64_t seed_base = 1;
  std::int64_t budget = 4000;
  int threads = 0;  // 0: all cores
  double rank_timeout_s = 60.0;  // under mpirun (mpi_startup.hpp)
  std::string bounds;
  std::string initial = "initial";
  int population = 0;
  std::string fix;
  std::string variants;
  RobustFlags robust;  // --samples, --risk, --draw-seed (with --uncertainty)
  double best_known = 0.0;
  std::string out_file = "results/study.json";
  std::string csv_file;
  std::string plot_dir;
  std::string gnuplot = "gnuplot";
  bool quiet = false;
  CLI::Option* gnuplot_option = nullptr;     // given: --plot must be too
  CLI::Option* best_known_option = nullptr;  // given or not
  std::string objectives;                    // --objectives (hidden): refused, with the reason
  CLI::Option* objectives_option = nullptr;
  // With --plant: the constraints of tune --plant on every run (tuning/plant_problem.hpp).
  bool require_stable = false;
  double min_phase_margin_deg = 0.0;
  double max_sensitivity = 0.0;
  std::vector<CLI::Option*> constraint_options;  // --max-sensitivity, --require-stable, --min-phase-margin
};
void add_study_command(CLI::App& app, StudyCommand& command);
// The job the flags describe, checked (StudyJob::validate); without observer or evaluator. Throws
// InputError. (An MPI worker builds its job so too.)
StudyJob study_job(const StudyCommand& command);
// `command_line` is recorded in the study file.
int run_study(const StudyCommand& command, const std::string& command_line);

// `fopid_tune plot FILE --out DIR` (a result file of tune or a metrics file of simulate), or
// `fopid_tune plot --gains G --scenario ... --out DIR`: the figures.
struct PlotCommand {
  std::string input_file;
  std::string gains;
  ModelFlags model;  // with --gains only
  PlantFlags plant;  // with --gains only: a plant's loop instead of the robot's
  std::string out_dir;
  std::string formats = "png,svg";
  std::string gnuplot = "gnuplot";
  CLI::App* app = nullptr;  // the subcommand, to tell the model flags given from their defaults
};
void add_plot_command(CLI::App& app, PlotCommand& command);
int run_plot(const PlotCommand& command);

// `fopid_tune eval`: candidate gains as JSON lines on stdin, one JSON answer line per candidate.
struct EvalCommand {
  ModelFlags model;
  PlantFlags plant;  // --plant: the candidates are a plant controller's gains
  std::string gains;  // --gains FILE: the controller the candidates are evaluated with
  int threads = 0;  // 0: all cores
  double rank_timeout_s = 60.0;  // under mpirun (mpi_startup.hpp)
  RobustFlags robust;      // --samples, --risk
  std::uint64_t seed = 1;  // --seed of the training draws (with --uncertainty)
};
void add_eval_command(CLI::App& app, EvalCommand& command);
int run_eval(const EvalCommand& command);

// `fopid_tune analyze --gains G [model flags] --out FILE`: loop margins and long-horizon probes.
struct AnalyzeCommand {
  ModelFlags model;
  VerdictFlags verdict;
  PlantFlags plant;
  std::string gains = "paper";
  double probe_horizon_s = 3600.0;
  int threads = 0;  // 0: all cores
  std::string out_file;
  std::string markdown_file;
  std::string plot_dir;  // --plot: the Bode, Nyquist and probe figures (loop_figures.hpp)
  std::string gnuplot = "gnuplot";
  CLI::Option* gnuplot_option = nullptr;
};
void add_analyze_command(CLI::App& app, AnalyzeCommand& command);
// `command_line` is recorded in the analysis file.
int run_analyze(const AnalyzeCommand& command, const std::string& command_line);

// `fopid_tune report RESULT.json... --figures DIR --out FILE.md`: the Markdown report.
struct ReportCommand {
  std::vector<std::string> result_files;
  std::string figures_dir;  // --figures; empty: a report without figures
  std::string out_file = "results/README.md";
  double settle_time_s = 20.0;
};
void add_report_command(CLI::App& app, ReportCommand& command);
// `program` (as typed: build/fopid_tune) starts the command recorded in the report.
int run_report(const ReportCommand& command, const std::string& program);

}  // namespace fopid::cli
