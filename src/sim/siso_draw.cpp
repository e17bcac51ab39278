#include "fopid/sim/siso_draw.hpp"

#include <algorithm>
#include <cmath>

namespace fopid {

SisoTiming drawn_siso_timing(const TransferFunction& drawn, const SisoDrawGrid& grid) {
  if (!grid.sample_time_s) return siso_timing(drawn, grid.horizon_s);
  double h = *grid.sample_time_s;
  const double L = drawn.delay_s;
  if (L > 0.0) {
    const double per_delay = L / h;
    if (std::abs(per_delay - std::round(per_delay)) > 1e-9 * std::max(1.0, per_delay)) h = L / std::ceil(per_delay - 1e-9);
  }
  return siso_timing(drawn, std::ceil(grid.horizon_s / h - 1e-9) * h, h);
}

std::vector<SisoScenario> draw_siso_scenarios(const std::vector<SisoScenario>& nominal, const PlantUncertainty& uncertainty,
                                              const DrawKey& key, const SisoDrawGrid& grid) {
  std::vector<SisoScenario> out;
  if (nominal.empty()) return out;
  SisoPlant plant = nominal.front().plant;
  plant.transfer = draw_plant(uncertainty, plant.transfer, key).transfer;
  plant.validate("the drawn plant");
  const SisoTiming timing = drawn_siso_timing(plant.transfer, grid);
  for (const SisoScenario& s : nominal) {
    SisoScenario drawn{plant, s.task, timing};
    drawn.validate("the drawn plant");
    out.push_back(std::move(drawn));
  }
  return out;
}

}  // namespace fopid
