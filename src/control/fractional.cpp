#include "fopid/control/fractional.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "control/summation.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

std::string_view to_string(FractionalMethod method) {
  switch (method) {
    case FractionalMethod::gl: return "gl";
    case FractionalMethod::gl_short: return "gl_short";
    case FractionalMethod::gl_blocked: return "gl_blocked";
    case FractionalMethod::gl_fft: return "gl_fft";
    case FractionalMethod::oustaloup: return "oustaloup";
  }
  throw std::logic_error("unknown FractionalMethod");
}

const std::vector<std::string>& fractional_method_names() {
  static const std::vector<std::string> names = {"gl", "gl_short", "gl_blocked", "gl_fft", "oustaloup"};
  return names;
}

FractionalMethod fractional_method_from_string(const std::string& name, const std::string& where) {
  if (name == "gl") return FractionalMethod::gl;
  if (name == "gl_short") return FractionalMethod::gl_short;
  if (name == "gl_blocked") return FractionalMethod::gl_blocked;
  if (name == "gl_fft") return FractionalMethod::gl_fft;
  if (name == "oustaloup") return FractionalMethod::oustaloup;
  throw InputError(where + " = \"" + name +
                   "\": unknown fractional operator (expected one of: gl, gl_short, gl_blocked, gl_fft, oustaloup)");
}

void FractionalSettings::validate(double sample_time_s) const {
  if (memory_length < 1) {
    throw InputError("FractionalSettings::memory_length = " + std::to_string(memory_length) +
                     ": must be >= 1");
  }
  if (block_length < 1) {
    throw InputError("FractionalSettings::block_length = " + std::to_string(block_length) +
                     ": must be >= 1");
  }
  if (oustaloup_order < 1 || oustaloup_order > kMaxOustaloupOrder) {
    throw InputError("FractionalSettings::oustaloup_order = " + std::to_string(oustaloup_order) +
                     ": must be in [1, " + std::to_string(kMaxOustaloupOrder) + "]");
  }
  if (!(std::isfinite(band_low_rad_s) && band_low_rad_s > 0)) {
    throw InputError("FractionalSettings::band_low_rad_s = " + format_double(band_low_rad_s) +
                     ": must be > 0");
  }
  const double nyquist = std::numbers::pi / sample_time_s;
  if (!(std::isfinite(band_high_rad_s) && band_high_rad_s > band_low_rad_s &&
        band_high_rad_s < nyquist)) {
    throw InputError("FractionalSettings::band_high_rad_s = " + format_double(band_high_rad_s) +
                     ": must be > FractionalSettings::band_low_rad_s (" +
                     format_double(band_low_rad_s) + ") and < the Nyquist frequency pi/T0 = " +
                     format_double(nyquist) + " rad/s");
  }
}

std::vector<double> grunwald_letnikov_weights(double alpha, std::size_t count) {
  std::vector<double> w(count);
  if (count == 0) return w;
  w[0] = 1.0;
  for (std::size_t j = 1; j < count; ++j) {
    w[j] = w[j - 1] * (1.0 - (alpha + 1.0) / static_cast<double>(j));
  }
  return w;
}

OustaloupFilter OustaloupFilter::design(double alpha, int order, double band_low_rad_s,
                                        double band_high_rad_s) {
  OustaloupFilter f;
  f.gain = std::pow(band_high_rad_s, alpha);
  const double ratio = band_high_rad_s / band_low_rad_s;
  const double sections = 2.0 * order + 1.0;
  for (int k = -order; k <= order; ++k) {
    const double base = k + order;
    f.zeros.push_back(band_low_rad_s * std::pow(ratio, (base + 0.5 * (1.0 - alpha)) / sections));
    f.poles.push_back(band_low_rad_s * std::pow(ratio, (base + 0.5 * (1.0 + alpha)) / sections));
  }
  return f;
}

std::complex<double> OustaloupFilter::frequency_response(double omega_rad_s) const {
  const std::complex<double> s(0.0, omega_rad_s);
  std::complex<double> g = gain;
  for (std::size_t k = 0; k < zeros.size(); ++k) g *= (s + zeros[k]) / (s + poles[k]);
  return g;
}

DiscreteSection DiscreteSection::tustin(double zero_rad_s, double pole_rad_s, double sample_time_s) {
  const double c = 2.0 / sample_time_s;
  const double norm = c + pole_rad_s;
  return {(c + zero_rad_s) / norm, (zero_rad_s - c) / norm, (pole_rad_s - c) / norm};
}

