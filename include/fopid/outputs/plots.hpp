#pragma once
// Figures of a tuning result, drawn with gnuplot (Debian package gnuplot-nox), as the paper's.
//
// From a result file alone (result_file.hpp) the closed loop is re-simulated, for every scenario,
// with the tuned gains (table1.optimal) and with the paper's gains, on the scenarios and settings
// the file records (torque limit included). Figures, each as PNG and/or SVG:
//
//   <id>_path       the path of the robot against the reference, both gains on the same axes
//                   (paper Figs. 7, 9, 11, 13, 15)
//   <id>_errors     the posture errors e_x, e_y (m) and e_θ (rad) against t (s), three panels,
//                   both gains on the same axes (paper Figs. 8, 10, 12, 14, 16)
//   convergence_cost              best cost against evaluations, one line per optimiser run,
//                                 logarithmic cost axis (paper Fig. 8)
//   convergence_parameters_<opt>  Kp, Ki, Kd and a, b of the best point against evaluations
//                                 (paper Fig. 6)
//
// The folder also keeps what drew them, so a figure can be restyled by hand and redrawn with
// `cd DIR && gnuplot plots.gp`: plots.gp and data/*.csv (the traces in the CSV layout of
// `fopid_tune simulate`, and data/convergence_<opt>.csv: evaluation,best_cost,Kp,Ki,Kd,a,b).
#include <string>
#include <vector>

#include "fopid/outputs/result_file.hpp"

namespace fopid {

struct PlotOptions {
  std::string gnuplot = "gnuplot";  // the program: a name looked up on PATH, or a path
  bool png = true;
  bool svg = true;
  std::string what = "plot folder";  // what named the folder (e.g. a flag), for messages

  // Throws InputError if no format is selected (png and svg both false).
  void validate() const;
  // "png", "svg" or "png,svg" (either order) into png/svg. Throws InputError naming `where`.
  void set_formats(const std::string& list, const std::string& where);
};

// The figures' base names (without extension) for a result, in the order they are drawn.
std::vector<std::string> figure_names(const ResultFile& result);

// Throws InputError unless `program` is an executable path or a name found on PATH; the
// message names the program (as PlotOptions::gnuplot) and the Debian package gnuplot-nox.
void require_gnuplot(const std::string& program);

// Re-simulates, writes data/*.csv and plots.gp into `out_dir` (created if missing), runs gnuplot
// there and checks that every figure was made. Returns the figure files written (paths inside
// `out_dir`, e.g. "circle_path.png"). Throws InputError for a missing gnuplot or an unwritable
// folder (before any file is written), std::runtime_error if gnuplot fails (with its message).
std::vector<std::string> plot_result(const ResultFile& result, const std::string& out_dir,
                                     const PlotOptions& options = {});

}  // namespace fopid
