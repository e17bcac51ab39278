#include "fopid/sim/siso_simulate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fopid/sim/simulate.hpp"
#include "fopid/support/errors.hpp"
#include "sim/siso_lanes.hpp"
#include "support/text.hpp"

namespace fopid {

void SisoOptions::validate() const {
  controller.validate("plant loop controller");
  if (!(std::isfinite(error_cap) && error_cap > 0)) {
    throw InputError("SisoOptions::error_cap = " + format_double(error_cap) + ": must be > 0");
  }
}

namespace {

void check_run(const CompiledSisoScenario& scenario, std::span<const ParameterVector> gains, const SisoOptions& options) {
  options.validate();
  for (const ParameterVector& g : gains) SisoController{options.controller, g}.validate("plant controller gains");
  if (scenario.sections().size() > sim::SisoLaneSimulation<1>::kMaxSections) {
    throw std::logic_error("simulate_siso: more plant sections than the lanes hold");
  }
}

template <std::size_t W>
void run_lanes(const CompiledSisoScenario& scenario, const ParameterVector* gains, std::size_t count,
               const SisoOptions& options, SisoResult* results) {
  sim::SisoLaneSimulation<W>(scenario, gains, count, options).run(results);
}

}  // namespace

SisoResult simulate_siso(const CompiledSisoScenario& scenario, const ParameterVector& gains, const SisoOptions& options) {
  check_run(scenario, std::span<const ParameterVector>(&gains, 1), options);
  SisoResult result;
  run_lanes<1>(scenario, &gains, 1, options, &result);
  return result;
}

void simulate_siso_batch(const CompiledSisoScenario& scenario, std::span<const ParameterVector> gains,
                         const SisoOptions& options, std::span<SisoResult> results) {
  if (gains.size() != results.size()) {
    throw std::logic_error("simulate_siso_batch: " + std::to_string(gains.size()) + " gains but " +
                           std::to_string(results.size()) + " slots");
  }
  check_run(scenario, gains, options);
  for (std::size_t first = 0; first < gains.size(); first += kSimulationLanes) {
    const std::size_t count = std::min(kSimulationLanes, gains.size() - first);
    // A lone candidate (NLopt's one point at a time) or a small group is not worth eight lanes.
    if (count == 1) {
      run_lanes<1>(scenario, gains.data() + first, 1, options, results.data() + first);
    } else if (count <= 4) {
      run_lanes<4>(scenario, gains.data() + first, count, options, results.data() + first);
    } else {
      run_lanes<kSimulationLanes>(scenario, gains.data() + first, count, options, results.data() + first);
    }
  }
}

}  // namespace fopid
