#include "fopid/tuning/robust_settings.hpp"

#include <string>

#include "fopid/support/errors.hpp"

namespace fopid {

RiskMeasure default_robust_risk() { return {RiskMeasure::Kind::cvar, 0.9}; }

namespace {

void check_range(const char* field, std::int64_t value, std::int64_t low, std::int64_t high) {
  if (value < low || value > high) {
    throw InputError(std::string("RobustSettings::") + field + " = " + std::to_string(value) +
                     ": must be in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  }
}

}  // namespace

void RobustSettings::validate() const {
  check_range("samples", samples, 1, kMaxRobustSamples);
  check_range("validation_draws", validation_draws, 0, kMaxValidationDraws);
  // A RiskMeasure made in code rather than by parse_risk: the same rule.
  parse_risk(risk.to_string(), "RobustSettings::risk");
}

nlohmann::json RobustSettings::objective_json() const {
  return {{"uncertainty", uncertainty_to_json(uncertainty)},
          {"samples", samples},
          {"risk", risk.to_string()}};
}

}  // namespace fopid
