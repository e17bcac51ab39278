#include "fopid/analysis/open_loop.hpp"

#include <cmath>
#include <numbers>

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
  const Terms t = terms_at_frequency(omega);
  return gains_.Kp + t.integral + t.derivative;
}

double OpenLoop::plant_phase_rad(double omega) const {
  if (domain_ == LoopDomain::continuous) return -pi;
  const double theta = omega * sample_time_s_;
  return -pi - theta / 2 - static_cast<double>(loop_.latency_samples) * theta;
}

Complex OpenLoop::at_frequency(double omega) const {
  double plant_magnitude;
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
  const auto [integral, derivative] = terms_at_frequency(omega);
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
  if (domain_ == LoopDomain::continuous) {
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
