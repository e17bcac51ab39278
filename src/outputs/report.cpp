#include "fopid/outputs/report.hpp"

#include "fopid/outputs/stability_report.hpp"
#include "support/json_reader.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/result_status.hpp"
#include "fopid/outputs/table1.hpp"
#include "fopid/support/errors.hpp"
#include "outputs/paper_reference.hpp"
#include "outputs/pareto_report.hpp"
#include "outputs/robust_report.hpp"
#include "outputs/torque_limits.hpp"
#include "outputs/wording.hpp"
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

// The Markdown of a figure by its name and alt text (report_figure_link); empty: no figures.
using FigureLink = std::function<std::string(const std::string&, const std::string&)>;

std::string fmt(const char* pattern, double value) { return format_number(pattern, value); }

std::string g6(double v) { return six_digits(v); }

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
  std::vector<SimResult> tuned, paper;
};

Resimulated resimulate(const ResultFile& r) {
  Resimulated out;
  SimOptions options = r.options;
  options.record_trace = true;
  for (const Scenario& s : r.scenarios) {
    const CompiledScenario compiled(s);
    out.tuned.push_back(simulate(compiled, r.optimal, options));
    out.paper.push_back(simulate(compiled, r.paper, options));
  }
  return out;
}

std::string operator_text(const SimOptions& o) {
  switch (o.fractional.method) {
    case FractionalMethod::gl: return "Grünwald–Letnikov with full memory";
    case FractionalMethod::gl_fft: return "Grünwald–Letnikov with full memory (online FFT convolution)";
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

// Which control law the result tuned (docs/model.md §2 or §9).
std::string controller_text(const SimOptions& o) {
  std::string text = o.controller.structure == ControlStructure::offset_point
                         ? "the offset-point controller (look-ahead " + g6(o.controller.lookahead_m) + " m, docs/model.md §9)"
                         : "the paper's computed-torque controller";
  // What a real loop adds (docs/model.md §11), when the run has it.
  std::vector<std::string> loop;
  if (o.loop.filtered()) loop.push_back("a derivative filter of " + g6(o.loop.derivative_filter_s) + " s");
  if (o.loop.latency_samples > 0) loop.push_back("a latency of " + count_of(static_cast<std::size_t>(o.loop.latency_samples), "sample"));
  if (o.loop.torque_rate_limit_N_m_s) loop.push_back("a torque-rate limit of " + g6(*o.loop.torque_rate_limit_N_m_s) + " N·m/s");
  if (o.channel_weights != SimOptions{}.channel_weights) {
    loop.push_back("channel weights " + g6(o.channel_weights[0]) + ", " + g6(o.channel_weights[1]) + ", " +
                   g6(o.channel_weights[2]) + " on x, y, θ");
  }
  if (!loop.empty()) text += " with " + list_text(loop) + " (docs/model.md §11)";
  return text;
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

// The parameters of the optimum by where they sit in the box: on an edge (within 1e-6 of the
// range), near one (within 1 % of it), or inside; each as "Kp = 20 (upper bound 20)".
struct EdgeClasses {
  std::vector<std::string> on_edge, near_edge, inside;
};

EdgeClasses classify_edges(const ResultFile& r) {
  const ParameterVector p = r.optimal.to_vector();
  EdgeClasses out;
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const double lo = r.bounds.lower[i], hi = r.bounds.upper[i];
    const double range = std::max(hi - lo, 1e-12);
    const std::string name(kParameterNames[i]);
    const double to_lower = p[i] - lo, to_upper = hi - p[i];
    const bool lower_side = to_lower <= to_upper;
    const std::string bound = lower_side ? "lower bound " + g6(lo) : "upper bound " + g6(hi);
    const double distance = lower_side ? to_lower : to_upper;
    if (distance <= 1e-6 * range) {
      out.on_edge.push_back(name + " = " + g6(p[i]) + " (" + bound + ")");
    } else if (distance <= 0.01 * range) {
      out.near_edge.push_back(name + " = " + g6(p[i]) + " (" + bound + ")");
    } else {
      out.inside.push_back(name + " = " + g6(p[i]));
    }
  }
  return out;
}

std::string comma_list(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i > 0 ? ", " : "") + items[i];
  return s;
}

// Sentences about the parameters of the optimum that sit on or near an edge of the box.
std::string bound_sentence(const ResultFile& r) {
  const EdgeClasses e = classify_edges(r);
  std::string s;
  if (!e.on_edge.empty()) s += "On an edge of the box: " + comma_list(e.on_edge) + ". ";
  if (!e.near_edge.empty()) s += "Within 1 % of an edge: " + comma_list(e.near_edge) + ". ";
  if (!e.inside.empty()) {
    s += (e.on_edge.empty() && e.near_edge.empty() ? "Every parameter inside the box: " : "Inside: ") +
         comma_list(e.inside) + ".";
  }
  return trim(s);
}

// "3 parameters on an edge, 1 within 1 % of one", as the findings count them.
std::string edge_counts_text(const EdgeClasses& e) {
  std::string s = count_of(e.on_edge.size(), "parameter") + " on an edge";
  if (!e.near_edge.empty()) s += ", " + std::to_string(e.near_edge.size()) + " within 1 % of one";
  return s;
}

struct Section {
  const ReportInput* input;
  Resimulated sims;
  std::string stem;
};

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
         (result_interrupted(r) ? " before the job was interrupted" : "") +
         "; the paper's gains cost " + g6(r.paper_cost) + " on the same problem, " +
         fmt("%.2f", r.paper_cost / r.optimal_cost) + " times as much" +
         (r.paper_cost < r.optimal_cost ? " (the paper's gains do better)" : "") + ".\n";
  out += "- *Where the optimum lies.* " + bound_sentence(r) + "\n";
  for (std::size_t i = 0; i < r.scenarios.size(); ++i) {
    if (r.scenarios[i].id != "lemniscate" || !is_paper_scenario(r.scenarios[i])) continue;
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

// The Markdown of figure `name` of the section's figure folder (throws if it is not drawn yet);
// an empty function for a report without figures.
FigureLink image_of(const Section& section, const ReportOptions& options) {
  if (options.figures_dir.empty()) return {};
  ReportOptions where;  // what a link needs: the figures' folder and the report's
  where.figures_dir = options.figures_dir;
  where.out_file = options.out_file;
  const std::string path = section.input->path;
  return [where, path](const std::string& name, const std::string& alt) {
    return report_figure_link(where, path, name, alt);
  };
}

std::string figures(const Section& section, const ReportOptions& options) {
  const ResultFile& r = section.input->result;
  const auto image = image_of(section, options);
  std::string out = "| path of the robot | posture errors | wheel torques |\n|---|---|---|\n";
  for (const Scenario& s : r.scenarios) {
    out += "| " + image(s.id + "_path", s.id + ": path") + " | " + image(s.id + "_errors", s.id + ": errors") +
           " | " + image(s.id + "_torques", s.id + ": torques") + " |\n";
  }
  out += "\nConvergence: best cost and regret against evaluations, and the parameters of the best point of each run.\n\n";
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
  std::vector<std::string> ids;
  for (const Scenario& s : r.scenarios) ids.push_back(s.id);
  return comma_list(ids);
}

bool paper_scenarios_only(const ResultFile& r) {
  return std::all_of(r.scenarios.begin(), r.scenarios.end(), is_paper_scenario);
}

// Whether a result is the paper's Table 1 made again: the paper's scenarios (a torque limit
// aside), the paper's control law, one objective, the nominal robot. A robust, offset-point or
// multi-objective job answers another question, and its report does not call it a reproduction.
bool reproduces_the_paper(const ResultFile& r) {
  return paper_scenarios_only(r) && r.options.controller.structure == ControlStructure::paper && !r.robust &&
         !r.pareto;
}

// A section's heading: "Table 1" only for a reproduction (the table the paper's Table 1 is).
std::string heading(const ResultFile& r) {
  const bool offset_point = r.options.controller.structure == ControlStructure::offset_point;
  const std::string law = offset_point ? " of the offset-point controller" : "";
  // A robust result's robot is the uncertainty set's (its draws' limits), not the nominal one's.
  if (r.robust) {
    return "Robust tuning" + law + ": for the robot as it will be (an uncertainty set, " +
           r.robust->risk.to_string() + " over " + std::to_string(r.robust->samples) + " draws)";
  }
  if (r.pareto) return "The tracking–effort Pareto front" + law + " " + limit_text(r);
  if (reproduces_the_paper(r)) return "Table 1 " + limit_text(r);
  return (offset_point ? std::string("The offset-point controller: tuned gains ") : std::string("Tuned gains ")) +
         limit_text(r);
}

// "Figures without a torque limit"; for a robust result the nominal robot's, beside the draws'.
std::string figures_heading(const ResultFile& r) {
  if (!r.robust) return "Figures " + limit_text(r);
  return "Figures of the nominal robot, " + scenario_torque_limit(r.scenarios, "τmax").text +
         " (the robust tuning's draws: " + drawn_torque_limit(r.robust->uncertainty, r.scenarios, "τmax").text + ")";
}

// An HTML anchor from a file stem: lower-case letters, digits, '-', '_' and '.'.
std::string anchor_of(const std::string& stem) {
  std::string out;
  for (char c : stem) {
    const unsigned char u = static_cast<unsigned char>(c);
    out += std::isalnum(u) != 0 || c == '_' || c == '-' || c == '.' ? static_cast<char>(std::tolower(u)) : '-';
  }
  return out.empty() ? "result" : out;
}

// Every section has its own anchor and its own figures folder <figures>/<stem>: the same file
// twice, or two files of the same name in different folders, are refused.
void check_distinct(const std::vector<ReportInput>& inputs) {
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      std::error_code ec_i, ec_j;
      const fs::path a = fs::weakly_canonical(inputs[i].path, ec_i);
      const fs::path b = fs::weakly_canonical(inputs[j].path, ec_j);
      if (inputs[i].path == inputs[j].path || (!ec_i && !ec_j && a == b)) {
        throw InputError("report: " + inputs[i].path + " is given twice");
      }
      if (anchor_of(stem_of(inputs[i].path)) == anchor_of(stem_of(inputs[j].path))) {
        throw InputError("report: " + inputs[j].path + " and " + inputs[i].path +
                         " have the same name, so their figures would share one folder (" +
                         stem_of(inputs[i].path) +
                         "/ under ReportOptions::figures_dir): rename one");
      }
    }
  }
}

}  // namespace

