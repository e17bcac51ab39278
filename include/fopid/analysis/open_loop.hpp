#pragma once
// The open loop of one idealised channel (docs/model.md §10). With exact cancellation every channel of
// the computed-torque law (and of the offset point, §9) is a double integrator driven by the
// FOPID's output, so the open loop is
//   continuous  L(s) = C(s) / s²,        C(s) = Kp + Ki s^−a + Kd s^b;
//   discrete    L(z) = C(z) G(z),         C(z) = Kp + Ki T0^a (1 − z⁻¹)^−a + Kd T0^−b (1 − z⁻¹)^b,
//                                         G(z) = T0² (z + 1) / (2 (z − 1)²),
// the discrete one as the controller runs: full-memory Grünwald–Letnikov operators at T0 and the
// double integrator under a zero-order hold (the acceleration held over each sample, as the
// torques are). Fractional powers are principal (branch cut on the negative real axis of s, and of
// 1 − z⁻¹, which stays in the right half-plane for |z| ≥ 1).
//
// On the stability boundary, s = jω or z = e^{jωT0} with 0 < ω (≤ π/T0), L is computed from
// closed forms in sin(ωT0/2) and cos(ωT0/2), without the cancellation of 1 − e^{−jωT0} at low ω.
//
// The loop as deployed (docs/model.md §11): a derivative filter multiplies the derivative term of
// C by F(s) = 1 / (1 + τf s), or in the discrete loop by F(z) = (1 − p) / (1 − p z⁻¹) with
// p = τf / (τf + T0) (the filter the controller runs); a latency of L samples multiplies the
// discrete L(z) by z^−L. The continuous form has no latency: it is the loop without its sampling.
// The torque-rate limit is not linear and is not in L.
//
// The loop of a transfer-function plant (docs/plants.md, "Loop analysis") is the second kind:
//   continuous  L(s) = C(s) G(s), G with its dead time e^{−Ls} (siso_controller, transfer_function);
//   discrete    the loop the simulator runs at step h: C and the plant's rational part both at
//               s_h = δ(e^{−jωh})/h, the BDF2 convolution quadrature's symbol, times the exact
//               delay e^{−jωL} (L a whole number of steps).
#include <complex>
#include <optional>
#include <string_view>

#include "fopid/control/gains.hpp"
#include "fopid/control/loop_elements.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/model/transfer_function.hpp"

namespace fopid {

enum class LoopDomain { continuous, discrete };
std::string_view to_string(LoopDomain domain);

// What the analysis samples (loop_margins, nyquist_stability, frequency_response).
struct LoopAnalysisSettings {
  // Lowest frequency analysed, rad/s; also the radius of the Nyquist contour's indentation
  // around the open loop's poles (s = ε e^{jφ} with ε = band_low, or z = 1 + |e^{jω T0} − 1| e^{jφ}).
  double band_low_rad_s = 1e-6;
  // Highest frequency, continuous domain only (the radius of the contour's large arc); the
  // discrete band always ends at the Nyquist frequency π/T0.
  double band_high_rad_s = 1e6;
  // Density of the base grid, logarithmic in ω; the grid is refined wherever the phase of L or of
  // 1 + L moves by more than π/8 between neighbours.
  int points_per_decade = 100;

  // Throws InputError naming the field: band_low > 0, finite, below band_high (continuous) or
  // below π/T0 (discrete); points_per_decade in [10, 10000].
  void validate(LoopDomain domain, double sample_time_s) const;
  // The top of the band: band_high_rad_s, or π/T0.
  double band_top_rad_s(LoopDomain domain, double sample_time_s) const;
};

class OpenLoop {
 public:
  // Throws InputError for gains that cannot be simulated (check_simulation_gains), a sample time
  // that is not a finite number > 0 (it is used by the discrete domain only, but always checked)
  // or bad loop elements.
  OpenLoop(const Gains& gains, LoopDomain domain, double sample_time_s, const LoopElements& loop = {});
  // The loop of a transfer-function plant. Throws InputError for bad gains or plant, a sample time
  // that is not a finite number > 0, or (discrete) a dead time that is not a whole number of steps.
  OpenLoop(const SisoController& controller, const TransferFunction& plant, LoopDomain domain, double sample_time_s);

  bool is_plant_loop() const { return plant_loop_.has_value(); }
  // The robot loop's gains (all 0 for a plant's loop).
  const Gains& gains() const { return gains_; }
  const LoopElements& loop() const { return loop_; }
  LoopDomain domain() const { return domain_; }
  double sample_time_s() const { return sample_time_s_; }

  // On the boundary: L(jω) or L(e^{jωT0}), ω in rad/s, > 0 (discrete: ≤ π/T0).
  std::complex<double> at_frequency(double omega_rad_s) const;
  // The controller alone there: C(jω) or C(e^{jωT0}).
  std::complex<double> controller_at_frequency(double omega_rad_s) const;
  // The phase of the plant part (1/s², or G z^−L) there, rad, continuous in ω: −π, or
  // −π − ωT0/2 − L ωT0.
  double plant_phase_rad(double omega_rad_s) const;
  // d ln L / d ln ω there: the real part is the slope of ln|L|, the imaginary part the slope of
  // the phase of L in rad per unit of ln ω.
  std::complex<double> log_slope(double omega_rad_s) const;
  // L at an offset δ from the open loop's pole, inside the region where closed-loop poles are
  // unstable: s = δ (Re δ ≥ 0), or z = 1 + δ (|1 + δ| ≥ 1). Accurate for small |δ|.
  std::complex<double> at_offset(std::complex<double> delta) const;
  // The open loop's denominator, whose zeros in the region are its unstable poles: the plant's
  // Σ a_i s^α_i at the boundary point of ω (at s_h, discrete) and at the offset δ of at_offset;
  // the robot loop's has none there (1).
  std::complex<double> denominator_at_frequency(double omega_rad_s) const;
  std::complex<double> denominator_at_offset(std::complex<double> delta) const;

 private:
  struct PlantLoop {
    SisoController controller;
    TransferFunction plant;           // with its dead time
    TransferFunction rational_part;   // without it
    int delay_steps = 0;              // L / h
    // C(jω) and G(jω) with their phase factors computed once (the same bits as
    // frequency_response): the sweep evaluates them at every sample.
    SisoControllerOnAxis controller_on_axis;
    TransferFunctionOnAxis plant_on_axis;
  };
  // The point of the s-plane where a plant loop's operators are evaluated for ω on the boundary,
  // and for z = 1 + δ off it (discrete), or jω and δ (continuous).
  std::complex<double> plant_s_at_frequency(double omega_rad_s) const;
  std::complex<double> plant_s_at_offset(std::complex<double> delta) const;
  // The dead time's factor there: e^{−jωL}, or z^−m.
  std::complex<double> plant_delay_at_offset(std::complex<double> delta) const;
  std::optional<PlantLoop> plant_loop_;
  struct Terms {
    std::complex<double> integral, derivative;
  };
  Terms terms_at_frequency(double omega_rad_s) const;
  // The derivative filter F at s = jω or z = e^{jωT0} (1 without a filter), and its
  // ω d ln F / dω there.
  std::complex<double> filter_at_frequency(double omega_rad_s) const;
  std::complex<double> filter_log_slope(double omega_rad_s) const;

  Gains gains_;
  LoopDomain domain_;
  double sample_time_s_;
  LoopElements loop_;
  DerivativeFilter filter_;  // the discrete filter's pole and gain
  double integral_scale_;    // Ki, or Ki T0^a
  double derivative_scale_;  // Kd, or Kd T0^−b
};

}  // namespace fopid
