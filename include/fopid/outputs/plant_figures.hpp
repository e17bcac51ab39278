#pragma once
// The figures of a transfer-function plant's loop (`fopid_tune plot --plant P --gains G --out DIR`,
// or `plot FILE --out DIR` on a metrics file of `simulate --plant` or a result of `tune --plant`),
// drawn with gnuplot in the style of the robot's loop figures (loop_figures.hpp), each as PNG
// and/or SVG:
//
//   <task>_response   the task's run, re-simulated from the recorded loop (sim/siso_simulate):
//                     top, the output y and the reference r (and the load d of a load task)
//                     against t; bottom, the plant input u after the actuator's limits, the
//                     limits drawn where there are some; the cost, overshoot and 2 % settling
//                     time in the title
//   bode              |L| (dB) and ∠L (°) of the exact L(jω) = C(jω) G(jω) (dead time included)
//                     against ω, and of the discrete loop the simulator runs (dashed, up to π/h);
//                     the gain crossover, the phase margin (an arrow from −180° to ∠L(jωc)) and
//                     the upper gain margin (an arrow from |L| to 0 dB at the phase crossover)
//                     marked, Ms, Mt and the closed loop's stability in the title
//   nyquist           L(jω) around −1, the unit circle and the circle |1 + L| = 1/Ms (the
//                     nearest approach, at Ms's frequency), clipped to |L| <= 10
//
// The band of the loop figures: from 10^-3 to 10^2 times the crossover (decades, within the
// analysis's band; 10^-3/τ to 10^2/τ without a crossover, τ the plant's time scale), 800
// frequencies. The margins are analysis/plant_loop's, the same numbers as `analyze --plant`'s.
// The folder keeps data/<task>.csv (the CSV of `simulate --plant`), data/loop_continuous.csv and
// data/loop_discrete.csv (omega,magnitude,phase_deg,real,imag) and plots.gp, to redraw by hand;
// written at once through an OutputFolder (nothing is left on a failure or a stop).
#include <string>
#include <vector>

#include "fopid/outputs/plant_record.hpp"
#include "fopid/outputs/plots.hpp"

namespace fopid {

// The figures' base names, in the order drawn: <task>_response for each task, bode, nyquist.
std::vector<std::string> plant_figure_names(const PlantRecord& loop);

// Throws InputError for a missing gnuplot, an unwritable folder, a loop the analysis refuses (a
// plant with poles on the imaginary axis) or a failing gnuplot; PlotInterrupted on a stop.
// Returns the figure files written (names inside `out_dir`).
std::vector<std::string> plot_plant_figures(const PlantRecord& loop, const std::string& out_dir,
                                            const PlotOptions& options = {});

}  // namespace fopid
