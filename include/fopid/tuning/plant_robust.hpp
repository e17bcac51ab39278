#pragma once
// Robust tuning on a transfer-function plant (docs/plants.md, "Robust tuning"): the plant-parameter
// uncertainty (model/plant_uncertainty.hpp), how many training draws score each candidate, the risk
// measure over their costs, and how many held-out draws judge the optimum afterwards — the robot's
// scheme (robust_settings.hpp) on the plant's draws.
//
// One draw's cost is the criterion summed over the tasks, each run on the drawn plant and its grid
// (sim/siso_draw.hpp); a candidate's cost is `risk` of its M training draw costs, in draw index
// order. Every candidate is scored on the same M draws (common random numbers): training draw d is
// DrawKey{D, training, d}, held-out draw d DrawKey{D, validation, d} (an independent stream, never
// seen by the search), D the draw seed (--draw-seed, else tune's --seed).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/model/plant_uncertainty.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/sim/siso_draw.hpp"
#include "fopid/tuning/robust_settings.hpp"

namespace fopid {

struct PlantRobustSettings {
  PlantUncertainty uncertainty;
  SisoDrawGrid grid;
  std::int64_t samples = kDefaultRobustSamples;             // M, in [1, kMaxRobustSamples]
  RiskMeasure risk = default_robust_risk();
  std::int64_t validation_draws = kDefaultValidationDraws;  // N, in [0, kMaxValidationDraws]
  std::uint64_t draw_seed = 1;                              // D

  // Throws InputError naming the field (RobustSettings' messages).
  void validate() const;
  // {"uncertainty": {"K": 0.2, …}, "samples", "risk", "draw_seed", "horizon_s", "sample_time_s"}.
  nlohmann::json to_json() const;
};

// The held-out judgement of one gain set: draw d's cost and whether some task diverged on it.
struct PlantValidation {
  std::vector<double> costs;
  std::vector<char> diverged;
  CostSummary summary;             // of `costs` (zero if there are none)
  double diverged_fraction = 0.0;  // diverged draws / draws scored
  std::size_t worst_draw = 0;      // the index of the highest cost (the first, for ties)
};

// The summary, diverged fraction and worst draw of `costs` and `diverged`.
PlantValidation summarize_plant_validation(std::vector<double> costs, std::vector<char> diverged);

}  // namespace fopid
