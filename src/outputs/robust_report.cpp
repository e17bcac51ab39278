#include "outputs/robust_report.hpp"

#include "fopid/control/gains.hpp"
#include "fopid/outputs/robust_figures.hpp"
#include "outputs/wording.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

std::string g4(double v) { return format_number("%.4g", v); }

std::string gains_cell(const Gains& g) {
  return g4(g.Kp) + ", " + g4(g.Ki) + ", " + g4(g.Kd) + ", " + g4(g.a) + ", " + g4(g.b);
}

}  // namespace

std::string heldout_validation_markdown(const ResultFile& result) {
  if (!result.robust) return "";
  const ResultRobust& robust = *result.robust;
  if (robust.validation_draws == 0 || robust.gain_sets.empty()) {
    return "No held-out validation: the run was not validated (no held-out draws were asked for, or it was "
           "interrupted), so the costs above are on the training draws alone.\n";
  }
  std::string out = "Held-out validation: " + std::to_string(robust.validation_draws) +
                    " draws of the validation stream (draw seed " + std::to_string(robust.draw_seed) +
                    "), never seen by the search, every gain set on the same draws; a draw's cost is " +
                    upper(to_string(result.options.criterion)) + " summed over the scenarios.\n\n";
  out += "| gain set | Kp, Ki, Kd, a, b | mean | p50 | p90 | CVaR90 | worst | diverged |\n"
         "|---|---|---|---|---|---|---|---|\n";
  const ResultGainSet* tuned = nullptr;
  for (const ResultGainSet& g : robust.gain_sets) {
    const bool is_tuned = tuned == nullptr && g.gains == result.optimal && g.label.ends_with(" optimum");
    if (is_tuned) tuned = &g;
    const std::string name = is_tuned ? "**" + g.label + " (robust)**" : g.label;
    out += "| " + name + " | " + gains_cell(g.gains) + " | " + g4(g.summary.mean) + " | " + g4(g.summary.p50) +
           " | " + g4(g.summary.p90) + " | " + g4(g.summary.cvar90) + " | " + g4(g.summary.worst) + " | " +
           g4(100.0 * g.diverged_fraction) + " % |\n";
  }
  if (tuned != nullptr) {
    out += "\nThe robust optimum's held-out CVaR90 (the mean of the worst tenth of the draws) is " +
           g4(tuned->summary.cvar90) + ":";
    bool first = true;
    for (const ResultGainSet& g : robust.gain_sets) {
      if (&g == tuned || g.label == "initial") continue;
      const double ratio = tuned->summary.cvar90 / g.summary.cvar90;
      out += std::string(first ? "" : ";") + " " + g4(ratio) + " × that of " + g.label + " (" +
             g4(g.summary.cvar90) + ", " + (ratio < 1.0 ? "lower" : "not lower") + ")";
      first = false;
    }
    out += ".\n";
  }
  return out;
}

std::string robust_report_section(const ResultFile& result,
                                  const std::function<std::string(const std::string&, const std::string&)>& image) {
  if (!result.robust) return "";
  const ResultRobust& robust = *result.robust;
  std::string out = "### Robust tuning: held-out validation\n\n";
  out += "Tuned for the robot as it will be: every candidate scored on the same " + std::to_string(robust.samples) +
         " training draws of the uncertainty set recorded in `" + robust.uncertainty.file + "` (plant mass, inertia, CG offset and wheel radii "
         "drawn, pose noise, torque limit, as the set says), minimising `" + robust.risk.to_string() +
         "` of the draw costs (a draw's cost is the criterion summed over the scenarios). The Table-1 costs above "
         "are that objective; the per-scenario numbers below are of the nominal robot.\n\n";
  out += heldout_validation_markdown(result) + "\n";
  if (robust.validation_draws == 0 || robust.gain_sets.empty() || !image) return out;
  out += "Held-out cost distribution of every gain set, and the worst held-out draw of the robust optimum "
         "(the scenario where it costs most) beside the nominal gains on the same draw:\n\n";
  out += image("heldout_ecdf", "held-out cost distribution") + "\n\n";
  out += "| path on the worst draw | true posture errors on the worst draw |\n|---|---|\n| " +
         image("worst_draw_path", "worst draw: path") + " | " + image("worst_draw_errors", "worst draw: errors") +
         " |\n\n";
  return out;
}

}  // namespace fopid
