#include "fopid/model/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

using Complex = std::complex<double>;

bool integer_order(const std::vector<PowerTerm>& terms) {
  return std::all_of(terms.begin(), terms.end(),
                     [](const PowerTerm& t) { return t.exponent == std::floor(t.exponent); });
}

namespace {

void validate_terms(const std::vector<PowerTerm>& terms, const std::string& where, const std::string& name) {
  if (terms.empty()) {
    throw InputError(where + ": " + name + " = []: must have at least one term" +
                     (name == "numerator" ? " (G would be 0)" : ""));
  }
  const bool fractional = !integer_order(terms);
  const double max_exponent = fractional ? kMaxFractionalPlantExponent : kMaxPlantExponent;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::string term = name + "[" + std::to_string(i) + "]";
    const PowerTerm& t = terms[i];
    if (!std::isfinite(t.coefficient) || t.coefficient == 0.0) {
      throw InputError(where + ": " + term + " coefficient = " + format_double(t.coefficient) +
                       ": must be a finite nonzero number");
    }
    if (!std::isfinite(t.exponent) || t.exponent < 0.0 || t.exponent > kMaxPlantExponent) {
      throw InputError(where + ": " + term + " exponent = " + format_double(t.exponent) + ": must be in [0, " +
                       format_double(kMaxPlantExponent) + "]");
    }
    if (t.exponent > max_exponent) {
      throw InputError(where + ": " + term + " exponent = " + format_double(t.exponent) + ": must be <= " +
                       format_double(kMaxFractionalPlantExponent) +
                       " in a polynomial with a non-integer exponent (simulated as one fractional difference "
                       "equation, whose rounding grows with its order)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (terms[j].exponent == t.exponent) {
        throw InputError(where + ": " + term + " exponent = " + format_double(t.exponent) + ": also the exponent of " +
                         name + "[" + std::to_string(j) + "] (give each exponent once: add the coefficients)");
      }
    }
  }
}

double max_exponent(const std::vector<PowerTerm>& terms) {
  double m = terms.front().exponent;
  for (const PowerTerm& t : terms) m = std::max(m, t.exponent);
  return m;
}

// The term of lowest exponent.
const PowerTerm& lowest(const std::vector<PowerTerm>& terms) {
  return *std::min_element(terms.begin(), terms.end(),
                           [](const PowerTerm& a, const PowerTerm& b) { return a.exponent < b.exponent; });
}

// (jω)^p = ω^p e^{jpπ/2}, exact for p = 0.
Complex power_on_axis(double omega, double p) {
  if (p == 0.0) return 1.0;
  return std::polar(std::pow(omega, p), p * std::numbers::pi / 2);
}

Complex power_at(Complex s, double p) {
  if (p == 0.0) return 1.0;
  return std::pow(s, p);
}

// Σ c s^p and Σ p c s^p at s = jω.
struct PolynomialValue {
  Complex value = 0.0, log_derivative_numerator = 0.0;
};

PolynomialValue polynomial_on_axis(const std::vector<PowerTerm>& terms, double omega) {
  PolynomialValue out;
  for (const PowerTerm& t : terms) {
    const Complex term = t.coefficient * power_on_axis(omega, t.exponent);
    out.value += term;
    out.log_derivative_numerator += t.exponent * term;
  }
  return out;
}

std::string term_text(const PowerTerm& t, bool first) {
  const double magnitude = first ? t.coefficient : std::fabs(t.coefficient);
  std::string out = first ? "" : (t.coefficient < 0 ? "-" : "+");
  if (t.exponent == 0.0) return out + format_double(magnitude);
  const std::string power = t.exponent == 1.0 ? "s" : "s^" + format_double(t.exponent);
  if (magnitude == 1.0) return out + power;
  if (magnitude == -1.0) return out + "-" + power;
  return out + format_double(magnitude) + "*" + power;
}

std::string polynomial_text(const std::vector<PowerTerm>& terms) {
  std::string out;
  for (std::size_t i = 0; i < terms.size(); ++i) out += term_text(terms[i], i == 0);
  return out;
}

}  // namespace

