#include "fopid/analysis/open_loop.hpp"

#include <cmath>
#include <numbers>

#include "fopid/control/convolution_quadrature.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

using std::numbers::pi;
using Complex = std::complex<double>;

std::string_view to_string(LoopDomain domain) {
  return domain == LoopDomain::continuous ? "continuous" : "discrete";
}

double LoopAnalysisSettings::band_top_rad_s(LoopDomain domain, double sample_time_s) const {
  return domain == LoopDomain::continuous ? band_high_rad_s : pi / sample_time_s;
}

void LoopAnalysisSettings::validate(LoopDomain domain, double sample_time_s) const {
  const std::string low = "loop analysis band_low_rad_s = " + format_double(band_low_rad_s);
  if (!std::isfinite(band_low_rad_s) || band_low_rad_s <= 0) throw InputError(low + ": must be a finite number > 0");
  if (domain == LoopDomain::continuous) {
    if (!std::isfinite(band_high_rad_s) || band_high_rad_s <= band_low_rad_s) {
      throw InputError("loop analysis band_high_rad_s = " + format_double(band_high_rad_s) +
                       ": must be a finite number > band_low_rad_s = " + format_double(band_low_rad_s));
    }
  } else if (band_low_rad_s >= pi / sample_time_s) {
    throw InputError(low + ": must be below the Nyquist frequency pi/T0 = " + format_double(pi / sample_time_s));
  }
  if (points_per_decade < 10 || points_per_decade > 10000) {
    throw InputError("loop analysis points_per_decade = " + std::to_string(points_per_decade) +
                     ": must lie in [10, 10000]");
  }
}

OpenLoop::OpenLoop(const Gains& gains, LoopDomain domain, double sample_time_s, const LoopElements& loop)
    : gains_(gains), domain_(domain), sample_time_s_(sample_time_s), loop_(loop) {
  check_simulation_gains(gains, "loop analysis gains");
  if (!std::isfinite(sample_time_s) || sample_time_s <= 0) {
    throw InputError("loop analysis T0 = " + format_double(sample_time_s) + ": must be a finite number > 0");
  }
  loop.validate();
  filter_ = DerivativeFilter::of(loop.derivative_filter_s, sample_time_s);
  const bool discrete = domain == LoopDomain::discrete;
  integral_scale_ = discrete ? gains.Ki * std::pow(sample_time_s, gains.a) : gains.Ki;
  derivative_scale_ = discrete ? gains.Kd * std::pow(sample_time_s, -gains.b) : gains.Kd;
}

OpenLoop::OpenLoop(const SisoController& controller, const TransferFunction& plant, LoopDomain domain,
                   double sample_time_s)
    : gains_{0, 0, 0, 0, 0}, domain_(domain), sample_time_s_(sample_time_s), integral_scale_(0), derivative_scale_(0) {
  controller.validate("loop analysis gains");
  plant.validate("loop analysis plant");
  if (!std::isfinite(sample_time_s) || sample_time_s <= 0) {
    throw InputError("loop analysis T0 = " + format_double(sample_time_s) + ": must be a finite number > 0");
  }
  PlantLoop loop{controller, plant, plant, 0, SisoControllerOnAxis(controller), TransferFunctionOnAxis(plant)};
  loop.rational_part.delay_s = 0.0;
  const double steps = plant.delay_s / sample_time_s;
  loop.delay_steps = static_cast<int>(std::lround(steps));
  if (domain == LoopDomain::discrete && std::fabs(steps - loop.delay_steps) > 1e-9 * std::max(1.0, steps)) {
    throw InputError("loop analysis T0 = " + format_double(sample_time_s) + ": the dead time " +
                     format_double(plant.delay_s) + " s must be a whole number of steps");
  }
  plant_loop_ = std::move(loop);
}

namespace {

// Σ c s^p over the terms, principal powers.
Complex polynomial_at(const std::vector<PowerTerm>& terms, Complex s) {
  Complex sum = 0.0;
  for (const PowerTerm& t : terms) sum += t.coefficient * (t.exponent == 0.0 ? Complex(1.0) : std::pow(s, t.exponent));
  return sum;
}

// (jω)^p from its polar form.
Complex polynomial_at_frequency(const std::vector<PowerTerm>& terms, double omega) {
  Complex sum = 0.0;
  for (const PowerTerm& t : terms) sum += t.coefficient * std::polar(std::pow(omega, t.exponent), t.exponent * pi / 2);
  return sum;
}

}  // namespace

