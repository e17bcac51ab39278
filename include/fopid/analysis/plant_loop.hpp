#pragma once
// The loop analysis of a transfer-function plant under its controller (docs/plants.md, "Loop
// analysis"): loop_margins of OpenLoop's plant kind, continuous and discrete (the loop the
// simulator runs at step h), with Mt, the noise sensitivity max |C S| and the Nyquist count with the
// plant's unstable poles.
//
// The band: from 1e-6 rad/s; its top (the radius of the contour's large arc) is 1e6 rad/s without
// dead time. With dead time e^{−jωL} the phase turns without end, and the count on a finite
// contour is the count of the whole half-plane only where |L| stays below 1 beyond it: the top is
// 100 × the lowest decade 10^k ≥ 1/L (k ≤ 6, and at most 3 decades above the first decade ≥ 1/L)
// above which |L(jω)| ≤ 1/2 over the next two decades. A loop with dead time whose |L| does not fall
// so (not strictly proper with |L(∞)| ≥ 1/2: a derivative order at or above the plant's relative
// order; or one just below it, |L| falling too slowly) has no such decade: its stability is not
// decided (an improper loop with dead time has infinitely many unstable closed-loop poles; one
// whose gain stays above 1/2 until the delay has turned its phase through ~1e5 rad is stable, if
// at all, only by its model at frequencies no model holds at, and its exact sweep would take
// seconds), and the margins are those of the band up to 1e3/L.
#include <nlohmann/json.hpp>

#include "fopid/analysis/loop_margins.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/model/transfer_function.hpp"

namespace fopid {

struct PlantLoopAnalysis {
  LoopMargins continuous, discrete;
  double sample_time_s = 0.0;
  double band_high_rad_s = 0.0;   // the continuous band's top
  bool stability_decided = true;  // false: see the file comment (then `stable` is false too)
};

// Throws InputError for bad gains, plant or step (OpenLoop), or a plant with poles on the
// stability boundary.
// Without `with_discrete` only the continuous loop is analysed (`discrete` left empty);
// `points_per_decade` is the base grid's density (LoopAnalysisSettings). Without `plant_peaks`
// the margins' Mt and max |C S| are left 0 (not searched for: a tuning constraint's analysis);
// every other value is the same bits.
PlantLoopAnalysis analyze_plant_loop(const SisoController& controller, const TransferFunction& plant, double sample_time_s,
                                     bool with_discrete = true, int points_per_decade = 100, bool plant_peaks = true);

// Throws analyze_plant_loop's InputError for a plant with poles on the stability boundary, for any
// controller, without analysing a loop: what a tuning checks before its search, whose result
// file records the optimum's analysis.
void check_plant_analysable(const TransferFunction& plant, double sample_time_s);

// {"continuous": plant_loop_margins_to_json, "discrete": …, "band_high_rad_s", "stability_decided"}.
nlohmann::json plant_loop_analysis_to_json(const PlantLoopAnalysis& analysis);

}  // namespace fopid
