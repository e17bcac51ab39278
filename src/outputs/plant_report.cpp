#include "fopid/outputs/plant_report.hpp"

#include <algorithm>
#include <cmath>

#include "fopid/analysis/plant_loop.hpp"
#include "fopid/outputs/plant_figures.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "outputs/wording.hpp"
#include "support/json_reader.hpp"

namespace fopid {

namespace {

std::string cell(const std::optional<double>& value, const char* pattern = "%.6g") {
  return value ? format_number(pattern, *value) : std::string("-");
}

std::string peak(double value) { return std::isfinite(value) ? six_digits(value) : std::string("inf"); }

std::string stability(const LoopMargins& m, bool decided) {
  if (!decided) return "undecided";
  return m.nyquist.stable ? "stable" : "unstable (" + std::to_string(m.nyquist.unstable_closed_loop_poles) + " poles)";
}

std::string margins_row(const std::string& name, const LoopMargins& m, bool decided) {
  return "| " + name + " | " + cell(m.crossover_rad_s) + " | " + cell(m.phase_margin_deg, "%.4g") + " | " +
         cell(m.gain_margin_upper_db, "%.4g") + " | " + peak(m.max_sensitivity) + " | " +
         peak(m.max_complementary_sensitivity) + " | " + peak(m.max_noise_sensitivity) + " | " + stability(m, decided) +
         " |\n";
}

}  // namespace

bool is_plant_tune_json(const nlohmann::json& j) {
  return j.is_object() && j.contains("schema") && j["schema"] == kPlantTuneSchema;
}

PlantReport plant_tune_report(const nlohmann::json& j, const std::string& path, const ReportOptions& options) {
  const ObjectReader top(j, path, "");
  if (top.string("schema") != kPlantTuneSchema) {
    top.fail("schema", " = \"" + top.string("schema") + "\": not a plant tuning result (expected \"" +
                           kPlantTuneSchema + "\")");
  }
  const PlantRecord loop = plant_record_of_json(j, path);
  const SisoControllerForm form = loop.controller.spec.form;
  const auto& names = siso_parameter_names(form);
  const ObjectReader bounds = top.object("bounds");
  const ObjectReader lower = bounds.object("lower"), upper_bounds = bounds.object("upper");
  const std::optional<double> limit = top.optional_number("max_sensitivity", NumberRule::positive());
  std::string command = top.has("command") ? top.string("command") : std::string();

  // The loop again, from the gains: the numbers simulate --plant and analyze --plant give.
  std::vector<SisoRun> runs;
  SisoOptions traced = loop.options;
  traced.record_trace = true;  // for the input's extremes, against the limits
  for (const SisoScenario& s : loop.scenarios) {
    runs.push_back({std::string(to_string(s.task)), s, simulate_siso(CompiledSisoScenario(s), loop.controller.gains, traced)});
  }
  const SisoPlant& plant = loop.scenarios.front().plant;
  const PlantLoopAnalysis analysis =
      analyze_plant_loop(loop.controller, plant.transfer, loop.scenarios.front().timing.sample_time_s);
  const LoopMargins& m = analysis.continuous;

  PlantReport report;
  std::vector<std::string>& w = report.warnings;
  std::string gains = "| gain | value | lower bound | upper bound | note |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string name(names[i]);
    const double value = loop.controller.gains[i];
    const double lo = lower.number(name, NumberRule::any()), hi = upper_bounds.number(name, NumberRule::any());
    std::string note = lo == hi ? "fixed" : "";
    if (lo < hi && value - lo <= 0.01 * (hi - lo)) note = "**at its lower bound**";
    if (lo < hi && hi - value <= 0.01 * (hi - lo)) note = "**at its upper bound**";
    if (note.rfind("**at", 0) == 0) {
      w.push_back(name + " = " + six_digits(value) + " is at its " + (note.find("lower") != std::string::npos ? "lower" : "upper") +
                  " bound " + six_digits(note.find("lower") != std::string::npos ? lo : hi) +
                  " of the box searched: the optimum may lie outside it (widen the box)");
    }
    gains += "| " + name + " | " + format_number("%.10g", value) + " | " + six_digits(lo) + " | " + six_digits(hi) +
             " | " + note + " |\n";
  }
  const bool stable = analysis.stability_decided && m.nyquist.stable;
  if (limit && !(stable && m.max_sensitivity <= *limit)) {
    w.push_back("the tuning's constraint Ms <= " + six_digits(*limit) + " with a stable loop is not met (Ms " +
                peak(m.max_sensitivity) + ", " + stability(m, analysis.stability_decided) + ")");
  }
  if (!analysis.stability_decided) {
    w.push_back("the closed loop's stability is not decided (|L| does not fall below 1/2 at high frequency with dead time)");
  } else if (!m.nyquist.stable) {
    w.push_back("the closed loop is unstable (" + std::to_string(m.nyquist.unstable_closed_loop_poles) +
                " closed-loop poles in the right half-plane)");
  }
  if (m.max_sensitivity > kWarnedSensitivity) {
    w.push_back("Ms = " + peak(m.max_sensitivity) + " is above " + six_digits(kWarnedSensitivity) +
                ": the loop is sensitive to plant changes (distance to -1 only " + six_digits(1.0 / m.max_sensitivity) + ")");
  }
  if (m.phase_margin_deg && *m.phase_margin_deg < kWarnedPhaseMarginDeg) {
    w.push_back("the phase margin " + format_number("%.4g", *m.phase_margin_deg) + "° is below " +
                six_digits(kWarnedPhaseMarginDeg) + "°");
  }
  std::string tasks = "| task | horizon s | step s | cost (" + upper(to_string(loop.options.criterion)) +
                      ") | IAE | ISE | effort | overshoot % | settling s (2 %) | max abs u |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SisoRun& run : runs) {
    const SisoMetrics& r = run.result.metrics;
    tasks += "| " + run.id + " | " + six_digits(run.scenario.timing.horizon_s()) + " | " +
             six_digits(run.scenario.timing.sample_time_s) + " | " + six_digits(run.result.cost) + " | " + six_digits(r.iae) +
             " | " + six_digits(r.ise) + " | " + six_digits(r.effort) + " | " + cell(r.overshoot_percent, "%.4g") + " | " +
             cell(r.settling_time_s, "%.4g") + " | " + format_number("%.4g", r.max_abs_input) + " |\n";
    if (r.diverged) {
      w.push_back(run.id + " diverged (|e| above the error cap at step " + std::to_string(r.diverged_at_step) + ")");
    } else if (!r.settling_time_s) {
      w.push_back(run.id + " does not settle within 2 % by the end of its horizon (" +
                  six_digits(run.scenario.timing.horizon_s()) + " s; final error " + format_number("%.4g", r.final_error) + ")");
    }
    if (r.overshoot_percent && *r.overshoot_percent > kWarnedOvershootPercent) {
      w.push_back(run.id + " overshoots by " + format_number("%.4g", *r.overshoot_percent) + " % (above " +
                  six_digits(kWarnedOvershootPercent) + " %)");
    }
    double lowest = 0.0, highest = 0.0;
    for (const SisoTraceRow& row : run.result.trace) {
      lowest = std::min(lowest, row.u);
      highest = std::max(highest, row.u);
    }
    const std::optional<double> reached = plant.limits.min && lowest <= *plant.limits.min   ? plant.limits.min
                                          : plant.limits.max && highest >= *plant.limits.max ? plant.limits.max
                                                                                               : std::nullopt;
    if (reached) w.push_back(run.id + ": the actuator reaches its limit " + six_digits(*reached) + " (the loop saturates)");
  }

  std::string& out = report.markdown;
  out = "# Plant tuning: `" + path + "`\n\n";
  if (!command.empty()) out += "Made by `" + command + "`.";
  for (const ObjectReader& run : top.object_array("runs")) {
    out += " Optimiser " + run.string("optimizer") + ", seed " + std::to_string(run.unsigned_integer("seed", UINT64_MAX)) +
           ", " + count_of(static_cast<std::size_t>(run.integer("evaluations", 0, INT64_MAX)), "evaluation") + ".";
  }
  out += "\n\n## Plant\n\n`G(s) = " + plant.transfer.to_expression() + "`" +
         (plant.name.empty() ? std::string() : " (" + plant.name + ")") + "; dead time " + six_digits(plant.transfer.delay_s) +
         " s; actuator " +
         (plant.limits.min || plant.limits.max
              ? "limits [" + cell(plant.limits.min) + ", " + cell(plant.limits.max) + "]"
              : std::string("unlimited")) +
         ".\n\n## Controller\n\n`" + std::string(to_string(form)) + "`" +
         (loop.controller.spec.derivative_filter_s
              ? " with a derivative filter Tf = " + six_digits(*loop.controller.spec.derivative_filter_s) + " s"
              : std::string()) +
         ", gains `" + siso_gains_text(loop.controller) + "`\n\n" + gains;
  out += "\n## Loop\n\n| loop | crossover rad/s | phase margin deg | gain margin dB | Ms | Mt | max abs CS | closed loop |\n"
         "|---|---|---|---|---|---|---|---|\n" +
         margins_row("continuous", m, analysis.stability_decided) +
         margins_row("discrete (h = " + six_digits(analysis.sample_time_s) + " s)", analysis.discrete, true);
  if (limit) out += "\nConstraint: Ms <= " + six_digits(*limit) + " with a stable loop.\n";
  out += "\n## Tasks\n\n" + tasks + "\n## Warnings\n\n";
  if (w.empty()) out += "None.\n";
  for (const std::string& line : w) out += "- " + line + ".\n";
  if (!options.figures_dir.empty()) {
    out += "\n## Figures\n\n";
    for (const std::string& name : plant_figure_names(loop)) out += report_figure_link(options, path, name, name) + "\n\n";
  }
  return report;
}

}  // namespace fopid