std::string report_figure_link(const ReportOptions& options, const std::string& path, const std::string& name,
                               const std::string& alt) {
  const fs::path dir = fs::path(options.figures_dir) / stem_of(path);
  const fs::path file = dir / (name + ".png");
  if (!fs::is_regular_file(file)) {
    throw InputError("ReportOptions::figures_dir: " + file.string() + ": not found (draw the figures first: fopid_tune plot " +
                     path + " --out " + dir.string() + ")");
  }
  return "![" + alt + "](" + link(file, fs::path(options.out_file).parent_path()) + ")";
}

void add_report_file(const std::string& path, std::vector<ReportInput>& inputs, ReportOptions& options) {
  const nlohmann::json j = read_json_file(path);
  if (j.is_object() && j.value("schema", nlohmann::json()) == kAnalysisSchema) {
    options.analysis_files.push_back(path);
    options.analyses.push_back(j);
    return;
  }
  inputs.push_back({path, result_file_from_json(j, path)});
}

std::string results_report(const std::vector<ReportInput>& inputs, const ReportOptions& options) {
  options.validate();
  if (inputs.empty()) throw InputError("report: no result file given");
  check_distinct(inputs);
  std::vector<Section> sections;
  for (const ReportInput& in : inputs) sections.push_back({&in, resimulate(in.result), stem_of(in.path)});
  const auto reproduction = [](const ReportInput& in) { return reproduces_the_paper(in.result); };
  const bool all_reproduce = std::all_of(inputs.begin(), inputs.end(), reproduction);
  const bool any_reproduces = std::any_of(inputs.begin(), inputs.end(), reproduction);

  std::string out = all_reproduce    ? "# Results: the paper's Table 1 and figures, reproduced\n\n"
                    : any_reproduces ? "# Results: the paper's Table 1 and figures reproduced, and tunings beyond it\n\n"
                                     : "# Tuning results: gains, costs and figures\n\n";
  out += "This file is generated";
  if (!options.command.empty()) out += " by `" + options.command + "`";
  out += "; do not edit it. Every number comes from ";
  for (std::size_t i = 0; i < inputs.size(); ++i) out += (i > 0 ? ", " : "") + std::string("`") + inputs[i].path + "`";
  out += ": the Table-1 rows as recorded, the rest by re-simulating the scenarios and settings "
         "recorded there with the paper's gains (" +
         to_string(inputs.front().result.paper) + ") and with the tuned ones. The model, the "
         "cost and the paper's errata are described in fopid-tune's documentation.\n\n";
  if (options.figures_dir.empty()) {
    out += "Figures are not included (STEM below is a file's name without `.json`): "
           "draw them with `fopid_tune plot FILE --out DIR/STEM` and give `--figures DIR`.\n\n";
  }
  for (const Section& s : sections) {
    out += "- [" + heading(s.input->result) + "](#" + anchor_of(s.stem) + ") — `" + s.input->path + "`" +
           (result_interrupted(s.input->result) ? " (interrupted)" : "") + "\n";
  }
  out += "- [How this compares with the paper](#comparison)\n\n";

  bool lemniscate_position_missed = false;
  for (const Section& s : sections) {
    const ResultFile& r = s.input->result;
    out += "<a id=\"" + anchor_of(s.stem) + "\"></a>\n\n## " + heading(r) +
           (result_interrupted(r) ? " (interrupted)" : "") + "\n\n";
    out += "From `" + s.input->path + "`, made by `" + r.command + "`: " + count_of(r.scenarios.size(), "scenario") +
           " (" + ids_text(r) + "), cost " + upper(to_string(r.options.criterion)) +
           " summed over x, y, θ and the scenarios, " + controller_text(r.options) + ", fractional operator " +
           operator_text(r.options) + ", budget " +
           std::to_string(r.budget) + " evaluations per optimiser, seed " + std::to_string(r.seed) + ".\n\n";
    if (result_interrupted(r)) {
      out += "**" + interruption_text(r) + "** The rows of the runs it stopped are the best points found "
             "before the stop, not the results of the searches asked for.\n\n";
    }
    out += table1_markdown(r) + "\n";
    out += robust_report_section(r, image_of(s, options));
    out += pareto_report_section(r, image_of(s, options));
    out += "Per scenario: the cost (" + upper(to_string(r.options.criterion)) +
           " over x, y, θ) and the largest errors after the transient.\n\n";
    out += scenario_table(s, options.settle_time_s) + "\n";
    out += "Findings:\n\n" + findings(s, options.settle_time_s, lemniscate_position_missed) + "\n";
    if (options.figures_dir.empty()) continue;
    out += "### " + figures_heading(r) + "\n\n";
    out += std::string("Tuned gains (") + kGainsColourName + ") beside the paper's gains (" + kPaperColourName +
           ") on the same axes; the reference in thin black. Paths are drawn to scale, except those more than " +
           g6(kFreeAspectRatio) + " times longer one way than the other (such as a straight line), whose short side is "
           "stretched, as their titles say. The torques are those the wheels get, after the torque limit.\n\n";
    out += figures(s, options) + "\n";
  }

  out += "<a id=\"comparison\"></a>\n\n## How this compares with the paper\n\n";
  out += "- *Different objectives.* The paper minimises `J_f = Σ|y_i − 1|`, which it does not define "
         "well enough to implement (errata E6); we minimise the tracking error itself (the "
         "criterion above, summed over x, y, θ and the scenarios). The two optima answer different "
         "questions, so the paper's gains need not be optimal on our cost, and the tables above say by "
         "how much they are not.\n";
  // Edges of the box reached without and with a torque limit: the unlimited result with the
  // most parameters on an edge, the limited one with the fewest.
  const EdgeClasses* unlimited = nullptr;
  const EdgeClasses* limited = nullptr;
  std::vector<EdgeClasses> edges;
  edges.reserve(sections.size());
  bool integral_order_zero = false;
  for (const Section& s : sections) {
    const ResultFile& r = s.input->result;
    edges.push_back(classify_edges(r));
    const EdgeClasses& e = edges.back();
    if (!r.scenarios.front().robot.tau_max_N_m) {
      if (unlimited == nullptr || e.on_edge.size() > unlimited->on_edge.size()) unlimited = &e;
      integral_order_zero = integral_order_zero || r.optimal.a - r.bounds.lower[3] <= 1e-6 * (r.bounds.upper[3] - r.bounds.lower[3]);
    } else if (limited == nullptr || e.on_edge.size() < limited->on_edge.size()) {
      limited = &e;
    }
  }
  if (unlimited != nullptr && !unlimited->on_edge.empty()) {
    out += "- *Why unlimited torque pushes the optimum to the box.* Without a torque limit, pure "
           "tracking error rewards ever faster correction, so the optimum runs into the edges of the "
           "box (" + edge_counts_text(*unlimited) + ", of five; see the findings)";
    if (integral_order_zero) out += "; an integral order a at 0 turns Ki I^a into a second proportional term";
    out += ".";
    if (limited != nullptr && limited->on_edge.size() < unlimited->on_edge.size()) {
      out += " A torque limit makes large gains only saturate the wheels, which moves the optimum "
             "inwards (" + edge_counts_text(*limited) + ").";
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
  if (any_reproduces) {
    out += std::string("- *What the paper's figures show and ours too.* Its Figs. 7–16 (paths and posture errors of "
           "the circle, S-shape, lemniscate and line, with and without the disturbance) correspond to the "
           "`<scenario>_path` and `<scenario>_errors` figures above; its Fig. 6 (the optimiser's record: ") +
           kPaperParametersFigure + " the parameters, " + kPaperCostFigure +
           " the objective, which its text calls Fig. 8) to the convergence figures.\n";
  }
  if (!options.analyses.empty()) {
    out += "\n<a id=\"stability\"></a>\n\n## Stability: loop margins and long-horizon probes\n\n";
    out += stability_section(options.analysis_files, options.analyses);
  }
  return out;
}

}  // namespace fopid