void TransferFunction::validate(const std::string& where) const {
  validate_terms(numerator, where, "numerator");
  validate_terms(denominator, where, "denominator");
  if (!std::isfinite(delay_s) || delay_s < 0.0) {
    throw InputError(where + ": delay_s = " + format_double(delay_s) + ": must be a finite number >= 0");
  }
  const double top_numerator = max_exponent(numerator);
  const double top_denominator = max_exponent(denominator);
  if (top_numerator > top_denominator) {
    throw InputError(where + ": numerator exponent " + format_double(top_numerator) +
                     " > highest denominator exponent " + format_double(top_denominator) +
                     ": the plant must be proper (|G| bounded at high frequency)");
  }
}

Complex TransferFunction::at(Complex s) const {
  Complex n = 0.0, d = 0.0;
  for (const PowerTerm& t : numerator) n += t.coefficient * power_at(s, t.exponent);
  for (const PowerTerm& t : denominator) d += t.coefficient * power_at(s, t.exponent);
  const Complex g = n / d;
  return delay_s == 0.0 ? g : g * std::exp(-delay_s * s);
}

Complex TransferFunction::frequency_response(double omega) const { return TransferFunctionOnAxis(*this)(omega); }

namespace {

// The terms with their phase factors: (jω)^p = ω^p e^{jpπ/2} is power_on_axis's polar form.
std::vector<TransferFunctionOnAxis::Term> on_axis_terms(const std::vector<PowerTerm>& terms) {
  std::vector<TransferFunctionOnAxis::Term> out;
  for (const PowerTerm& t : terms) {
    const double angle = t.exponent * std::numbers::pi / 2;
    out.push_back({t.coefficient, t.exponent, t.exponent == 0.0 ? Complex(1.0) : Complex(std::cos(angle), std::sin(angle))});
  }
  return out;
}

// Σ c (jω)^p in the operations of polynomial_on_axis (so the same bits).
Complex on_axis_sum(const std::vector<TransferFunctionOnAxis::Term>& terms, double omega) {
  Complex sum = 0.0;
  for (const TransferFunctionOnAxis::Term& t : terms) {
    const double magnitude = t.exponent == 0.0 ? 1.0 : std::pow(omega, t.exponent);
    sum += t.coefficient * Complex(magnitude * t.unit.real(), magnitude * t.unit.imag());
  }
  return sum;
}

}  // namespace

TransferFunctionOnAxis::TransferFunctionOnAxis(const TransferFunction& g)
    : numerator_(on_axis_terms(g.numerator)), denominator_(on_axis_terms(g.denominator)), delay_s_(g.delay_s) {}

Complex TransferFunctionOnAxis::operator()(double omega) const {
  const Complex g = on_axis_sum(numerator_, omega) / on_axis_sum(denominator_, omega);
  return delay_s_ == 0.0 ? g : g * std::polar(1.0, -omega * delay_s_);
}

Complex TransferFunction::log_slope(double omega) const {
  // s G'(s)/G(s) = Σ β b s^β / N − Σ α a s^α / D − L s, and d/d ln ω = s d/ds on s = jω.
  const PolynomialValue n = polynomial_on_axis(numerator, omega);
  const PolynomialValue d = polynomial_on_axis(denominator, omega);
  return n.log_derivative_numerator / n.value - d.log_derivative_numerator / d.value - Complex(0.0, omega * delay_s);
}

double TransferFunction::origin_pole_order() const { return lowest(denominator).exponent - lowest(numerator).exponent; }

double TransferFunction::low_frequency_coefficient() const {
  return lowest(numerator).coefficient / lowest(denominator).coefficient;
}

double TransferFunction::relative_order() const { return max_exponent(denominator) - max_exponent(numerator); }

bool TransferFunction::integer_order() const {
  return fopid::integer_order(numerator) && fopid::integer_order(denominator);
}

std::string TransferFunction::to_expression() const {
  std::string num = polynomial_text(numerator);
  if (numerator.size() > 1) num = "(" + num + ")";
  const std::string delay = delay_s == 0.0 ? "" : "*exp(-" + format_double(delay_s) + "*s)";
  const bool unit_denominator = denominator.size() == 1 && denominator[0] == PowerTerm{1.0, 0.0};
  if (unit_denominator) return num + delay;
  return num + delay + "/(" + polynomial_text(denominator) + ")";
}

}  // namespace fopid