BlockedTail::BlockedTail(const std::vector<double>& kernel, std::size_t memory_length,
                         std::size_t block_length)
    : memory_(memory_length), block_(block_length) {
  for (std::size_t first = memory_length; first < kernel.size(); first += block_length) {
    const std::size_t last = std::min(first + block_length, kernel.size());
    double total = 0.0;
    for (std::size_t j = first; j < last; ++j) total += kernel[j];
    weights_.push_back(total / static_cast<double>(last - first));
  }
  sums_.assign(weights_.size(), 0.0);
}

void BlockedTail::reset() { std::fill(sums_.begin(), sums_.end(), 0.0); }

double BlockedTail::step(const double* history, std::size_t k) {
  // Block b holds lags [memory + b·block, memory + (b+1)·block): e_{k−first} enters it now and
  // e_{k−first−block} leaves it. Only the blocks that have begun (first <= k) count.
  std::size_t begun = 0;
  for (std::size_t first = memory_; begun < weights_.size() && first <= k; ++begun, first += block_) {
    const double leaving = k >= first + block_ ? history[k - first - block_] : 0.0;
    sums_[begun] = (sums_[begun] + history[k - first]) - leaving;
  }
  // Σ_b weight_b · sum_b in the controller's one summation order (summation.hpp).
  double total[1][1];
  interleaved_dot_products<1, 1>(weights_.data(), {sums_.data()}, begun, total);
  return total[0][0];
}

FractionalOperator::FractionalOperator(double alpha, double sample_time_s,
                                       const FractionalSettings& settings, std::size_t max_samples)
    : settings_(settings) {
  settings.validate(sample_time_s);
  if (settings.method == FractionalMethod::oustaloup) {
    const OustaloupFilter f = OustaloupFilter::design(alpha, settings.oustaloup_order,
                                                      settings.band_low_rad_s,
                                                      settings.band_high_rad_s);
    oustaloup_gain_ = f.gain;
    for (std::size_t k = 0; k < f.zeros.size(); ++k) {
      const DiscreteSection s = DiscreteSection::tustin(f.zeros[k], f.poles[k], sample_time_s);
      section_b0_.push_back(s.b0);
      section_b1_.push_back(s.b1);
      section_a1_.push_back(s.a1);
    }
    section_input_.assign(f.zeros.size(), 0.0);
    section_output_.assign(f.zeros.size(), 0.0);
    return;
  }
  const bool full_memory = settings.method == FractionalMethod::gl || settings.method == FractionalMethod::gl_fft;
  const std::size_t kept = full_memory ? max_samples
                               : std::min<std::size_t>(max_samples, settings.memory_length);
  if (settings.method == FractionalMethod::gl_blocked) {
    tail_.emplace_back(grunwald_letnikov_weights(alpha, max_samples), kept,
                       static_cast<std::size_t>(settings.block_length));
  }
  weights_ = grunwald_letnikov_weights(alpha, kept);
  scale_ = std::pow(sample_time_s, -alpha);
  history_.reserve(max_samples);
}

void FractionalOperator::reset() {
  history_.clear();
  for (BlockedTail& t : tail_) t.reset();
  std::fill(section_input_.begin(), section_input_.end(), 0.0);
  std::fill(section_output_.begin(), section_output_.end(), 0.0);
}

double FractionalOperator::step(double e) {
  if (settings_.method == FractionalMethod::oustaloup) {
    double x = e;
    for (std::size_t k = 0; k < section_b0_.size(); ++k) {
      const double y = section_b0_[k] * x + section_b1_[k] * section_input_[k] -
                       section_a1_[k] * section_output_[k];
      section_input_[k] = x;
      section_output_[k] = y;
      x = y;
    }
    return oustaloup_gain_ * x;
  }
  if (history_.size() == history_.capacity()) {
    throw std::logic_error("FractionalOperator::step: more samples than max_samples");
  }
  history_.push_back(e);
  const std::size_t k = history_.size() - 1;
  const std::size_t terms = std::min(history_.size(), weights_.size());
  double sum = 0.0;
  for (std::size_t j = 0; j < terms; ++j) sum += weights_[j] * history_[k - j];
  for (BlockedTail& t : tail_) sum += t.step(history_.data(), k);
  // Scaling after the sum keeps orders ±1 exactly the backward difference / rectangle sum.
  return scale_ * sum;
}

}  // namespace fopid
