#pragma once
// The controllers of a transfer-function plant (docs/plants.md, "Controllers"), on the error
// e = r − y, each with its exact frequency response and its discrete form at a sample time:
//
//   fopid         the parallel FOPID  C(s) = Kp + Ki s^−a + Kd s^b,  gains Kp, Ki, Kd, a, b;
//                 with a derivative filter of time constant Tf:  Kp + Ki s^−a + Kd s^b/(Tf s + 1)
//   fopid_series  the series form of the process-control literature (Padula and Visioli 2011)
//                 C(s) = Kp (Ti s + 1)/(Ti s) · (Td s^ν + 1)/((Td/N) s^ν + 1),
//                 gains Kp, Ti, Td, nu, N
//
// The five numbers travel as a ParameterVector in the order named by siso_parameter_names (the
// optimisers' vector). Rules: every gain finite; fopid: Kp, Ki, Kd of any sign, a, b in (0, 2];
// fopid_series: Kp of any sign, Ti > 0, Td >= 0, nu in (0, 2], N > 0; Tf > 0 (fopid only).
// Fractional powers are principal (jω)^p = ω^p e^{jpπ/2}.
//
// The discrete controller at step h is the second-order convolution quadrature of C
// (convolution_quadrature.hpp): C = A(s)/B(s) with A, B sums of powers of s, and
//   u_n = (A_0 e_n + Σ_{j≥1} A_j e_{n−j} − Σ_{j≥1} B_j u_{n−j}) / B_0,
// A_j and B_j the weights of A(δ(ζ)/h) and B(δ(ζ)/h): fopid A = Kp + Ki s^−a + Kd s^b, B = 1
// (with the filter A = (Kp + Ki s^−a)(Tf s + 1) + Kd s^b, B = Tf s + 1); fopid_series
// A = Kp (Ti s + 1)(Td s^ν + 1), B = Ti s ((Td/N) s^ν + 1). Its frequency response is
// C(δ(e^{−jωh})/h) (discrete_frequency_response). The sums over the history run in the order of
// control/summation.hpp, the one the lock-step simulator uses (sim/siso_simulate).
#include <array>
#include <complex>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fopid/control/gains.hpp"

namespace fopid {

enum class SisoControllerForm { fopid, fopid_series };

std::string_view to_string(SisoControllerForm form);
// Throws InputError "<where> = "x": unknown controller form (expected one of: fopid, fopid_series)".
SisoControllerForm siso_controller_form_from_string(const std::string& name, const std::string& where);
const std::vector<std::string>& siso_controller_form_names();
// The gains' names in ParameterVector order: Kp, Ki, Kd, a, b or Kp, Ti, Td, nu, N.
const std::array<std::string_view, kParameterCount>& siso_parameter_names(SisoControllerForm form);

// What stays fixed while gains are tuned: the form and the derivative filter.
struct SisoControllerSpec {
  SisoControllerForm form = SisoControllerForm::fopid;
  std::optional<double> derivative_filter_s;  // Tf of fopid's filter; none: no filter

  // Throws InputError "<where>: derivative_filter_s = 0: must be > 0", or for a filter on
  // fopid_series (whose derivative has its own filter, N).
  void validate(const std::string& where) const;
  bool operator==(const SisoControllerSpec&) const = default;
};

// "" if `value` keeps the rule of parameter `index` of `form`, else the rule, e.g. "must be in
// (0, 2]" (the box of a search and gains to simulate follow it alike).
std::string siso_parameter_rule_error(SisoControllerForm form, std::size_t index, double value);

struct SisoController {
  SisoControllerSpec spec;
  ParameterVector gains{};  // in siso_parameter_names(spec.form) order

  // Throws InputError "<where> Ti = 0: must be > 0" for the first gain that breaks its rule.
  void validate(const std::string& where) const;

  // C(s) at any s (principal powers), C(jω) for ω > 0 from the polar form, and d ln C/d ln ω there.
  std::complex<double> at(std::complex<double> s) const;
  std::complex<double> frequency_response(double omega_rad_s) const;
  std::complex<double> log_slope(double omega_rad_s) const;
  // The discrete controller's response at ω (0 < ω <= π/h): C(δ(e^{−jωh})/h).
  std::complex<double> discrete_frequency_response(double omega_rad_s, double step_s) const;
  // The order of C's pole at s = 0: a (fopid with Ki ≠ 0), 1 (fopid_series), 0 (Kp ≠ 0, Ki = 0), −b
  // (a pure derivative), for the indentation of a Nyquist contour.
  double origin_pole_order() const;

  bool operator==(const SisoController&) const = default;
};

// C(jω) at many ω (a loop analysis evaluates it at some 10^4 frequencies): frequency_response's
// value bit for bit, with the phase factors e^{jpπ/2} of its powers of s computed once.
class SisoControllerOnAxis {
 public:
  explicit SisoControllerOnAxis(const SisoController& controller);
  std::complex<double> operator()(double omega_rad_s) const;

 private:
  SisoController controller_;
  // The exponents of s in C (fopid: −a, b; fopid_series: ν twice) and their e^{jpπ/2}.
  std::array<double, 2> exponents_{};
  std::array<std::complex<double>, 2> units_{};
};

// The weights A_j (on the error) and B_j (on the output) of the discrete controller. Their lengths
// depend on the form alone (so that the kernels of a lock-step batch line up): A has `samples` taps
// (zeros past a finite stencil), B one for fopid, min(3, samples) with its filter, `samples` for
// fopid_series.
struct DiscreteSisoKernels {
  std::vector<double> error;   // A_0, A_1, …
  std::vector<double> output;  // B_0 (> 0), B_1, …
};
// Throws InputError for bad gains (SisoController::validate) or a step that is not > 0.
DiscreteSisoKernels discrete_siso_kernels(const SisoController& controller, double step_s, std::size_t samples);

// Gains written as text for `form`: "Kp=1.14,Ki=0.454,Kd=0,a=1,b=1" naming all five once (any
// order), or the five values "1.14,0.454,0,1,1" in the form's order. A name of the other form is
// refused as such ("Ti is a gain of fopid_series, not of fopid"). Throws InputError prefixed by
// `where`. The result is validated.
SisoController parse_siso_controller(const std::string& text, const SisoControllerSpec& spec,
                                     const std::string& where);

// The discrete controller as it would run: one e_k in, u_k out, every sample period h.
class DiscreteSisoController {
 public:
  // `max_samples` >= 1: the history is allocated once, here. Throws InputError for bad gains.
  DiscreteSisoController(const SisoController& controller, double step_s, std::size_t max_samples);

  // Feeds e_k and returns u_k. Throws std::logic_error past max_samples.
  double step(double error);
  void reset();

 private:
  std::vector<double> error_kernel_reversed_, output_kernel_reversed_;  // A, B stored last tap first
  std::vector<double> errors_, outputs_;
  std::size_t max_samples_;
  std::size_t samples_ = 0;
};

}  // namespace fopid
