#include "fopid/outputs/siso_report.hpp"

#include <cmath>

#include "fopid/model/siso_plant.hpp"
#include "outputs/wording.hpp"

namespace fopid {

std::string siso_trace_csv(const std::vector<SisoTraceRow>& trace) {
  std::string out = "t,r,y,e,u,d\n";
  out.reserve(out.size() + trace.size() * 120);
  for (const SisoTraceRow& row : trace) {
    const double values[] = {row.t, row.r, row.y, row.e, row.u, row.d};
    for (std::size_t i = 0; i < std::size(values); ++i) {
      if (i > 0) out += ',';
      out += format_number("%.17g", values[i]);
    }
    out += '\n';
  }
  return out;
}

nlohmann::json siso_gains_json(const SisoController& controller) {
  nlohmann::json j = nlohmann::json::object();
  const auto& names = siso_parameter_names(controller.spec.form);
  for (std::size_t i = 0; i < names.size(); ++i) j[std::string(names[i])] = controller.gains[i];
  return j;
}

std::string siso_plant_label(const SisoPlant& plant) {
  std::string out = plant.name.empty() ? "" : plant.name + ": ";
  out += plant.transfer.to_expression();
  if (plant.limits.min || plant.limits.max) {
    out += ", u in [" + (plant.limits.min ? format_number("%.10g", *plant.limits.min) : std::string("-inf")) + ", " +
           (plant.limits.max ? format_number("%.10g", *plant.limits.max) : std::string("inf")) + "]";
  }
  return out;
}

std::string siso_gains_text(const SisoController& controller) {
  std::string out;
  const auto& names = siso_parameter_names(controller.spec.form);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ',';
    out += std::string(names[i]) + "=" + format_number("%.10g", controller.gains[i]);
  }
  return out;
}

namespace {

double total_cost(const std::vector<SisoRun>& runs) {
  double total = 0.0;
  for (const SisoRun& run : runs) total += run.result.cost;
  return total;
}

std::string optional_number(const std::optional<double>& value, const char* pattern) {
  return value ? format_number(pattern, *value) : std::string("-");
}

}  // namespace

nlohmann::json siso_metrics_file_json(const SisoController& controller, const SisoOptions& options,
                                      const std::vector<SisoRun>& runs) {
  nlohmann::json j;
  j["schema"] = kSisoSimulationSchema;
  j["plant"] = runs.empty() ? nlohmann::json() : siso_plant_to_json(runs.front().scenario.plant);
  j["controller"] = {{"form", std::string(to_string(controller.spec.form))},
                     {"derivative_filter_s", controller.spec.derivative_filter_s
                                                 ? nlohmann::json(*controller.spec.derivative_filter_s)
                                                 : nlohmann::json()}};
  j["gains"] = siso_gains_json(controller);
  j["criterion"] = std::string(to_string(options.criterion));
  j["error_cap"] = options.error_cap;
  nlohmann::json ids = nlohmann::json::array(), tasks = nlohmann::json::object();
  for (const SisoRun& run : runs) {
    ids.push_back(run.id);
    nlohmann::json t = siso_metrics_to_json(run.result.metrics, run.result.cost);
    t["horizon_s"] = run.scenario.timing.horizon_s();
    t["sample_time_s"] = run.scenario.timing.sample_time_s;
    t["steps"] = run.scenario.timing.steps;
    t["delay_steps"] = run.scenario.delay_steps();
    tasks[run.id] = t;
  }
  j["task_ids"] = ids;
  j["tasks"] = tasks;
  j["total_cost"] = total_cost(runs);
  return j;
}

