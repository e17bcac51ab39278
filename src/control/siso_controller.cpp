#include "fopid/control/siso_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "control/lag_window_sum.hpp"
#include "fopid/control/convolution_quadrature.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

using Complex = std::complex<double>;

std::string_view to_string(SisoControllerForm form) {
  switch (form) {
    case SisoControllerForm::fopid: return "fopid";
    case SisoControllerForm::fopid_series: return "fopid_series";
  }
  throw std::logic_error("unknown SisoControllerForm");
}

const std::vector<std::string>& siso_controller_form_names() {
  static const std::vector<std::string> names = {"fopid", "fopid_series"};
  return names;
}

SisoControllerForm siso_controller_form_from_string(const std::string& name, const std::string& where) {
  if (name == "fopid") return SisoControllerForm::fopid;
  if (name == "fopid_series") return SisoControllerForm::fopid_series;
  throw InputError(where + " = \"" + name + "\": unknown controller form (expected one of: fopid, fopid_series)");
}

const std::array<std::string_view, kParameterCount>& siso_parameter_names(SisoControllerForm form) {
  static constexpr std::array<std::string_view, kParameterCount> parallel = {"Kp", "Ki", "Kd", "a", "b"};
  static constexpr std::array<std::string_view, kParameterCount> series = {"Kp", "Ti", "Td", "nu", "N"};
  return form == SisoControllerForm::fopid ? parallel : series;
}

void SisoControllerSpec::validate(const std::string& where) const {
  if (!derivative_filter_s) return;
  if (form != SisoControllerForm::fopid) {
    throw InputError(where + ": derivative_filter_s = " + format_double(*derivative_filter_s) +
                     ": only for the fopid form (fopid_series filters its derivative with N)");
  }
  if (!(std::isfinite(*derivative_filter_s) && *derivative_filter_s > 0)) {
    throw InputError(where + ": derivative_filter_s = " + format_double(*derivative_filter_s) + ": must be > 0");
  }
}

std::string siso_parameter_rule_error(SisoControllerForm form, std::size_t index, double value) {
  if (!std::isfinite(value)) return "must be a finite number";
  const auto order = [&] { return value > 0 && value <= 2 ? "" : "must be in (0, 2]"; };
  if (form == SisoControllerForm::fopid) return index < 3 ? "" : order();
  switch (index) {
    case 1: return value > 0 ? "" : "must be > 0";   // Ti
    case 2: return value >= 0 ? "" : "must be >= 0";  // Td
    case 3: return order();                           // nu
    case 4: return value > 0 ? "" : "must be > 0";    // N
    default: return "";                               // Kp
  }
}

void SisoController::validate(const std::string& where) const {
  spec.validate(where);
  const auto& names = siso_parameter_names(spec.form);
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const std::string broken = siso_parameter_rule_error(spec.form, i, gains[i]);
    if (!broken.empty()) {
      throw InputError(where + " " + std::string(names[i]) + " = " + format_double(gains[i]) + ": " + broken);
    }
  }
}

namespace {

// C(s) with s^p given by `power` (exact polar powers on the imaginary axis, principal ones off it).
template <class Power>
Complex evaluate(const SisoController& c, Complex s, Power power) {
  const ParameterVector& g = c.gains;
  if (c.spec.form == SisoControllerForm::fopid) {
    const Complex filter = c.spec.derivative_filter_s ? *c.spec.derivative_filter_s * s + 1.0 : Complex(1.0);
    return g[0] + g[1] * power(-g[3]) + g[2] * power(g[4]) / filter;
  }
  const double Kp = g[0], Ti = g[1], Td = g[2], nu = g[3], N = g[4];
  const Complex lead = power(nu);
  return Kp * (Ti * s + 1.0) / (Ti * s) * (Td * lead + 1.0) / (Td / N * lead + 1.0);
}

Complex on_axis(double omega, double p) { return std::polar(std::pow(omega, p), p * std::numbers::pi / 2); }

// First `n` coefficients of the product of two power series.
std::vector<double> product(const std::vector<double>& a, const std::vector<double>& b, std::size_t n) {
  std::vector<double> out(std::min(n, a.size() + b.size() - 1), 0.0);
  for (std::size_t i = 0; i < a.size() && i < out.size(); ++i) {
    for (std::size_t j = 0; j < b.size() && i + j < out.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return out;
}

// x · (weights of s^p) + y · δ_0, the weights of x s^p + y.
std::vector<double> power_plus(double x, double p, double y, double h, std::size_t n) {
  std::vector<double> w = bdf2_operator_weights(p, h, bdf2_stencil_length(p, n));
  for (double& v : w) v *= x;
  w[0] += y;
  return w;
}

// a + b, the shorter padded with zeros.
std::vector<double> plus(std::vector<double> a, const std::vector<double>& b) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) a[i] += b[i];
  return a;
}

}  // namespace

