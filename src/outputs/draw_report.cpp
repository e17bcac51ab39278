#include "fopid/outputs/draw_report.hpp"

#include <cstdio>

#include "fopid/control/gains.hpp"
#include "fopid/model/siso_plant.hpp"
#include "fopid/outputs/siso_report.hpp"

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

namespace {

// The summary's fields common to the robot's draws and a plant's.
nlohmann::json summary_fields(const GainSetValidation& scored, std::uint64_t seed, std::size_t requested) {
  nlohmann::json j = {{"seed", seed},
                      {"stream", "validation"},
                      {"draws", scored.costs.size()},
                      {"mean", scored.summary.mean},
                      {"p50", scored.summary.p50},
                      {"p90", scored.summary.p90},
                      {"cvar90", scored.summary.cvar90},
                      {"worst", scored.summary.worst},
                      {"worst_draw", scored.worst_draw},
                      {"diverged_fraction", scored.diverged_fraction}};
  if (scored.costs.size() < requested) {
    j["interrupted"] = true;
    j["requested_draws"] = requested;
  }
  return j;
}

}  // namespace

nlohmann::json draw_summary_json(const GainSetValidation& scored, const UncertaintySet& set,
                                 std::uint64_t seed, const nlohmann::json& settings, std::size_t requested) {
  nlohmann::json j = {{"schema", kDrawsSchema}, {"gains", gains_to_json(scored.gains)}, {"uncertainty", uncertainty_to_json(set)}};
  j.update(summary_fields(scored, seed, requested));
  j["settings"] = settings;
  return j;
}

nlohmann::json plant_draw_summary_json(const GainSetValidation& scored, const SisoController& controller,
                                       SisoOptions options, const std::vector<SisoScenario>& scenarios,
                                       const PlantRobustSettings& settings, std::size_t requested) {
  nlohmann::json ids = nlohmann::json::array();
  for (const SisoScenario& s : scenarios) ids.push_back(std::string(to_string(s.task)));
  const SisoControllerSpec& spec = controller.spec;
  nlohmann::json j = {
      {"schema", kPlantDrawsSchema},
      {"plant", siso_plant_to_json(scenarios.front().plant)},
      {"controller",
       {{"form", std::string(to_string(spec.form))},
        {"derivative_filter_s", spec.derivative_filter_s ? nlohmann::json(*spec.derivative_filter_s) : nlohmann::json()}}},
      {"gains", siso_gains_json(controller)},
      {"criterion", std::string(to_string(options.criterion))},
      {"error_cap", options.error_cap},
      {"task_ids", ids},
      {"uncertainty", settings.uncertainty.to_json()},
      {"horizon_s", settings.grid.horizon_s},
      {"sample_time_s", settings.grid.sample_time_s ? nlohmann::json(*settings.grid.sample_time_s) : nlohmann::json()}};
  j.update(summary_fields(scored, settings.draw_seed, requested));
  return j;
}

GainSetValidation gain_set_validation_of(const PlantValidation& validation, const std::string& label) {
  GainSetValidation g;
  g.label = label;
  g.summary = validation.summary;
  g.diverged_fraction = validation.diverged_fraction;
  g.costs = validation.costs;
  g.diverged = validation.diverged;
  g.worst_draw = validation.worst_draw;
  return g;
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