std::string siso_metrics_table(const SisoController& controller, const SisoOptions& options,
                               const std::vector<SisoRun>& runs) {
  const std::string criterion = upper(to_string(options.criterion));
  std::string out = "| task | horizon s | step s | cost (" + criterion +
                    ") | IAE | ISE | effort | overshoot % | settling s (2 %) | max abs u |\n";
  out += "|---|---|---|---|---|---|---|---|---|---|\n";
  std::string notes;
  for (const SisoRun& run : runs) {
    const SisoMetrics& m = run.result.metrics;
    out += "| " + run.id + " | " + format_number("%.6g", run.scenario.timing.horizon_s()) + " | " +
           format_number("%.6g", run.scenario.timing.sample_time_s) + " | " + format_number("%.6g", run.result.cost) +
           " | " + format_number("%.6g", m.iae) + " | " + format_number("%.6g", m.ise) + " | " +
           format_number("%.6g", m.effort) + " | " + optional_number(m.overshoot_percent, "%.4g") + " | " +
           optional_number(m.settling_time_s, "%.4g") + " | " + format_number("%.4g", m.max_abs_input) + " |\n";
    if (m.diverged) {
      notes += "Warning: " + run.id + " diverged (|e| above the error cap " + format_number("%g", options.error_cap) +
               " at step " + std::to_string(m.diverged_at_step) + "); its cost charges the cap from there.\n";
    } else if (!m.settling_time_s) {
      notes += "Warning: " + run.id + " did not settle within 2 % by the end of its horizon (" +
               format_number("%g", run.scenario.timing.horizon_s()) + " s); its final error is " +
               format_number("%.4g", m.final_error) + ".\n";
    }
  }
  out += "| **total** | | | " + format_number("%.6g", total_cost(runs)) + " | | | | | | |\n";
  return "Controller: " + std::string(to_string(controller.spec.form)) + " " + siso_gains_text(controller) + "\n\n" +
         out + notes;
}

std::string plant_loop_table(const SisoController& controller, const PlantLoopAnalysis& analysis) {
  const auto cell = [](const std::optional<double>& v, const char* pattern) {
    return v ? format_number(pattern, *v) : std::string("-");
  };
  const auto peak = [](double v) { return std::isfinite(v) ? format_number("%.4g", v) : std::string("inf"); };
  std::string out = "Controller: " + std::string(to_string(controller.spec.form)) + " " + siso_gains_text(controller) +
                    "\n\n| loop | crossover rad/s | phase margin deg | gain margin dB | Ms | Mt | max abs CS | "
                    "phase slope deg/dec | stable |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string notes;
  for (const LoopMargins* m : {&analysis.continuous, &analysis.discrete}) {
    const bool continuous = m == &analysis.continuous;
    const std::string domain(to_string(m->domain));
    std::string stable = m->nyquist.stable ? "yes" : "no";
    if (continuous && !analysis.stability_decided) stable = "undecided";
    else if (m->nyquist.marginal) stable = "marginal";
    else if (!m->nyquist.stable) stable = "no (" + std::to_string(m->nyquist.unstable_closed_loop_poles) + " unstable poles)";
    out += "| " + domain + (continuous ? "" : " (h = " + format_number("%.6g", analysis.sample_time_s) + " s)") + " | " +
           cell(m->crossover_rad_s, "%.6g") + " | " + cell(m->phase_margin_deg, "%.4g") + " | " +
           cell(m->gain_margin_upper_db, "%.4g") + " | " + peak(m->max_sensitivity) + " | " +
           peak(m->max_complementary_sensitivity) + " | " + peak(m->max_noise_sensitivity) + " | " +
           cell(m->phase_slope_deg_per_decade, "%.4g") + " | " + stable + " |\n";
    if (continuous && !analysis.stability_decided) {
      notes += "Warning: with its dead time the loop's gain does not fall below 1/2 at high frequency (a derivative "
               "order at or above the plant's relative order): its stability is not decided; treat it as unstable.\n";
    } else if (!m->nyquist.stable) {
      notes += "Warning: the " + domain + " closed loop is " + (m->nyquist.marginal ? "marginal" : "unstable") + ".\n";
    }
  }
  return out + notes;
}

}  // namespace fopid