Complex SisoController::at(Complex s) const {
  return evaluate(*this, s, [s](double p) { return p == 0.0 ? Complex(1.0) : std::pow(s, p); });
}

Complex SisoController::frequency_response(double omega) const { return SisoControllerOnAxis(*this)(omega); }

SisoControllerOnAxis::SisoControllerOnAxis(const SisoController& controller) : controller_(controller) {
  const ParameterVector& g = controller.gains;
  exponents_ = controller.spec.form == SisoControllerForm::fopid ? std::array{-g[3], g[4]} : std::array{g[3], g[3]};
  for (std::size_t i = 0; i < exponents_.size(); ++i) {
    const double angle = exponents_[i] * std::numbers::pi / 2;
    units_[i] = Complex(std::cos(angle), std::sin(angle));
  }
}

// on_axis's polar form ω^p e^{jpπ/2} with the factor looked up (so the same bits).
Complex SisoControllerOnAxis::operator()(double omega) const {
  return evaluate(controller_, Complex(0.0, omega), [&](double p) {
    const Complex& unit = p == exponents_[0] ? units_[0] : units_[1];
    const double magnitude = std::pow(omega, p);
    return Complex(magnitude * unit.real(), magnitude * unit.imag());
  });
}

Complex SisoController::discrete_frequency_response(double omega, double step_s) const {
  return at(bdf2_symbol(omega, step_s));
}

Complex SisoController::log_slope(double omega) const {
  // s C'(s) / C(s) on s = jω (d/d ln ω = s d/ds there).
  const Complex s(0.0, omega);
  const ParameterVector& g = gains;
  if (spec.form == SisoControllerForm::fopid) {
    const double Tf = spec.derivative_filter_s.value_or(0.0);
    const Complex filter = Tf * s + 1.0;
    const Complex derivative = g[2] * on_axis(omega, g[4]);
    const Complex slope = -g[3] * g[1] * on_axis(omega, -g[3]) + derivative * (g[4] * filter - Tf * s) / (filter * filter);
    return slope / frequency_response(omega);
  }
  const double Ti = g[1], Td = g[2], nu = g[3], N = g[4];
  const Complex lead = on_axis(omega, nu);
  return Ti * s / (Ti * s + 1.0) - 1.0 + nu * Td * lead / (Td * lead + 1.0) - nu * (Td / N) * lead / (Td / N * lead + 1.0);
}

double SisoController::origin_pole_order() const {
  if (spec.form == SisoControllerForm::fopid_series) return 1.0;
  if (gains[1] != 0.0) return gains[3];
  if (gains[0] != 0.0) return 0.0;
  return gains[2] != 0.0 ? -gains[4] : 0.0;
}

DiscreteSisoKernels discrete_siso_kernels(const SisoController& c, double h, std::size_t n) {
  c.validate("discrete controller gains");
  if (!(std::isfinite(h) && h > 0)) {
    throw InputError("discrete controller step = " + format_double(h) + ": must be a finite number > 0");
  }
  if (n == 0) throw std::logic_error("discrete_siso_kernels: no samples");
  const ParameterVector& g = c.gains;
  DiscreteSisoKernels k;
  if (c.spec.form == SisoControllerForm::fopid) {
    // Kp + Ki s^−a (its weights are infinite: a > 0) and Kd s^b.
    const std::vector<double> proportional_integral = power_plus(g[1], -g[3], g[0], h, n);
    const std::vector<double> derivative = power_plus(g[2], g[4], 0.0, h, n);
    if (!c.spec.derivative_filter_s) {
      k.error = plus(proportional_integral, derivative);
      k.output = {1.0};
    } else {
      const std::vector<double> filter = power_plus(*c.spec.derivative_filter_s, 1.0, 1.0, h, n);
      k.error = plus(product(proportional_integral, filter, n), derivative);
      k.output = filter;
    }
  } else {
    const double Kp = g[0], Ti = g[1], Td = g[2], nu = g[3], N = g[4];
    k.error = product(power_plus(Kp * Ti, 1.0, Kp, h, n), power_plus(Td, nu, 1.0, h, n), n);
    k.output = product(power_plus(Ti, 1.0, 0.0, h, n), power_plus(Td / N, nu, 1.0, h, n), n);
  }
  // The lengths depend on the form alone, not on whether an order happens to be whole, so that the
  // kernels of every candidate of a lock-step batch line up tap for tap.
  k.error.resize(n, 0.0);
  const bool full_output = c.spec.form == SisoControllerForm::fopid_series;
  k.output.resize(full_output ? n : std::min(k.output.size(), n), 0.0);
  return k;
}

