#pragma once
// The stability analysis of one gain set (`fopid_tune analyze`, docs/model.md §10): the loop margins
// of the idealised channel, continuous and discrete, and the long-horizon probe of every scenario.
//
// The margins depend on the gains and T0 only: the idealised channel is a double integrator
// under either structure (exact in continuous time for the offset point, docs/model.md §9; for the
// paper's law it leaves out the m d v ω term, erratum E8, which is what the probe measures). The
// discrete form further assumes the commanded acceleration is held over each sample (the torques
// are). T0 is the scenarios' (they must agree).
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/analysis/loop_margins.hpp"
#include "fopid/analysis/probe.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"

namespace fopid {

struct StabilityAnalysis {
  Gains gains;
  double sample_time_s = 0.0;
  LoopMargins continuous, discrete;
  std::vector<ProbeResult> probes;  // one per scenario, in scenario order; empty without probes
};

// The scenarios' common T0. Throws InputError "<where>: scenarios a (T0 = 0.1 s) and b (T0 =
// 0.05 s) have different sample times" or for an empty list.
double common_sample_time(const std::vector<Scenario>& scenarios, const std::string& where);

// The discrete and continuous margins only (cheap: what a constrained tuning run checks), of the
// loop as deployed: with the derivative filter and (discrete) the latency of `loop` (open_loop.hpp).
struct MarginPair {
  LoopMargins continuous, discrete;
};
MarginPair stability_margins(const Gains& gains, double sample_time_s, const LoopElements& loop);

// Margins (with options.loop) and, with `with_probes`, every scenario's probe (run on `threads`
// threads; the result does not depend on the count). Throws InputError for bad gains, options or probe settings.
StabilityAnalysis analyze_stability(const std::vector<Scenario>& scenarios, const Gains& gains,
                                    const SimOptions& options, const ProbeSettings& probe, bool with_probes,
                                    int threads = 1);

// {"margins": {"continuous": .., "discrete": ..}, "probes": [..]} (margins_to_json, probe_to_json).
nlohmann::json stability_to_json(const StabilityAnalysis& analysis);

}  // namespace fopid
