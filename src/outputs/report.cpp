#include "fopid/outputs/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "fopid/outputs/plots.hpp"
#include "fopid/support/errors.hpp"
#include "support/text.hpp"

namespace fopid {

namespace fs = std::filesystem;

void ReportOptions::validate() const {
  if (!(std::isfinite(settle_time_s) && settle_time_s >= 0)) {
    throw InputError("ReportOptions::settle_time_s = " + format_double(settle_time_s) +
                     ": must be >= 0");
  }
}

namespace {

std::string fmt(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string g6(double v) { return fmt("%.6g", v); }

// Largest |e| per channel from t = settle on; nullopt-like flag if no sample is that late.
struct SteadyErrors {
  bool any = false;
  ChannelValues max{};
};

SteadyErrors steady_errors(const SimResult& r, double settle_time_s) {
  SteadyErrors out;
  for (const TraceRow& row : r.trace) {
    if (row.t < settle_time_s) continue;
    out.any = true;
    const double e[3] = {std::abs(row.e_x), std::abs(row.e_y), std::abs(row.e_theta)};
    for (std::size_t c = 0; c < 3; ++c) out.max[c] = std::max(out.max[c], e[c]);
  }
  return out;
}

std::string errors_cell(const SteadyErrors& e, const SimResult& r) {
  if (r.metrics.diverged) return "diverges";
  if (!e.any) return "n/a";
  return fmt("%.4f", e.max[0]) + ", " + fmt("%.4f", e.max[1]) + ", " + fmt("%.4f", e.max[2]);
}

struct Resimulated {
  std::vector<SimResult> tuned, paper, initial;
};

Resimulated resimulate(const ResultFile& r) {
  Resimulated out;
  SimOptions options = r.options;
  options.record_trace = true;
  for (const Scenario& s : r.scenarios) {
    const CompiledScenario compiled(s);
    out.tuned.push_back(simulate(compiled, r.optimal, options));
    out.paper.push_back(simulate(compiled, r.paper, options));
    out.initial.push_back(simulate(compiled, r.initial, options));
  }
  return out;
}

bool any_diverged(const std::vector<SimResult>& results) {
  return std::any_of(results.begin(), results.end(), [](const SimResult& s) { return s.metrics.diverged; });
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string operator_text(const SimOptions& o) {
  switch (o.fractional.method) {
    case FractionalMethod::gl: return "Grünwald–Letnikov with full memory";
    case FractionalMethod::gl_short:
      return "Grünwald–Letnikov with a memory of " + std::to_string(o.fractional.memory_length) + " samples";
    case FractionalMethod::gl_blocked:
      return "Grünwald–Letnikov exact over " + std::to_string(o.fractional.memory_length) +
             " samples, older history in blocks of " + std::to_string(o.fractional.block_length);
    case FractionalMethod::oustaloup:
      return "Oustaloup, N = " + std::to_string(o.fractional.oustaloup_order) + " over [" +
             g6(o.fractional.band_low_rad_s) + ", " + g6(o.fractional.band_high_rad_s) + "] rad/s";
  }
  return "";
}

// "without a torque limit" / "with a torque limit of 0.5 N·m per wheel".
std::string limit_text(const ResultFile& r) {
  const auto& limit = r.scenarios.front().robot.tau_max_N_m;
  for (const Scenario& s : r.scenarios) {
    if (s.robot.tau_max_N_m != limit) return "with per-scenario torque limits";
  }
  if (!limit) return "without a torque limit";
  return "with a torque limit of " + g6(*limit) + " N·m per wheel";
}

std::string stem_of(const std::string& path) { return fs::path(path).stem().string(); }

std::string link(const fs::path& target, const fs::path& report_dir) {
  const fs::path base = report_dir.empty() ? fs::path(".") : report_dir;
  return fs::absolute(target).lexically_normal().lexically_relative(fs::absolute(base).lexically_normal()).generic_string();
}

// Sentences about the parameters of the optimum that sit on an edge of the box.
std::string bound_sentence(const ResultFile& r) {
  const ParameterVector p = r.optimal.to_vector();
  // On an edge: within 1e-6 of the range; near one: within 1 % of it.
  std::vector<std::string> on_edge, near_edge, inside;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const double lo = r.bounds.lower[i], hi = r.bounds.upper[i];
    const double range = std::max(hi - lo, 1e-12);
    const std::string name(kParameterNames[i]);
    const double to_lower = p[i] - lo, to_upper = hi - p[i];
    const bool lower_side = to_lower <= to_upper;
    const std::string bound = lower_side ? "lower bound " + g6(lo) : "upper bound " + g6(hi);
    const double distance = lower_side ? to_lower : to_upper;
    if (distance <= 1e-6 * range) {
      on_edge.push_back(name + " = " + g6(p[i]) + " (" + bound + ")");
    } else if (distance <= 0.01 * range) {
      near_edge.push_back(name + " = " + g6(p[i]) + " (" + bound + ")");
    } else {
      inside.push_back(name + " = " + g6(p[i]));
    }
  }
  auto list = [](const std::vector<std::string>& items) {
    std::string s;
    for (std::size_t i = 0; i < items.size(); ++i) s += (i > 0 ? ", " : "") + items[i];
    return s;
  };
  std::string s;
  if (!on_edge.empty()) s += "On an edge of the box: " + list(on_edge) + ". ";
  if (!near_edge.empty()) s += "Within 1 % of an edge: " + list(near_edge) + ". ";
  if (!inside.empty()) s += (on_edge.empty() && near_edge.empty() ? "Every parameter inside the box: " : "Inside: ") + list(inside) + ".";
  return trim(s);
}

struct Section {
  const ReportInput* input;
  Resimulated sims;
  std::string stem;
};

std::size_t edge_count(const ResultFile& r) {
  const ParameterVector p = r.optimal.to_vector();
  std::size_t count = 0;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const double tolerance = 1e-6 * std::max(r.bounds.upper[i] - r.bounds.lower[i], 1e-12);
    if (p[i] - r.bounds.lower[i] <= tolerance || r.bounds.upper[i] - p[i] <= tolerance) ++count;
  }
  return count;
}

std::string table1(const Section& section) {
  const ResultFile& r = section.input->result;
  std::string out = "| Parameter | Kp | Ki | Kd | a | b | cost |\n|---|---|---|---|---|---|---|\n";
  auto row = [](const std::string& label, const Gains& g, const std::string& cost) {
    return "| " + label + " | " + g6(g.Kp) + " | " + g6(g.Ki) + " | " + g6(g.Kd) + " | " + g6(g.a) +
           " | " + g6(g.b) + " | " + cost + " |\n";
  };
  out += row("Initial value", r.initial,
             g6(r.initial_cost) + (any_diverged(section.sims.initial) ? " (diverges)" : ""));
  for (const ResultRun& run : r.runs) {
    const bool best = run.optimizer == r.optimal_optimizer && run.best_cost == r.optimal_cost;
    out += row("Optimal value (" + run.optimizer + ")", run.best_gains,
               best ? "**" + g6(run.best_cost) + "**" : g6(run.best_cost));
  }
  out += row("Paper's optimum", r.paper,
             g6(r.paper_cost) + (any_diverged(section.sims.paper) ? " (diverges)" : ""));
  return out;
}

std::string scenario_table(const Section& section, double settle) {
  const ResultFile& r = section.input->result;
  const std::string crit = upper(to_string(r.options.criterion));
  std::string out = "| scenario | " + crit + ", paper's gains | " + crit + ", tuned | largest e_x, e_y, e_θ after t = " +
                    g6(settle) + " s (m, m, rad), paper's gains | the same, tuned |\n|---|---|---|---|---|\n";
  double paper_total = 0.0, tuned_total = 0.0;
  for (std::size_t i = 0; i < r.scenarios.size(); ++i) {
    const SimResult& p = section.sims.paper[i];
    const SimResult& t = section.sims.tuned[i];
    paper_total += p.cost;
    tuned_total += t.cost;
    out += "| " + r.scenarios[i].id + " | " + g6(p.cost) + (p.metrics.diverged ? " (diverges)" : "") + " | " +
           g6(t.cost) + (t.metrics.diverged ? " (diverges)" : "") + " | " +
           errors_cell(steady_errors(p, settle), p) + " | " + errors_cell(steady_errors(t, settle), t) + " |\n";
  }
  out += "| **total** | " + g6(paper_total) + " | " + g6(tuned_total) + " | | |\n";
  return out;
}

// The paper's claim on the lemniscate (its Section 4, item 3): |e_x|, |e_y| < 0.01 m and
// |e_θ| < 0.02 rad.
constexpr double kClaimPosition_m = 0.01;
constexpr double kClaimHeading_rad = 0.02;

struct ClaimCheck {
  bool checked = false;
  bool position_met = false, heading_met = false;
  std::string text;
};

ClaimCheck lemniscate_claim(const Section& section, double settle, const std::string& which,
                            const SimResult& sim) {
  ClaimCheck c;
  const SteadyErrors e = steady_errors(sim, settle);
  if (!e.any || sim.metrics.diverged) return c;
  c.checked = true;
  c.position_met = e.max[0] < kClaimPosition_m && e.max[1] < kClaimPosition_m;
  c.heading_met = e.max[2] < kClaimHeading_rad;
  c.text = which + ": |e_x| ≤ " + fmt("%.4f", e.max[0]) + " m, |e_y| ≤ " + fmt("%.4f", e.max[1]) +
           " m, |e_θ| ≤ " + fmt("%.4f", e.max[2]) + " rad (position bound " +
           (c.position_met ? "met" : "not met") + ", heading bound " + (c.heading_met ? "met" : "not met") + ")";
  (void)section;
  return c;
}

std::string findings(const Section& section, double settle, bool& lemniscate_position_missed) {
  const ResultFile& r = section.input->result;
  std::string out;
  out += "- *Cost.* The best run (" + r.optimal_optimizer + ") reaches " + g6(r.optimal_cost) +
         "; the paper's gains cost " + g6(r.paper_cost) + " on the same problem, " +
         fmt("%.2f", r.paper_cost / r.optimal_cost) + " times as much" +
         (r.paper_cost < r.optimal_cost ? " (the paper's gains do better)" : "") + ".\n";
  out += "- *Where the optimum lies.* " + bound_sentence(r) + "\n";
  for (std::size_t i = 0; i < r.scenarios.size(); ++i) {
    if (r.scenarios[i].id != "lemniscate") continue;
    const ClaimCheck paper = lemniscate_claim(section, settle, "with the paper's gains", section.sims.paper[i]);
    const ClaimCheck tuned = lemniscate_claim(section, settle, "with the tuned gains", section.sims.tuned[i]);
    if (!paper.checked && !tuned.checked) continue;
    out += "- *The paper's lemniscate claim* (errors within ±" + g6(kClaimPosition_m) + " m and ±" +
           g6(kClaimHeading_rad) + " rad), after t = " + g6(settle) + " s: ";
    std::string parts;
    for (const ClaimCheck* c : {&paper, &tuned}) {
      if (!c->checked) continue;
      parts += (parts.empty() ? "" : "; ") + c->text;
      if (!c->position_met) lemniscate_position_missed = true;
    }
    out += parts + ".\n";
  }
  for (const Scenario& s : r.scenarios) {
    if (!s.disturbance.active) continue;
    const double force = (s.disturbance.amplitude_right_N_m + s.disturbance.amplitude_left_N_m) /
                         s.robot.wheel_radius_m;
    out += "- *Disturbance on " + s.id + ".* Wheel torques of amplitude " + g6(s.disturbance.amplitude_right_N_m) +
           " and " + g6(s.disturbance.amplitude_left_N_m) + " N·m at " + g6(s.disturbance.frequency_rad_s) +
           " rad/s on a " + g6(s.robot.mass_kg) + " kg robot with " + g6(100 * s.robot.wheel_radius_m) +
           " cm wheels are a forward force of ±" + fmt("%.2f", force) + " N, an acceleration of ±" +
           fmt("%.2f", force / s.robot.mass_kg) + " m/s².\n";
  }
  return out;
}

std::string figures(const Section& section, const ReportOptions& options) {
  const ResultFile& r = section.input->result;
  const fs::path dir = fs::path(options.figures_dir) / section.stem;
  const fs::path report_dir = fs::path(options.out_file).parent_path();
  auto image = [&](const std::string& name, const std::string& alt) {
    const fs::path file = dir / (name + ".png");
    if (!fs::is_regular_file(file)) {
      throw InputError("ReportOptions::figures_dir: " + file.string() +
                       ": not found (draw the figures first: fopid_tune plot " +
                       section.input->path + " --out " + dir.string() + ")");
    }
    return "![" + alt + "](" + link(file, report_dir) + ")";
  };
  std::string out = "| path of the robot | posture errors |\n|---|---|\n";
  for (const Scenario& s : r.scenarios) {
    out += "| " + image(s.id + "_path", s.id + ": path") + " | " + image(s.id + "_errors", s.id + ": errors") + " |\n";
  }
  out += "\nConvergence: best cost against evaluations, and the parameters of the best point of each run.\n\n";
  out += image("convergence_cost", "best cost against evaluations") + "\n\n";
  for (std::size_t i = 0; i < r.runs.size(); i += 2) {
    out += image("convergence_parameters_" + r.runs[i].optimizer, r.runs[i].optimizer + ": parameters");
    if (i + 1 < r.runs.size()) {
      out += ' ';
      out += image("convergence_parameters_" + r.runs[i + 1].optimizer, r.runs[i + 1].optimizer + ": parameters");
    }
    out += "\n";
  }
  return out;
}

std::string ids_text(const ResultFile& r) {
  std::string s;
  for (std::size_t i = 0; i < r.scenarios.size(); ++i) s += (i > 0 ? ", " : "") + r.scenarios[i].id;
  return s;
}

}  // namespace

std::string results_report(const std::vector<ReportInput>& inputs, const ReportOptions& options) {
  options.validate();
  if (inputs.empty()) throw InputError("report: no result file given");
  std::vector<Section> sections;
  for (const ReportInput& in : inputs) sections.push_back({&in, resimulate(in.result), stem_of(in.path)});

  std::string out = "# Results: the paper's Table 1 and figures, reproduced\n\n";
  out += "This file is generated; do not edit it. `scripts/reproduce-results.sh` regenerates it";
  if (!options.command.empty()) out += " (its last step is `" + options.command + "`)";
  out += " from ";
  for (std::size_t i = 0; i < inputs.size(); ++i) out += (i > 0 ? ", " : "") + std::string("`") + inputs[i].path + "`";
  out += ". Every number comes from those files: the Table-1 rows as recorded, the rest by "
         "re-simulating the scenarios and settings they record with the paper's gains (" +
         to_string(inputs.front().result.paper) + ") and with the tuned ones. The model, the "
         "cost and the paper's errata are described in the top-level README.\n\n";
  for (const Section& s : sections) {
    const ResultFile& r = s.input->result;
    out += "- [Table 1 " + limit_text(r) + "](#" + s.stem + ") — `" + s.input->path + "`\n";
  }
  out += "- [How this compares with the paper](#comparison)\n\n";

  bool lemniscate_position_missed = false;
  for (const Section& s : sections) {
    const ResultFile& r = s.input->result;
    out += "<a id=\"" + s.stem + "\"></a>\n\n## Table 1 " + limit_text(r) + "\n\n";
    out += "From `" + s.input->path + "`, made by `" + r.command + "`: " + std::to_string(r.scenarios.size()) +
           " scenarios (" + ids_text(r) + "), cost " + upper(to_string(r.options.criterion)) +
           " summed over x, y, θ and the scenarios, fractional operator " + operator_text(r.options) + ", budget " +
           std::to_string(r.budget) + " evaluations per optimiser, seed " + std::to_string(r.seed) + ".\n\n";
    out += table1(s) + "\n";
    out += "Per scenario: the cost (" + upper(to_string(r.options.criterion)) +
           " over x, y, θ) and the largest errors after the transient.\n\n";
    out += scenario_table(s, options.settle_time_s) + "\n";
    out += "Findings:\n\n" + findings(s, options.settle_time_s, lemniscate_position_missed) + "\n";
    out += "### Figures " + limit_text(r) + "\n\n";
    out += "Tuned gains (blue) beside the paper's gains (red) on the same axes; the reference in thin black.\n\n";
    out += figures(s, options) + "\n";
  }

  out += "<a id=\"comparison\"></a>\n\n## How this compares with the paper\n\n";
  out += "- *Different objectives.* The paper minimises `J_f = Σ|y_i − 1|`, which it does not define "
         "well enough to implement (MODEL.md errata E6); we minimise the tracking error itself (the "
         "criterion above, summed over x, y, θ and the scenarios). The two optima answer different "
         "questions, so the paper's gains need not be optimal on our cost, and the tables above say by "
         "how much they are not.\n";
  // Edges of the box reached without and with a torque limit.
  std::size_t unlimited_edges = 0, limited_edges = kParameterCount + 1;
  bool unlimited_seen = false, limited_seen = false, integral_order_zero = false;
  for (const Section& s : sections) {
    const ResultFile& r = s.input->result;
    const std::size_t edges = edge_count(r);
    if (!r.scenarios.front().robot.tau_max_N_m) {
      unlimited_seen = true;
      unlimited_edges = std::max(unlimited_edges, edges);
      integral_order_zero = integral_order_zero || r.optimal.a - r.bounds.lower[3] <= 1e-6 * (r.bounds.upper[3] - r.bounds.lower[3]);
    } else {
      limited_seen = true;
      limited_edges = std::min(limited_edges, edges);
    }
  }
  if (unlimited_seen && unlimited_edges > 0) {
    out += "- *Why unlimited torque pushes the optimum to the box.* Without a torque limit, pure "
           "tracking error rewards ever faster correction, so the optimum runs into the edges of the "
           "box (" + std::to_string(unlimited_edges) + " of the five parameters, see the findings)";
    if (integral_order_zero) out += "; an integral order a at 0 turns Ki I^a into a second proportional term";
    out += ".";
    if (limited_seen && limited_edges < unlimited_edges) {
      out += " A torque limit makes large gains only saturate the wheels, which moves the optimum "
             "inwards (" + std::to_string(limited_edges) + " parameters on an edge).";
    }
    out += "\n";
  }
  if (lemniscate_position_missed) {
    out += "- *The lemniscate's position error.* The computed torque can only accelerate the robot along "
           "its heading (the projection with Sᵀ removes the lateral direction), and the θ channel drives "
           "the heading to the path's tangent θ_d rather than towards the path, so a lateral offset on a "
           "curved path is corrected only slowly, through the curvature. The lemniscate's curvature keeps "
           "changing, so some lateral error remains whatever the gains: this is structural, not a tuning "
           "matter. The paper's figures may also use gains or a model (errata E1, E4) different from what "
           "it prints.\n";
  }
  out += "- *What the paper's figures show and ours too.* Its Figs. 7–16 (paths and posture errors of the "
         "circle, S-shape, lemniscate and line, with and without the disturbance) correspond to the "
         "`<scenario>_path` and `<scenario>_errors` figures above, its Figs. 6 and 8 (parameters and "
         "objective during the optimisation) to the convergence figures.\n";
  return out;
}

}  // namespace fopid
