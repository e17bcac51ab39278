#pragma once
// The loop figures of an analysis (`fopid_tune plot ANALYSIS.json --out DIR`), drawn with
// gnuplot: the Bode and Nyquist plots of the idealised channel's open loop L (docs/model.md §10),
// continuous and discrete, each as PNG and/or SVG:
//
//   bode_continuous, bode_discrete        |L| (dB) and ∠L (°) against ω (rad/s, log axis), the
//                                         gain crossover and the phase margin marked;
//   nyquist_continuous, nyquist_discrete  L in the complex plane around the critical point −1,
//                                         clipped to |L| <= 10 (the double integrator's 1/ω²
//                                         goes far off), with the unit circle.
// The band: 10⁻² to 10² rad/s (continuous), 10⁻² rad/s to π/T0 (discrete), 600 frequencies.
// The folder also keeps data/loop_<domain>.csv (omega,magnitude,phase_deg,real,imag) and
// loops.gp, to redraw by hand; written at once through an OutputFolder.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/control/loop_elements.hpp"
#include "fopid/outputs/plots.hpp"

namespace fopid {

std::vector<std::string> loop_figure_names();

// `title` heads each figure (the gains and the controller); `loop`'s derivative filter and
// latency are in L (open_loop.hpp). Throws InputError for a missing gnuplot, an unwritable
// folder, bad gains or T0, or a failing gnuplot; PlotInterrupted on a stop.
std::vector<std::string> plot_loop_figures(const Gains& gains, double sample_time_s, const LoopElements& loop,
                                           const std::string& title, const std::string& out_dir,
                                           const PlotOptions& options = {});

// The same for an analysis file of `fopid_tune analyze` (its gains, T0, controller and loop
// elements). Throws
// InputError naming the file for one that is not an analysis.
std::vector<std::string> plot_analysis_file(const nlohmann::json& analysis, const std::string& source,
                                            const std::string& out_dir, const PlotOptions& options = {});

// Whether `path` is a JSON file with the analysis schema (false for anything else: the caller's
// other reader names what is wrong).
bool is_analysis_file(const std::string& path);
// plot_analysis_file of the file at `path`.
std::vector<std::string> plot_analysis_path(const std::string& path, const std::string& out_dir,
                                            const PlotOptions& options = {});

}  // namespace fopid
