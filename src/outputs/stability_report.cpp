#include "fopid/outputs/stability_report.hpp"

#include <cmath>
#include <optional>

#include "outputs/wording.hpp"
#include "support/json_reader.hpp"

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

}  // namespace

std::string stability_markdown(const StabilityAnalysis& a, const SimOptions& options) {
  std::string out = "Gains " + to_string(a.gains) + ", ";
  out += options.controller.structure == ControlStructure::offset_point
             ? "offset-point controller (look-ahead " + six_digits(options.controller.lookahead_m) + " m)"
             : std::string("the paper's computed-torque controller");
  out += ", T0 = " + six_digits(a.sample_time_s) + " s";
  if (options.loop.filtered()) out += ", derivative filter " + six_digits(options.loop.derivative_filter_s) + " s";
  if (options.loop.latency_samples > 0) out += ", latency " + std::to_string(options.loop.latency_samples) + " samples";
  if (options.loop.torque_rate_limit_N_m_s) {
    out += ", torque-rate limit " + six_digits(*options.loop.torque_rate_limit_N_m_s) + " N·m/s (not in the margins: "
           "it is not linear)";
  }
  out += ".\n\n";
  out += "Loop margins of the idealised channel (a double integrator under the FOPID; exact in "
         "continuous time for the offset point, without the uncancelled m d v ω term for the paper's law; "
         "the discrete form holds the commanded acceleration over each sample";
  if (options.loop.filtered() || options.loop.latency_samples > 0) {
    out += ", and is the loop as deployed: with the derivative filter, and the latency as z^-L (docs/model.md §11)";
  }
  out += "):\n\n";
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

namespace {

std::string json_cell(const nlohmann::json& v) { return v.is_number() ? six_digits(v.get<double>()) : "—"; }

}  // namespace

std::string stability_section(const std::vector<std::string>& paths, const std::vector<nlohmann::json>& analyses) {
  std::string rows;
  bool paper_line_drifts = false, offset_point_holds = false;
  double sigma_seen = 0.0, predicted_seen = 0.0;
  for (std::size_t i = 0; i < analyses.size(); ++i) {
    const std::string source = paths[i];
    const ObjectReader top(analyses[i], source, "");
    if (top.string("schema") != kAnalysisSchema) {
      top.fail("schema", " = \"" + top.string("schema") + "\": not an analysis file of fopid_tune analyze (expected \"" +
                             kAnalysisSchema + "\")");
    }
    const Gains gains = gains_from_json(top.field("gains"), source + ": gains");
    const ControllerSettings controller = ControllerSettings::from_json(top.field("controller"), source + ": controller");
    const nlohmann::json& margins = top.field("margins");
    const nlohmann::json& probes = top.field("probes");
    if (!margins.contains("discrete") || !margins.contains("continuous") || !probes.is_array()) {
      top.fail("margins", ": must hold continuous and discrete margins, and probes an array");
    }
    const nlohmann::json& d = margins["discrete"];
    const nlohmann::json& c = margins["continuous"];
    std::string line_sigma = "—", line_predicted = "—", stable = probes.empty() ? "—" : "yes";
    for (const nlohmann::json& p : probes) {
      if (!p.value("stable", false)) stable = "no";
      if (p.value("scenario", "") != "line") continue;
      line_sigma = json_cell(p.value("growth_rate_per_s", nlohmann::json()));
      line_predicted = json_cell(p.value("predicted_growth_rate_per_s", nlohmann::json()));
      const nlohmann::json sigma = p.value("growth_rate_per_s", nlohmann::json());
      const nlohmann::json predicted = p.value("predicted_growth_rate_per_s", nlohmann::json());
      if (controller.structure == ControlStructure::paper && sigma.is_number() && predicted.is_number() &&
          !p.value("stable", true) &&
          std::abs(sigma.get<double>() - predicted.get<double>()) <= 0.1 * predicted.get<double>()) {
        paper_line_drifts = true;
        sigma_seen = sigma.get<double>();
        predicted_seen = predicted.get<double>();
      }
      if (controller.structure == ControlStructure::offset_point && p.value("stable", false)) offset_point_holds = true;
    }
    const std::string law = controller.structure == ControlStructure::offset_point
                                ? "offset point (l = " + six_digits(controller.lookahead_m) + " m)"
                                : std::string("paper's");
    rows += "| `" + source + "` | " + law + " | " + to_string(gains) + " | " + json_cell(d.value("phase_margin_deg", nlohmann::json())) +
            " | " + json_cell(d.value("max_sensitivity", nlohmann::json())) + " | " +
            json_cell(c.value("phase_margin_deg", nlohmann::json())) + " | " + line_sigma + " | " + line_predicted + " | " +
            stable + " |\n";
  }
  std::string out =
      "Loop margins of the idealised channel and the long-horizon probes (`fopid_tune analyze`, docs/model.md §10): "
      "the discrete phase margin and Ms as the controller runs at T0, the continuous phase margin, the growth "
      "rate σ of the line's lateral error over the probe, the paper-structure prediction m d v / I, and whether "
      "every scenario's probe is stable.\n\n"
      "| analysis | controller | gains | discrete PM (°) | discrete Ms | continuous PM (°) | line σ (1/s) | "
      "m d v / I (1/s) | every probe stable |\n|---|---|---|---|---|---|---|---|---|\n" +
      rows + "\n";
  if (paper_line_drifts) {
    out += "**What the paper's controller cannot do.** It cannot hold a straight line for long: its lateral error "
           "grows like e^{σt} with σ = " + six_digits(sigma_seen) + " /s (m d v / I = " + six_digits(predicted_seen) +
           " /s), doubling every " + six_digits(std::log(2.0) / sigma_seen) +
           " s, whatever the gains. Why: its computed torque leaves the term m d v ω uncancelled and reaches "
           "a lateral error only through the CG offset d (erratum E8), so the mode s = m d v / I is not "
           "moved by the gains at all; the paper's 60 s horizons hide it.";
    if (offset_point_holds) {
      out += " What to use instead: the offset-point controller (controller type `offset_point`, docs/model.md §9), "
             "which linearises a point ahead of the axle exactly: its line probe above is stable, the lateral error "
             "decaying.";
    }
    out += "\n";
  }
  return out;
}

}  // namespace fopid
