#include "fopid/analysis/plant_loop.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/loop_margins_parts.hpp"
#include "fopid/analysis/nyquist.hpp"

namespace fopid {

namespace {

constexpr double kBandBottomRadS = 1e-6;
constexpr double kBandTopRadS = 1e6;
constexpr double kSmallLoopGain = 0.5;
constexpr int kCheckPoints = 200;  // over the two decades above a candidate top
// Decades above the first one >= 1/L that may serve as the band's top: beyond them the delay has
// turned the phase through more than ~1e5 rad before |L| falls below 1/2, a loop whose stability
// rests on its model at frequencies a thousand times beyond 1/L (file comment).
constexpr int kMaxDecadesAboveDelay = 3;

// The continuous band's top for `loop` (file comment); none when no decade qualifies.
std::optional<double> band_top(const OpenLoop& loop, double delay_s) {
  if (delay_s == 0.0) return kBandTopRadS;
  const int first = static_cast<int>(std::ceil(std::log10(1.0 / delay_s)));
  for (int k = first; k <= std::min(6, first + kMaxDecadesAboveDelay); ++k) {
    const double top = std::pow(10.0, k);
    bool small = true;
    for (int i = 0; i <= kCheckPoints && small; ++i) {
      small = std::abs(loop.at_frequency(top * std::pow(100.0, static_cast<double>(i) / kCheckPoints))) <= kSmallLoopGain;
    }
    if (small) return 100.0 * top;  // the end of the stretch checked
  }
  return std::nullopt;
}

}  // namespace

PlantLoopAnalysis analyze_plant_loop(const SisoController& controller, const TransferFunction& plant, double sample_time_s,
                                     bool with_discrete, int points_per_decade, bool plant_peaks) {
  PlantLoopAnalysis analysis;
  analysis.sample_time_s = sample_time_s;
  const OpenLoop continuous(controller, plant, LoopDomain::continuous, sample_time_s);
  const std::optional<double> top = band_top(continuous, plant.delay_s);
  LoopAnalysisSettings settings;
  settings.band_low_rad_s = kBandBottomRadS;
  settings.points_per_decade = points_per_decade;
  settings.band_high_rad_s = top.value_or(1e3 / plant.delay_s);
  analysis.band_high_rad_s = settings.band_high_rad_s;
  analysis.stability_decided = top.has_value();
  analysis.continuous = loop_margins_of(continuous, settings, plant_peaks);
  if (!analysis.stability_decided) analysis.continuous.nyquist.stable = false;
  if (!with_discrete) return analysis;
  const OpenLoop discrete(controller, plant, LoopDomain::discrete, sample_time_s);
  LoopAnalysisSettings discrete_settings;
  discrete_settings.band_low_rad_s = kBandBottomRadS;
  discrete_settings.points_per_decade = points_per_decade;
  analysis.discrete = loop_margins_of(discrete, discrete_settings, plant_peaks);
  return analysis;
}

void check_plant_analysable(const TransferFunction& plant, double sample_time_s) {
  // The open-loop count depends on the plant's denominator alone: a proportional controller will do.
  SisoController proportional;
  proportional.gains = {1.0, 0.0, 0.0, 1.0, 1.0};
  LoopAnalysisSettings settings;
  settings.band_low_rad_s = kBandBottomRadS;
  settings.band_high_rad_s = kBandTopRadS;
  open_loop_unstable_poles(OpenLoop(proportional, plant, LoopDomain::continuous, sample_time_s), settings);
}

nlohmann::json plant_loop_analysis_to_json(const PlantLoopAnalysis& analysis) {
  return {{"continuous", plant_loop_margins_to_json(analysis.continuous)},
          {"discrete", plant_loop_margins_to_json(analysis.discrete)},
          {"sample_time_s", analysis.sample_time_s},
          {"band_high_rad_s", analysis.band_high_rad_s},
          {"stability_decided", analysis.stability_decided}};
}

}  // namespace fopid
