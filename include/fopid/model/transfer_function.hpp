#pragma once
// A linear single-input plant as data (docs/plants.md): the transfer function
//
//   G(s) = (Σ_j b_j s^β_j) / (Σ_i a_i s^α_i) · e^{−L s}
//
// with real nonzero coefficients, real exponents (whole ones are ordinary dynamics, others
// fractional: s^α on the principal sheet, branch cut on the negative real axis) and an input dead
// time L ≥ 0 s. Nothing here simulates: sim/siso_scenario discretises it, the loop analysis reads
// its frequency response.
//
// Rules (validate): both term lists non-empty; every coefficient finite and nonzero; every
// exponent finite, in [0, kMaxPlantExponent], and at most kMaxFractionalPlantExponent in a list
// that has a non-integer exponent; no exponent twice in one list; L finite and >= 0; proper: the
// highest numerator exponent no larger than the highest denominator exponent (|G| bounded as
// |s| → ∞).
#include <complex>
#include <string>
#include <vector>

namespace fopid {

// c s^p.
struct PowerTerm {
  double coefficient = 0.0;
  double exponent = 0.0;
  bool operator==(const PowerTerm&) const = default;
};

// The largest exponent of a polynomial with whole exponents only: it is simulated factored into
// first- and second-order sections, which stay well conditioned at any degree.
inline constexpr double kMaxPlantExponent = 10.0;
// The largest exponent of a polynomial with a non-integer exponent: it is simulated as one
// fractional difference equation, whose rounding grows with its order (docs/plants.md).
inline constexpr double kMaxFractionalPlantExponent = 4.0;

// Whether every exponent of `terms` is a whole number.
bool integer_order(const std::vector<PowerTerm>& terms);

struct TransferFunction {
  std::vector<PowerTerm> numerator;    // b_j s^β_j
  std::vector<PowerTerm> denominator;  // a_i s^α_i
  double delay_s = 0.0;                // L

  // Throws InputError "<where>: <field> = <value>: <rule>" for the first rule broken (see the file
  // comment), e.g. "tank.json: denominator[1] exponent = -0.5: must be in [0, 10]".
  void validate(const std::string& where) const;

  // G(s) at any s (principal powers; e^{−Ls} for complex s), e.g. on the arcs of a Nyquist
  // contour. Not finite at a pole.
  std::complex<double> at(std::complex<double> s) const;
  // G(jω), ω > 0 rad/s, from the polar form (jω)^p = ω^p e^{jpπ/2}: exact to rounding, the dead
  // time's phase −ωL included.
  std::complex<double> frequency_response(double omega_rad_s) const;
  // d ln G / d ln ω at s = jω: the real part is the slope of ln|G| per unit of ln ω, the imaginary
  // part the slope of the phase (rad), −ωL from the dead time included.
  std::complex<double> log_slope(double omega_rad_s) const;

  // min α − min β over the nonzero terms: > 0 is a pole at s = 0 of that (possibly fractional)
  // order, < 0 a zero there. Near 0, G(s) ≈ low_frequency_coefficient() · s^−origin_pole_order().
  double origin_pole_order() const;
  double low_frequency_coefficient() const;
  // max α − max β (>= 0 for a proper plant): |G(jω)| falls like ω^−relative_order() at high ω.
  double relative_order() const;
  // Both polynomials have whole exponents only (a rational transfer function with dead time).
  bool integer_order() const;

  // The transfer function written so that parse_transfer_function reads it back exactly:
  // "66.16*exp(-1.93*s)/(12.72*s^0.5+1)".
  std::string to_expression() const;

  bool operator==(const TransferFunction&) const = default;
};

// G(jω) at many ω (a loop analysis evaluates it at some 10^4 frequencies): frequency_response's
// value bit for bit, with the phase factors e^{jpπ/2} of the terms computed once.
class TransferFunctionOnAxis {
 public:
  explicit TransferFunctionOnAxis(const TransferFunction& g);
  std::complex<double> operator()(double omega_rad_s) const;

  struct Term {
    double coefficient, exponent;
    std::complex<double> unit;  // e^{j exponent π/2}
  };

 private:
  std::vector<Term> numerator_, denominator_;
  double delay_s_;
};

}  // namespace fopid