namespace {

// The items of "a,b,c", trimmed.
std::vector<std::string> items_of(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& item : split(text, ',')) out.push_back(trim(item));
  return out;
}

std::string joined(const std::array<std::string_view, kParameterCount>& names) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

}  // namespace

SisoController parse_siso_controller(const std::string& text, const SisoControllerSpec& spec, const std::string& where) {
  const auto& names = siso_parameter_names(spec.form);
  const SisoControllerForm other =
      spec.form == SisoControllerForm::fopid ? SisoControllerForm::fopid_series : SisoControllerForm::fopid;
  const std::vector<std::string> items = items_of(text);
  const bool named = text.find('=') != std::string::npos;
  SisoController c;
  c.spec = spec;
  if (!named) {
    if (items.size() != kParameterCount) {
      throw InputError(where + " = \"" + text + "\": expected " + joined(names) + " as NAME=VALUE or five values in " +
                       "that order, got " + std::to_string(items.size()) + " item(s)");
    }
    for (std::size_t i = 0; i < kParameterCount; ++i) c.gains[i] = parse_double(items[i], where + " " + std::string(names[i]));
  } else {
    std::array<bool, kParameterCount> given{};
    for (const std::string& item : items) {
      const auto eq = item.find('=');
      const std::string name = trim(item.substr(0, eq));
      if (eq == std::string::npos) throw InputError(where + " item \"" + item + "\": expected NAME=VALUE (e.g. Kp=1.14)");
      const auto at = std::find(names.begin(), names.end(), name);
      if (at == names.end()) {
        const auto& others = siso_parameter_names(other);
        const bool of_other = std::find(others.begin(), others.end(), name) != others.end();
        throw InputError(where + ": " + (of_other ? name + " is a gain of " + std::string(to_string(other)) +
                                                         ", not of " + std::string(to_string(spec.form))
                                                   : "unknown gain \"" + name + "\"") +
                         " (expected " + joined(names) + ")");
      }
      const auto index = static_cast<std::size_t>(at - names.begin());
      if (given[index]) throw InputError(where + ": " + name + " is given twice");
      given[index] = true;
      c.gains[index] = parse_double(item.substr(eq + 1), where + " " + name);
    }
    for (std::size_t i = 0; i < kParameterCount; ++i) {
      if (!given[i]) {
        throw InputError(where + " = \"" + text + "\": " + std::string(names[i]) + " is missing (give all of " +
                         joined(names) + ")");
      }
    }
  }
  c.validate(where);
  return c;
}

DiscreteSisoController::DiscreteSisoController(const SisoController& controller, double step_s, std::size_t max_samples)
    : max_samples_(max_samples) {
  if (max_samples == 0) throw std::logic_error("DiscreteSisoController: max_samples = 0");
  DiscreteSisoKernels k = discrete_siso_kernels(controller, step_s, max_samples);
  error_kernel_reversed_.assign(k.error.rbegin(), k.error.rend());
  output_kernel_reversed_.assign(k.output.rbegin(), k.output.rend());
  errors_.resize(max_samples);
  outputs_.resize(max_samples);
}

void DiscreteSisoController::reset() { samples_ = 0; }

double DiscreteSisoController::step(double error) {
  if (samples_ >= max_samples_) throw std::logic_error("DiscreteSisoController: more samples than max_samples");
  const std::size_t n = samples_++;
  errors_[n] = error;
  double past_errors[1][1], past_outputs[1][1];
  lag_window_sum<1>(error_kernel_reversed_.data(), error_kernel_reversed_.size(), 1, errors_.data(), n, past_errors);
  lag_window_sum<1>(output_kernel_reversed_.data(), output_kernel_reversed_.size(), 1, outputs_.data(), n, past_outputs);
  // The simulator's expression (sim/siso_lanes.hpp), so that both give the same bits.
  const double u = (error_kernel_reversed_.back() * error + past_errors[0][0] - past_outputs[0][0]) /
                   output_kernel_reversed_.back();
  outputs_[n] = u;
  return u;
}

}  // namespace fopid
