#pragma once
// The torque limit that figures and reports state (internal to outputs/): the limit a simulation
// actually applied, so that a robust result's figures do not say "no torque limit" under draws
// that clip every wheel at 0.5 N·m.
#include <optional>
#include <string>
#include <vector>

#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"

namespace fopid {

struct TorqueLimitText {
  std::string text;                // "no torque limit", "τmax 0.5 N·m", "τmax uniform in [0.4, 0.6] N·m", ...
  std::optional<double> value_N_m;  // the one limit every scenario has, when there is one value
};

// The limit of the scenarios as they are simulated (each robot's tau_max_N_m): "no torque
// limit", "<symbol> 0.5 N·m", or "torque limits per scenario" when they differ. `symbol` names the
// limit ("τ_{max}" in gnuplot's enhanced text, "τmax" in Markdown).
TorqueLimitText scenario_torque_limit(const std::vector<Scenario>& scenarios, const std::string& symbol);

// The limit of the draws of `set` on the scenarios: a scenario whose block gives tau_max_N_m is
// clipped at the draw of that distribution ("<symbol> 0.5 N·m" for a fixed value, "<symbol> uniform
// in [0.4, 0.6] N·m", ...), the others at their own limit; "torque limits per scenario" when the
// scenarios differ.
TorqueLimitText drawn_torque_limit(const UncertaintySet& set, const std::vector<Scenario>& scenarios,
                                   const std::string& symbol);

}  // namespace fopid
