#pragma once
// Figures of closed loops and of tuning results, drawn with gnuplot (Debian package gnuplot-nox),
// as the paper's.
//
// What is drawn (a FigureSubject): gains on scenarios, re-simulated with the settings given —
// from a tuning result (its optimum table1.optimal, on the scenarios and settings the file
// records, torque limit included), from a metrics file of `fopid_tune simulate`, or from gains
// and scenarios named on the command line — beside the paper's gains. Figures, each as PNG
// and/or SVG:
//
//   <id>_path       the path of the robot against the reference, both gains on the same axes,
//                   with equal scales on x and y; a path much longer one way than the other
//                   (a side ratio over kFreeAspectRatio, e.g. the 6 m by 0.1 m line) is drawn
//                   on a square plot with the short side stretched, and the title says so
//                   (paper Figs. 7, 9, 11, 13, 15 for the paper's scenarios)
//   <id>_errors     the posture errors e_x, e_y (m) and e_θ (rad) against t (s), three panels,
//                   both gains on the same axes (paper Figs. 8, 10, 12, 14, 16)
//   <id>_torques    the wheel torques the actuators apply (after the torque limit, before the
//                   disturbance) against t, one panel per wheel, both gains, the peak |τ| of
//                   each in the title and the limit as lines at ±τmax where it has one value
// and for a tuning result:
//   convergence_cost              two panels against evaluations, one line per optimiser run
//                                 (each its own colour and dash, line_styles.hpp): the best
//                                 cost, logarithmic axes (paper Fig. 6c); and the regret, the
//                                 best cost less the job's final best, on a log axis (a regret
//                                 of 0 drawn on a dotted floor), where the end of a run shows
//   convergence_parameters_<opt>  Kp, Ki, Kd and a, b of the best point against evaluations
//                                 (paper Fig. 6a, b)
//   pareto_front                  of a multi-objective result with a front: the front (tracking
//                                 criterion against effort, log scales when all positive), its
//                                 knee circled, and each reference (the paper's gains, every
//                                 --reference-gains set) as a marker of its own; data
//                                 data/pareto_front.csv and data/pareto_references.csv
//                                 (criterion,effort,Kp,Ki,Kd,a,b)
// Every title's second line states the setting: criterion, fractional operator, control law and
// the torque limit the figure's runs applied. A robust result's figures of its nominal robot
// say "nominal robot, no torque limit (the robust tuning's draws: τmax 0.5 N·m)", its convergence
// and held-out figures "drawn robots, τmax 0.5 N·m" (the uncertainty set's limit, or each
// scenario's own where the set gives none). The figures of an interrupted result say so in their
// titles and in the legend of each interrupted run (result_status.hpp). Legends print four
// significant digits, and 0 for a parameter below 1e-6.
//
// The folder also keeps what drew them, so a figure can be restyled by hand and redrawn with
// `cd DIR && gnuplot plots.gp`: plots.gp and data/*.csv (the traces in the CSV layout of
// `fopid_tune simulate`, and data/convergence_<opt>.csv: evaluation,best_cost,Kp,Ki,Kd,a,b).
// Everything is written at once through an OutputFolder (support/output_folder.hpp): gnuplot
// draws in a staging folder, and only a complete set of figures is moved into DIR; the files
// an earlier plot into DIR wrote and this one did not are removed.
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

// The colours of the figures, as the report names them.
inline constexpr const char* kGainsColourName = "blue";
inline constexpr const char* kPaperColourName = "orange";
// Beyond this ratio of the longer to the shorter side of a path, its figure drops equal scales.
inline constexpr double kFreeAspectRatio = 5.0;

struct FigureSubject {
  std::string source;               // what the figures are drawn from, for titles and messages
  std::vector<Scenario> scenarios;  // in the order drawn
  SimOptions options;               // record_trace is ignored
  Gains gains;                      // drawn in blue
  std::string gains_name;           // their legend entry: "tuned (ea)", "gains"
  std::optional<ResultFile> result;  // a tuning result: convergence figures, interruption marks
};

// The optimum of a tuning result.
FigureSubject figures_of_result(const ResultFile& result);
// Given gains (from a metrics file of `simulate` or the command line) on given scenarios.
FigureSubject figures_of_gains(std::vector<Scenario> scenarios, const SimOptions& options, const Gains& gains,
                               std::string source);
// The subject of a file: a result file of `tune` (figures_of_result) or a metrics file of
// `simulate` (its gains, scenarios and settings). Throws InputError naming the file and, for a
// file that is neither, what each kind holds.
FigureSubject figures_of_file(const std::string& path);

struct PlotOptions {
  std::string gnuplot = "gnuplot";  // the program: a name looked up on PATH, or a path
  bool png = true;
  bool svg = true;
  std::string what = "plot folder";  // what named the folder (e.g. a flag), for messages
  // Not null: once set (by SIGINT), plotting stops, gnuplot is ended and PlotInterrupted thrown;
  // nothing is left in the folder.
  const std::atomic<bool>* stop_flag = nullptr;

  // Throws InputError if no format is selected (png and svg both false).
  void validate() const;
  // "png", "svg" or "png,svg" (either order) into png/svg. Throws InputError naming `where`.
  void set_formats(const std::string& list, const std::string& where);
};

class PlotInterrupted : public std::runtime_error {
 public:
  PlotInterrupted() : std::runtime_error("interrupted; no figure written") {}
};

// Whether a result gets the pareto_front figure: it is multi-objective with a non-empty front.
bool has_pareto_figure(const ResultFile& result);

// The figures' base names (without extension), in the order they are drawn.
std::vector<std::string> figure_names(const FigureSubject& subject);
std::vector<std::string> figure_names(const ResultFile& result);

// Throws InputError unless `program` is an executable path or a name found on PATH; the
// message names the program (as PlotOptions::gnuplot) and the Debian package gnuplot-nox.
void require_gnuplot(const std::string& program);

// Re-simulates, writes data/*.csv and plots.gp, runs gnuplot and checks that every figure was
// made, then moves all of it into `out_dir` (created if missing). Returns the figure files
// written (names inside `out_dir`, e.g. "circle_path.png"). Throws InputError, with nothing
// written, for a missing gnuplot, an unwritable folder, data with nothing to draw (a scenario
// that diverges at its first sample, a run without history) and a gnuplot that fails (with its
// own message: "PlotOptions::gnuplot = PROGRAM: failed with status 1 on plots.gp: ...");
// PlotInterrupted
// if options.stop_flag is set.
std::vector<std::string> plot_figures(const FigureSubject& subject, const std::string& out_dir,
                                      const PlotOptions& options = {});
// plot_figures(figures_of_result(result), ...).
std::vector<std::string> plot_result(const ResultFile& result, const std::string& out_dir,
                                     const PlotOptions& options = {});

}  // namespace fopid
