#include "outputs/torque_limits.hpp"

#include <variant>

#include "outputs/wording.hpp"

namespace fopid {

namespace {

struct OneLimit {
  std::string text;
  std::optional<double> value_N_m;
  bool operator==(const OneLimit&) const = default;
};

OneLimit own_limit(const Scenario& s, const std::string& symbol) {
  if (!s.robot.tau_max_N_m) return {"no torque limit", std::nullopt};
  return {symbol + " " + legend_number(*s.robot.tau_max_N_m) + " N·m", s.robot.tau_max_N_m};
}

std::string range(double low, double high) { return "[" + legend_number(low) + ", " + legend_number(high) + "] N·m"; }

OneLimit drawn_limit(const Distribution& d, const std::string& symbol) {
  if (const auto* fixed = std::get_if<FixedValue>(&d)) {
    return {symbol + " " + legend_number(fixed->value) + " N·m", fixed->value};
  }
  if (const auto* u = std::get_if<UniformRange>(&d)) return {symbol + " uniform in " + range(u->low, u->high), {}};
  if (const auto* u = std::get_if<LogUniformRange>(&d)) return {symbol + " log-uniform in " + range(u->low, u->high), {}};
  const auto& n = std::get<TruncatedNormal>(d);
  return {symbol + " normal (mean " + legend_number(n.mean) + ", sd " + legend_number(n.sd) + ") in " +
              range(n.low, n.high),
          {}};
}

TorqueLimitText common(const std::vector<OneLimit>& limits) {
  for (const OneLimit& l : limits) {
    if (!(l == limits.front())) return {"torque limits per scenario", std::nullopt};
  }
  if (limits.empty()) return {"no torque limit", std::nullopt};
  return {limits.front().text, limits.front().value_N_m};
}

}  // namespace

TorqueLimitText scenario_torque_limit(const std::vector<Scenario>& scenarios, const std::string& symbol) {
  std::vector<OneLimit> limits;
  for (const Scenario& s : scenarios) limits.push_back(own_limit(s, symbol));
  return common(limits);
}

TorqueLimitText drawn_torque_limit(const UncertaintySet& set, const std::vector<Scenario>& scenarios,
                                   const std::string& symbol) {
  std::vector<OneLimit> limits;
  for (const Scenario& s : scenarios) {
    const UncertaintyBlock block = set.for_scenario(s.id);
    limits.push_back(block.tau_max_N_m ? drawn_limit(*block.tau_max_N_m, symbol) : own_limit(s, symbol));
  }
  return common(limits);
}

}  // namespace fopid