Complex OpenLoop::plant_s_at_frequency(double omega) const {
  return domain_ == LoopDomain::continuous ? Complex(0.0, omega) : bdf2_symbol(omega, sample_time_s_);
}

// z = 1 + δ, ζ = 1/z: s_h = δ_BDF2(ζ)/h with δ_BDF2(ζ) = (1 − ζ) + (1 − ζ)²/2.
Complex OpenLoop::plant_s_at_offset(Complex delta) const {
  if (domain_ == LoopDomain::continuous) return delta;
  const Complex d = 1.0 - 1.0 / (1.0 + delta);
  return (d + 0.5 * d * d) / sample_time_s_;
}

Complex OpenLoop::plant_delay_at_offset(Complex delta) const {
  if (domain_ == LoopDomain::continuous) return std::exp(-plant_loop_->plant.delay_s * delta);
  return std::pow(1.0 + delta, -plant_loop_->delay_steps);
}

Complex OpenLoop::denominator_at_frequency(double omega) const {
  if (!plant_loop_) return 1.0;
  if (domain_ == LoopDomain::continuous) return polynomial_at_frequency(plant_loop_->plant.denominator, omega);
  return polynomial_at(plant_loop_->plant.denominator, plant_s_at_frequency(omega));
}

Complex OpenLoop::denominator_at_offset(Complex delta) const {
  if (!plant_loop_) return 1.0;
  return polynomial_at(plant_loop_->plant.denominator, plant_s_at_offset(delta));
}

// The integral and derivative terms of C on the boundary, from the polar form of the factor:
// jω = ω e^{jπ/2}, and 1 − e^{−jθ} = 2 sin(θ/2) e^{j(π−θ)/2} (θ = ωT0).
OpenLoop::Terms OpenLoop::terms_at_frequency(double omega) const {
  double magnitude = omega, phase = pi / 2;
  if (domain_ == LoopDomain::discrete) {
    const double theta = omega * sample_time_s_;
    magnitude = 2.0 * std::sin(theta / 2);
    phase = (pi - theta) / 2;
  }
  return {std::polar(integral_scale_ * std::pow(magnitude, -gains_.a), -gains_.a * phase),
          std::polar(derivative_scale_ * std::pow(magnitude, gains_.b), gains_.b * phase) *
              filter_at_frequency(omega)};
}

Complex OpenLoop::filter_at_frequency(double omega) const {
  if (!loop_.filtered()) return 1.0;
  if (domain_ == LoopDomain::continuous) return 1.0 / Complex(1.0, omega * loop_.derivative_filter_s);
  return filter_.gain / (1.0 - filter_.pole * std::polar(1.0, -omega * sample_time_s_));
}

Complex OpenLoop::filter_log_slope(double omega) const {
  if (!loop_.filtered()) return 0.0;
  if (domain_ == LoopDomain::continuous) {
    const Complex jwt(0.0, omega * loop_.derivative_filter_s);
    return -jwt / (1.0 + jwt);
  }
  // θ d/dθ of −ln(1 − p e^{−jθ}), θ = ωT0.
  const double theta = omega * sample_time_s_;
  const Complex pz = filter_.pole * std::polar(1.0, -theta);
  return -theta * Complex(0.0, 1.0) * pz / (1.0 - pz);
}

Complex OpenLoop::controller_at_frequency(double omega) const {
  if (plant_loop_) {
    const SisoController& c = plant_loop_->controller;
    return domain_ == LoopDomain::continuous ? plant_loop_->controller_on_axis(omega)
                                             : c.discrete_frequency_response(omega, sample_time_s_);
  }  const Terms t = terms_at_frequency(omega);
  return gains_.Kp + t.integral + t.derivative;
}

double OpenLoop::plant_phase_rad(double omega) const {
  if (plant_loop_) {
    // The phase of G from its low-frequency asymptote c s^−k (k its origin pole order): −kπ/2 plus
    // the principal argument of G (jω)^k, which is near arg c there; minus ωL.
    const TransferFunction& g = plant_loop_->rational_part;
    const double k = g.origin_pole_order();
    const Complex rational = domain_ == LoopDomain::continuous
                                 ? g.frequency_response(omega)
                                 : g.at(plant_s_at_frequency(omega));
    const Complex origin = domain_ == LoopDomain::continuous ? std::polar(std::pow(omega, k), k * pi / 2)
                                                            : std::pow(plant_s_at_frequency(omega), k);
    return -k * pi / 2 + std::arg(rational * origin) - omega * plant_loop_->plant.delay_s;
  }  if (domain_ == LoopDomain::continuous) return -pi;
  const double theta = omega * sample_time_s_;
  return -pi - theta / 2 - static_cast<double>(loop_.latency_samples) * theta;
}

