#include "fopid/outputs/draw_report.hpp"

#include <cstdio>

#include "fopid/control/gains.hpp"

namespace fopid {

namespace {

std::string exact(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string brief(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

std::string draw_costs_csv(const GainSetValidation& scored) {
  std::string out = "draw,cost,diverged\n";
  for (std::size_t d = 0; d < scored.costs.size(); ++d) {
    out += std::to_string(d) + "," + exact(scored.costs[d]) + "," +
           (scored.diverged[d] != 0 ? "1" : "0") + "\n";
  }
  return out;
}

nlohmann::json draw_summary_json(const GainSetValidation& scored, const UncertaintySet& set,
                                 std::uint64_t seed, const nlohmann::json& settings, std::size_t requested) {
  nlohmann::json j = {{"schema", kDrawsSchema},
          {"gains", gains_to_json(scored.gains)},
          {"uncertainty", uncertainty_to_json(set)},
          {"seed", seed},
          {"stream", "validation"},
          {"draws", scored.costs.size()},
          {"mean", scored.summary.mean},
          {"p50", scored.summary.p50},
          {"p90", scored.summary.p90},
          {"cvar90", scored.summary.cvar90},
          {"worst", scored.summary.worst},
          {"worst_draw", scored.worst_draw},
          {"diverged_fraction", scored.diverged_fraction},
          {"settings", settings}};
  if (scored.costs.size() < requested) {
    j["interrupted"] = true;
    j["requested_draws"] = requested;
  }
  return j;
}

std::string draw_summary_table(const GainSetValidation& scored) {
  return "| draws | mean | p50 | p90 | CVaR90 | worst (draw) | diverged |\n"
         "|---|---|---|---|---|---|---|\n| " +
         std::to_string(scored.costs.size()) + " | " + brief(scored.summary.mean) + " | " +
         brief(scored.summary.p50) + " | " + brief(scored.summary.p90) + " | " + brief(scored.summary.cvar90) +
         " | " + brief(scored.summary.worst) + " (" + std::to_string(scored.worst_draw) + ") | " +
         brief(100.0 * scored.diverged_fraction) + " % |\n";
}

}  // namespace fopid
