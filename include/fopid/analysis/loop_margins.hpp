#pragma once
// Loop margins of the idealised channel (docs/model.md §10), continuous or discrete (OpenLoop):
//   gain crossover ωc      the highest ω where |L| falls through 1 (from above, as ω grows);
//   phase margin           PM = 180° + ∠L(ωc), wrapped to (−180°, 180°], with ∠L the phase
//                          followed continuously along ω from the band's bottom (where it starts
//                          as arg C + the plant's −180°, or −180° − ωT0/2);
//   gain margins           at the phase crossovers (∠L = −180° + k 360°) nearest to ωc:
//                          upper, the first above ωc: −20 log10 |L| > 0 dB, the factor by which
//                          the loop gain may grow; lower, the last below ωc: −20 log10 |L| < 0 dB,
//                          the factor (10^{dB/20} < 1) by which it may shrink (a loop that is only
//                          conditionally stable, as with a large integral order). Empty where
//                          there is no such crossover;
//   Ms                     max |1/(1 + L)| over the band: the maximum over a base grid refined
//                          where the phase of 1 + L moves fast, each local maximum within 10 % of
//                          the grid's largest refined by golden-section search in ln ω;
//   phase slope at ωc      d∠L/d log10 ω in degrees per decade, from the analytic d ln L/d ln ω
//                          (flat phase around ωc: iso-damping);
//   stability              the Nyquist count (nyquist.hpp), on the same sweep.
// Crossovers are refined by bisection in ln ω to ~1e-15 relative. A pure function of the gains,
// the domain, T0 and the settings; the crossover, margins and slope are empty when |L| never
// falls through 1 in the band.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/analysis/nyquist.hpp"
#include "fopid/analysis/open_loop.hpp"

namespace fopid {

struct LoopMargins {
  LoopDomain domain = LoopDomain::continuous;
  std::optional<double> crossover_rad_s;
  std::optional<double> phase_margin_deg;
  std::optional<double> phase_slope_deg_per_decade;
  std::optional<double> gain_margin_upper_db;
  std::optional<double> upper_phase_crossover_rad_s;
  std::optional<double> gain_margin_lower_db;
  std::optional<double> lower_phase_crossover_rad_s;
  double max_sensitivity = 0.0;  // +inf when 1 + L vanishes on the band (marginal loop)
  double max_sensitivity_rad_s = 0.0;
  // A plant's loop only (0 for the robot's): Mt = max |L/(1 + L)| and the noise sensitivity
  // max |C/(1 + L)| over the band, found as Ms is; +inf when the loop is marginal.
  double max_complementary_sensitivity = 0.0;
  double max_complementary_sensitivity_rad_s = 0.0;
  double max_noise_sensitivity = 0.0;
  double max_noise_sensitivity_rad_s = 0.0;
  NyquistResult nyquist;
};

// Throws InputError for bad settings (LoopAnalysisSettings::validate).
LoopMargins loop_margins(const OpenLoop& loop, const LoopAnalysisSettings& settings = {});

// The record: {"crossover_rad_s", "phase_margin_deg", "gain_margin_upper_db",
// "gain_margin_lower_db", "max_sensitivity", "phase_slope_deg_per_decade"} with null where a value
// is missing (and for an infinite Ms), plus the phase crossovers, the frequency of Ms and
// {"stable", "unstable_closed_loop_poles", "marginal"}.
nlohmann::json margins_to_json(const LoopMargins& margins);

// A plant loop's record: margins_to_json plus "max_complementary_sensitivity",
// "max_noise_sensitivity" (null if infinite), their frequencies and "open_loop_unstable_poles".
nlohmann::json plant_loop_margins_to_json(const LoopMargins& margins);

// One frequency of a Bode or Nyquist figure.
struct FrequencyPoint {
  double omega_rad_s;
  double magnitude;  // |L|
  double phase_deg;  // ∠L, continuous along ω, on the branch loop_margins uses
  double real, imag;  // L
};

// `count` >= 2 frequencies spaced logarithmically from `low` to `high` (rad/s, inside the band of
// the settings). Throws InputError for bad settings or a range outside the band.
std::vector<FrequencyPoint> frequency_response(const OpenLoop& loop, double low_rad_s, double high_rad_s,
                                               std::size_t count, const LoopAnalysisSettings& settings = {});

}  // namespace fopid
