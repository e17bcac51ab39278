#pragma once
// Frequency-domain specifications of a plant loop L(jω) = C(jω) G(jω) (Monje, Vinagre, Feliu and
// Chen 2008, as posed in the FOTF toolbox's c9mfpid functions; docs/benchmarks.md):
//   crossover       |L(jωc)| = 1
//   phase margin    ∠L(jωc) = −π + φm
//   flat phase      d∠L/d ln ω = 0 at ωc (iso-damping; Im of d ln L/d ln ω, in rad per unit of ln ω)
//   noise           |T(jωt)| <= A dB,   T = L/(1 + L)       (optional)
//   disturbance     |S(jωs)| <= B dB,   S = 1/(1 + L)       (optional)
// As a search: the equalities' residuals, r1 = ln|L(jωc)|, r2 = ∠L(jωc) + π − φm wrapped to
// (−π, π], r3 = Im d ln L/d ln ω (when flat), are driven to zero by minimising the largest,
// max(|r1|, |r2|, |r3|) (the tightest specification is the objective); an inequality broken by
// v dB makes the cost kSpecInfeasible + v, after every candidate that keeps them. (FOTF's
// "flat phase" residual is ∠(dL/ds) at jωc, which is zero only at φm = 90°; this is the true
// condition d∠L/dω = Re(L'/L)·… = 0, the one the published designs meet.)
#include <optional>
#include <string>

#include "fopid/control/siso_controller.hpp"
#include "fopid/model/transfer_function.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

struct FrequencyBound {  // |X(jω)| <= limit_db at ω
  double omega_rad_s = 0.0;
  double limit_db = 0.0;
};

struct FrequencySpecs {
  double crossover_rad_s = 0.0;
  double phase_margin_deg = 0.0;
  bool flat_phase = false;
  std::optional<FrequencyBound> noise_rejection;        // on T
  std::optional<FrequencyBound> disturbance_rejection;  // on S

  // Throws InputError naming the field (FrequencySpecs::crossover_rad_s, …): crossover finite and
  // > 0, phase margin in (0, 180), each bound's frequency finite and > 0 and its limit finite.
  void validate() const;
};

// "W:A_dB" (e.g. "10:-20") as a FrequencyBound; InputError "<flag> = "…": expected W:A_dB …".
FrequencyBound parse_frequency_bound(const std::string& text, const std::string& flag);

struct FrequencySpecResiduals {
  double magnitude = 0.0;       // ln|L(jωc)|
  double phase_rad = 0.0;       // ∠L(jωc) + π − φm, wrapped
  double slope_rad = 0.0;       // Im d ln L/d ln ω at ωc (0 when not asked)
  double noise_excess_db = 0.0;        // max(0, 20 log10|T(jωt)| − A)
  double disturbance_excess_db = 0.0;  // max(0, 20 log10|S(jωs)| − B)
};

FrequencySpecResiduals frequency_spec_residuals(const SisoController& controller, const TransferFunction& plant,
                                                const FrequencySpecs& specs);

inline constexpr double kSpecInfeasible = 1000.0;
// max(|r1|, |r2|, |r3|), capped below kSpecInfeasible, or kSpecInfeasible + the excess in dB.
double frequency_spec_cost(const FrequencySpecResiduals& residuals);

// The search of a controller's gains for the specifications: no simulation, the cost above.
class FrequencySpecProblem : public Problem {
 public:
  FrequencySpecProblem(TransferFunction plant, SisoControllerSpec controller, FrequencySpecs specs, Bounds bounds,
                       std::int64_t budget);

 protected:
  void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) override;

 private:
  TransferFunction plant_;
  SisoControllerSpec controller_;
  FrequencySpecs specs_;
};

}  // namespace fopid
