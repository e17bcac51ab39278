#pragma once
// The tasks of one plant draw (model/plant_uncertainty.hpp) on their grids (docs/plants.md,
// "Robust tuning"): every draw keeps the nominal horizon, so the costs of all draws are integrals
// over the same time, and takes the step the nominal rule gives for its own dead time:
//   no --sample-time: siso_timing(drawn plant, horizon) (horizon/4000 reduced to L̃/m, m the
//     smallest whole number that makes the drawn dead time L̃ whole steps);
//   a given step h: h itself if L̃ is a whole number of them, else L̃/m for the smallest whole m
//     with L̃/m <= h;
// then the horizon rounded up to whole steps. A draw that leaves L as it is keeps the nominal grid.
#include <optional>
#include <vector>

#include "fopid/model/plant_uncertainty.hpp"
#include "fopid/sim/siso_scenario.hpp"

namespace fopid {

struct SisoDrawGrid {
  double horizon_s = 0.0;                // the nominal horizon: --horizon, else the default 20 τ
  std::optional<double> sample_time_s;   // --sample-time if given
};

SisoTiming drawn_siso_timing(const TransferFunction& drawn, const SisoDrawGrid& grid);

// The nominal tasks' scenarios with the drawn plant (the same limits, name and tasks) on the
// drawn grid. Throws InputError if the drawn plant breaks a rule.
std::vector<SisoScenario> draw_siso_scenarios(const std::vector<SisoScenario>& nominal, const PlantUncertainty& uncertainty,
                                              const DrawKey& key, const SisoDrawGrid& grid);

}  // namespace fopid
