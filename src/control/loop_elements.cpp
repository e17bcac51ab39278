#include "fopid/control/loop_elements.hpp"

#include <cmath>
#include <string>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

void LoopElements::validate() const {
  if (!(std::isfinite(derivative_filter_s) && derivative_filter_s >= 0)) {
    throw InputError("LoopElements::derivative_filter_s = " + format_double(derivative_filter_s) +
                     ": must be a finite number >= 0 (s; 0: no filter)");
  }
  if (latency_samples < 0 || latency_samples > kMaxLatencySamples) {
    throw InputError("LoopElements::latency_samples = " + std::to_string(latency_samples) + ": must be in [0, " +
                     std::to_string(kMaxLatencySamples) + "] (whole samples)");
  }
  if (torque_rate_limit_N_m_s && !(std::isfinite(*torque_rate_limit_N_m_s) && *torque_rate_limit_N_m_s > 0)) {
    throw InputError("LoopElements::torque_rate_limit_N_m_s = " + format_double(*torque_rate_limit_N_m_s) +
                     ": must be a finite number > 0 (N m/s per wheel)");
  }
}

DerivativeFilter DerivativeFilter::of(double derivative_filter_s, double sample_time_s) {
  if (derivative_filter_s <= 0.0) return {};
  const double denominator = derivative_filter_s + sample_time_s;
  return {derivative_filter_s / denominator, sample_time_s / denominator};
}

}  // namespace fopid