Complex OpenLoop::at_frequency(double omega) const {
  if (plant_loop_) {
    if (domain_ == LoopDomain::continuous) return controller_at_frequency(omega) * plant_loop_->plant_on_axis(omega);
    return controller_at_frequency(omega) * plant_loop_->rational_part.at(plant_s_at_frequency(omega)) *
           std::polar(1.0, -omega * plant_loop_->plant.delay_s);
  }  double plant_magnitude;
  if (domain_ == LoopDomain::continuous) {
    plant_magnitude = 1.0 / (omega * omega);
  } else {
    // G(e^{jθ}) = −T0² cos(θ/2) e^{−jθ/2} / (4 sin²(θ/2)).
    const double half = omega * sample_time_s_ / 2;
    const double s = std::sin(half);
    plant_magnitude = sample_time_s_ * sample_time_s_ * std::cos(half) / (4.0 * s * s);
  }
  return controller_at_frequency(omega) * std::polar(plant_magnitude, plant_phase_rad(omega));
}

Complex OpenLoop::log_slope(double omega) const {
  if (plant_loop_) {
    if (domain_ == LoopDomain::continuous) {
      return plant_loop_->controller.log_slope(omega) + plant_loop_->plant.log_slope(omega);
    }
    // The discrete loop by a central difference in ln ω (relative step 1e-5: error ~1e-10), kept
    // below the Nyquist frequency.
    const double eta = 1e-5;
    const double hi = std::min(omega * std::exp(eta), pi / sample_time_s_), lo = omega * std::exp(-eta);
    return std::log(at_frequency(hi) / at_frequency(lo)) / std::log(hi / lo);
  }  const auto [integral, derivative] = terms_at_frequency(omega);
  const Complex controller = gains_.Kp + integral + derivative;
  // ω d/dω of a power p of the factor is p times the power times ω d ln(factor)/dω: 1 for jω;
  // for 1 − e^{−jθ} it is θ j / (e^{jθ} − 1) = θ / (2 sin(θ/2)) e^{−jθ/2}.
  // The derivative term holds F: its slope adds F's own.
  const Complex filter = filter_log_slope(omega);
  if (domain_ == LoopDomain::continuous) {
    return (-gains_.a * integral + (gains_.b + filter) * derivative) / controller - 2.0;
  }
  const double theta = omega * sample_time_s_;
  const double half = theta / 2;
  const Complex factor = std::polar(theta / (2.0 * std::sin(half)), -half);
  // θ d ln (G z^−L) / dθ with ln G = ln cos(θ/2) − 2 ln sin(θ/2) − jθ/2 + const and
  // ln z^−L = −jLθ.
  const Complex plant{theta * (-std::tan(half) / 2 - 1.0 / std::tan(half)),
                      -half - static_cast<double>(loop_.latency_samples) * theta};
  return (factor * (-gains_.a * integral + gains_.b * derivative) + filter * derivative) / controller + plant;
}

Complex OpenLoop::at_offset(Complex delta) const {
  if (plant_loop_) {
    const Complex s = plant_s_at_offset(delta);
    return plant_loop_->controller.at(s) * plant_loop_->rational_part.at(s) * plant_delay_at_offset(delta);
  }  if (domain_ == LoopDomain::continuous) {
    const Complex filter = loop_.filtered() ? 1.0 / (1.0 + loop_.derivative_filter_s * delta) : Complex(1.0);
    const Complex controller = gains_.Kp + integral_scale_ * std::pow(delta, -gains_.a) +
                               derivative_scale_ * std::pow(delta, gains_.b) * filter;
    return controller / (delta * delta);
  }
  // z = 1 + δ: 1 − z⁻¹ = δ / z, and G = T0² (2 + δ) / (2 δ²).
  const Complex z = 1.0 + delta;
  const Complex difference = delta / z;
  const Complex filter = loop_.filtered() ? filter_.gain / (1.0 - filter_.pole / z) : Complex(1.0);
  const Complex controller = gains_.Kp + integral_scale_ * std::pow(difference, -gains_.a) +
                             derivative_scale_ * std::pow(difference, gains_.b) * filter;
  const double T0 = sample_time_s_;
  const Complex latency = loop_.latency_samples > 0 ? std::pow(z, -loop_.latency_samples) : Complex(1.0);
  return controller * (T0 * T0 * (2.0 + delta) / (2.0 * delta * delta)) * latency;
}

}  // namespace fopid
