#pragma once
// The figures of an analysis (`fopid_tune analyze --plot DIR`, or `fopid_tune plot ANALYSIS.json
// --out DIR`), drawn with gnuplot, each as PNG and/or SVG: the Bode and Nyquist plots of the
// idealised channel's open loop L (docs/model.md §10), continuous and discrete, and one figure of
// each scenario's long-horizon probe (probe.hpp):
//
//   bode_continuous, bode_discrete        |L| (dB) and ∠L (°) against ω (rad/s, log axis), the
//                                         gain crossover and the phase margin marked;
//   nyquist_continuous, nyquist_discrete  L in the complex plane around the critical point −1,
//                                         clipped to |L| <= 10 (the double integrator's 1/ω²
//                                         goes far off), with the unit circle;
//   probe_<scenario>                      the lateral error |e_lat| of the probe's run against t
//                                         (the largest of each second, log axis), the transient
//                                         the fit skips shaded, the envelopes of the windows the
//                                         fit uses and the Theil–Sen line through them, and the
//                                         verdict (stable, or the growth rate and doubling time,
//                                         or where it diverged) in the title.
// The band of the loop figures: 10⁻² to 10² rad/s (continuous), 10⁻² rad/s to π/T0 (discrete),
// 600 frequencies. The probes are run again from the gains, scenarios and settings (the same run
// as the analysis's, bit for bit). The folder also keeps data/loop_<domain>.csv
// (omega,magnitude,phase_deg,real,imag), data/probe_<scenario>.csv (t_s,lateral_error_m),
// data/probe_<scenario>_windows.csv (mid_time_s,envelope_m) and _fit.csv (the fitted line's ends)
// and loops.gp, to redraw by hand; written at once through an OutputFolder.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/analysis/probe.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/outputs/plots.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

struct AnalysisFigureSubject {
  Gains gains;
  double sample_time_s = 0.0;
  std::string title;                // heads each figure: the gains and the control law
  std::vector<Scenario> scenarios;  // the probes' scenarios, in order; none: no probe figures
  SimOptions options;               // the probes' settings (record_trace is ignored)
  ProbeSettings probe;
};

// The subject of an analysis of given gains: the title names the gains, the law and T0.
AnalysisFigureSubject analysis_figures_of(const Gains& gains, double sample_time_s, std::vector<Scenario> scenarios,
                                          const SimOptions& options, const ProbeSettings& probe);
// The subject of an analysis file of `fopid_tune analyze`: its gains, T0, settings, scenarios and
// probe horizon. Throws InputError naming the file and the field for one that is not an analysis.
AnalysisFigureSubject analysis_figures_of_file(const nlohmann::json& analysis, const std::string& source);

// The figures' base names, in the order drawn: the four loop figures, then probe_<scenario>.
std::vector<std::string> analysis_figure_names(const AnalysisFigureSubject& subject);

// Throws InputError for a missing gnuplot, an unwritable folder, bad gains or T0, or a failing
// gnuplot; PlotInterrupted on a stop. Returns the figure files written.
std::vector<std::string> plot_analysis_figures(const AnalysisFigureSubject& subject, const std::string& out_dir,
                                               const PlotOptions& options = {});

// Whether `path` is a JSON file with the analysis schema (false for anything else: the caller's
// other reader names what is wrong).
bool is_analysis_file(const std::string& path);
// plot_analysis_figures of the analysis file at `path`.
std::vector<std::string> plot_analysis_path(const std::string& path, const std::string& out_dir,
                                            const PlotOptions& options = {});

}  // namespace fopid
