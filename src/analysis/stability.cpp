#include "fopid/analysis/stability.hpp"

#include <exception>

#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

double common_sample_time(const std::vector<Scenario>& scenarios, const std::string& where) {
  if (scenarios.empty()) throw InputError(where + ": no scenario given");
  const Scenario& first = scenarios.front();
  for (const Scenario& s : scenarios) {
    if (s.sample_time_s != first.sample_time_s) {
      throw InputError(where + ": scenarios " + first.id + " (T0 = " + format_double(first.sample_time_s) +
                       " s) and " + s.id + " (T0 = " + format_double(s.sample_time_s) +
                       " s) have different sample times; the margins need one");
    }
  }
  return first.sample_time_s;
}

MarginPair stability_margins(const Gains& gains, double sample_time_s, const LoopElements& loop) {
  return {loop_margins(OpenLoop(gains, LoopDomain::continuous, sample_time_s, loop)),
          loop_margins(OpenLoop(gains, LoopDomain::discrete, sample_time_s, loop))};
}

StabilityAnalysis analyze_stability(const std::vector<Scenario>& scenarios, const Gains& gains,
                                    const SimOptions& options, const ProbeSettings& probe, bool with_probes,
                                    int threads) {
  StabilityAnalysis analysis;
  analysis.gains = gains;
  analysis.sample_time_s = common_sample_time(scenarios, "analyze");
  const MarginPair margins = stability_margins(gains, analysis.sample_time_s, options.loop);
  analysis.continuous = margins.continuous;
  analysis.discrete = margins.discrete;
  if (!with_probes) return analysis;
  for (const Scenario& s : scenarios) {
    options.validate(s.sample_time_s);
    probe.validate(s);
  }
  analysis.probes.resize(scenarios.size());
  std::exception_ptr error;
  const int count = static_cast<int>(scenarios.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < count; ++i) {
    try {
      analysis.probes[i] = probe_scenario(scenarios[i], gains, options, probe);
    } catch (...) {
#pragma omp critical(fopid_probe_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return analysis;
}

nlohmann::json stability_to_json(const StabilityAnalysis& analysis) {
  nlohmann::json probes = nlohmann::json::array();
  for (const ProbeResult& p : analysis.probes) probes.push_back(probe_to_json(p));
  return {{"margins", {{"continuous", margins_to_json(analysis.continuous)},
                       {"discrete", margins_to_json(analysis.discrete)}}},
          {"probes", probes}};
}

}  // namespace fopid
