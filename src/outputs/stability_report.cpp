#include "fopid/outputs/stability_report.hpp"

#include <optional>

#include "outputs/wording.hpp"

namespace fopid {

namespace {

std::string cell(const std::optional<double>& value) { return value ? six_digits(*value) : "—"; }

std::string margins_row(const char* domain, const LoopMargins& m) {
  return std::string("| ") + domain + " | " + cell(m.crossover_rad_s) + " | " + cell(m.phase_margin_deg) + " | " +
         cell(m.gain_margin_upper_db) + " | " + cell(m.gain_margin_lower_db) + " | " + six_digits(m.max_sensitivity) +
         " | " + cell(m.phase_slope_deg_per_decade) + " | " + (m.nyquist.stable ? "yes" : "no") + " |\n";
}

std::string stable_text(const ProbeResult& p) {
  if (p.diverged) return "no (diverged at " + cell(p.diverged_at_s) + " s)";
  return p.stable ? "yes" : "no";
}

const ProbeResult* line_probe(const StabilityAnalysis& a) {
  for (const ProbeResult& p : a.probes) {
    if (p.scenario == "line") return &p;
  }
  return a.probes.empty() ? nullptr : &a.probes.front();
}

}  // namespace

std::string stability_markdown(const StabilityAnalysis& a, const SimOptions& options) {
  std::string out = "Gains " + to_string(a.gains) + ", ";
  out += options.controller.structure == ControlStructure::offset_point
             ? "offset-point controller (look-ahead " + six_digits(options.controller.lookahead_m) + " m)"
             : std::string("the paper's computed-torque controller");
  out += ", T0 = " + six_digits(a.sample_time_s) + " s.\n\n";
  out += "Loop margins of the idealised channel (a double integrator under the FOPID; exact in "
         "continuous time for the offset point, without the uncancelled m d v ω term for the paper's law; "
         "the discrete form holds the commanded acceleration over each sample):\n\n";
  out += "| domain | crossover (rad/s) | phase margin (°) | upper gain margin (dB) | lower gain margin (dB) | Ms | "
         "phase slope at crossover (°/decade) | closed loop stable (Nyquist) |\n";
  out += "|---|---|---|---|---|---|---|---|\n";
  out += margins_row("continuous", a.continuous);
  out += margins_row("discrete", a.discrete);
  if (a.probes.empty()) return out;
  out += "\nLong-horizon probe: each scenario's reference continued for " + six_digits(a.probes.front().horizon_s) +
         " s; σ is the growth rate of the lateral error's envelope after the first quarter (Theil–Sen fit "
         "over 27 windows); stable when σ < ln 2 / (2 horizon) = " + six_digits(a.probes.front().tolerance_per_s) +
         " /s.\n\n";
  out += "| scenario | σ (1/s) | doubling time (s) | predicted m d v / I (1/s) | stable | envelope first → last window (m) |\n";
  out += "|---|---|---|---|---|---|\n";
  for (const ProbeResult& p : a.probes) {
    out += "| " + p.scenario + " | " + cell(p.growth_rate_per_s) + " | " + cell(p.doubling_time_s) + " | " +
           cell(p.predicted_growth_rate_per_s) + " | " + stable_text(p) + " | " + six_digits(p.first_envelope_m) +
           " → " + six_digits(p.last_envelope_m) + " |\n";
  }
  return out;
}

std::string stability_summary_header() {
  return "| gains | discrete PM (°) | discrete Ms | continuous PM (°) | line σ (1/s) | m d v / I (1/s) | "
         "every probe stable |\n|---|---|---|---|---|---|---|\n";
}

std::string stability_summary_row(const std::string& label, const StabilityAnalysis& a) {
  const ProbeResult* line = line_probe(a);
  bool all_stable = !a.probes.empty();
  for (const ProbeResult& p : a.probes) all_stable = all_stable && p.stable;
  return "| " + label + " | " + cell(a.discrete.phase_margin_deg) + " | " + six_digits(a.discrete.max_sensitivity) +
         " | " + cell(a.continuous.phase_margin_deg) + " | " + (line ? cell(line->growth_rate_per_s) : "—") + " | " +
         (line ? cell(line->predicted_growth_rate_per_s) : "—") + " | " + (all_stable ? "yes" : "no") + " |\n";
}

}  // namespace fopid
