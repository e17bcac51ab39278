#include "fopid/tuning/frequency_specs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {
namespace {

void check_bound(const std::optional<FrequencyBound>& bound, const std::string& flag) {
  if (!bound) return;
  if (!std::isfinite(bound->omega_rad_s) || bound->omega_rad_s <= 0) {
    throw InputError(flag + " frequency = " + format_double(bound->omega_rad_s) + ": must be a finite number > 0 rad/s");
  }
  if (!std::isfinite(bound->limit_db)) {
    throw InputError(flag + " limit = " + format_double(bound->limit_db) + ": must be a finite number of dB");
  }
}

double db(double magnitude) { return 20.0 * std::log10(magnitude); }

}  // namespace

void FrequencySpecs::validate() const {
  if (!std::isfinite(crossover_rad_s) || crossover_rad_s <= 0) {
    throw InputError("FrequencySpecs::crossover_rad_s = " + format_double(crossover_rad_s) + ": must be a finite number > 0 rad/s");
  }
  if (!std::isfinite(phase_margin_deg) || phase_margin_deg <= 0 || phase_margin_deg >= 180) {
    throw InputError("FrequencySpecs::phase_margin_deg = " + format_double(phase_margin_deg) + ": must lie in (0, 180) degrees");
  }
  check_bound(noise_rejection, "FrequencySpecs::noise_rejection");
  check_bound(disturbance_rejection, "FrequencySpecs::disturbance_rejection");
}

FrequencyBound parse_frequency_bound(const std::string& text, const std::string& flag) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() != 2) {
    throw InputError(flag + " = \"" + text + "\": expected W:A_dB, a frequency in rad/s and a limit in dB (e.g. 10:-20)");
  }
  return {parse_double(trim(parts[0]), flag + " frequency"), parse_double(trim(parts[1]), flag + " limit")};
}

FrequencySpecResiduals frequency_spec_residuals(const SisoController& controller, const TransferFunction& plant,
                                                const FrequencySpecs& specs) {
  using std::numbers::pi;
  const double wc = specs.crossover_rad_s;
  const std::complex<double> loop = controller.frequency_response(wc) * plant.frequency_response(wc);
  FrequencySpecResiduals r;
  r.magnitude = std::log(std::abs(loop));
  r.phase_rad = std::remainder(std::arg(loop) + pi - specs.phase_margin_deg * pi / 180.0, 2 * pi);
  if (specs.flat_phase) r.slope_rad = (controller.log_slope(wc) + plant.log_slope(wc)).imag();
  const auto loop_at = [&](double w) { return controller.frequency_response(w) * plant.frequency_response(w); };
  if (specs.noise_rejection) {
    const std::complex<double> l = loop_at(specs.noise_rejection->omega_rad_s);
    r.noise_excess_db = std::max(0.0, db(std::abs(l / (1.0 + l))) - specs.noise_rejection->limit_db);
  }
  if (specs.disturbance_rejection) {
    const std::complex<double> l = loop_at(specs.disturbance_rejection->omega_rad_s);
    r.disturbance_excess_db = std::max(0.0, db(std::abs(1.0 / (1.0 + l))) - specs.disturbance_rejection->limit_db);
  }
  return r;
}

double frequency_spec_cost(const FrequencySpecResiduals& r) {
  const double excess = r.noise_excess_db + r.disturbance_excess_db;
  if (!std::isfinite(excess)) return 2 * kSpecInfeasible;
  if (excess > 0) return kSpecInfeasible + std::min(excess, kSpecInfeasible - 1);
  const double worst = std::max({std::abs(r.magnitude), std::abs(r.phase_rad), std::abs(r.slope_rad)});
  return std::isfinite(worst) ? std::min(worst, kSpecInfeasible - 1) : kSpecInfeasible - 1;
}

FrequencySpecProblem::FrequencySpecProblem(TransferFunction plant, SisoControllerSpec controller, FrequencySpecs specs,
                                           Bounds bounds, std::int64_t budget)
    : Problem(bounds, budget), plant_(std::move(plant)), controller_(controller), specs_(specs) {
  specs_.validate();
}

void FrequencySpecProblem::evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    costs[i] = frequency_spec_cost(frequency_spec_residuals(SisoController{controller_, points[i]}, plant_, specs_));
  }
}

}  // namespace fopid
