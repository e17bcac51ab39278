#include "fopid/outputs/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <unistd.h>

#include "fopid/outputs/result_status.hpp"
#include "fopid/outputs/robust_figures.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/output_folder.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "outputs/gnuplot_runner.hpp"
#include "outputs/line_styles.hpp"
#include "outputs/paper_reference.hpp"
#include "outputs/pareto_report.hpp"
#include "outputs/torque_limits.hpp"
#include "outputs/wording.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

namespace fs = std::filesystem;

void PlotOptions::validate() const {
  if (!png && !svg) {
    throw InputError("PlotOptions: PlotOptions::png and PlotOptions::svg are both false (no format)");
  }
}

void PlotOptions::set_formats(const std::string& list, const std::string& where) {
  bool want_png = false;
  bool want_svg = false;
  for (const std::string& item : split(list, ',')) {
    const std::string name = trim(item);
    if (name == "png") {
      want_png = true;
    } else if (name == "svg") {
      want_svg = true;
    } else {
      throw InputError(where + " = \"" + list + "\": unknown format \"" + name +
                       "\" (expected png, svg or png,svg)");
    }
  }
  png = want_png;
  svg = want_svg;
  validate();
}

namespace {

// Text for a gnuplot double-quoted string in enhanced mode, shown literally: the enhanced-text
// markup characters are escaped (the script's "\\_" reaches the text processor as "\_").
std::string literal(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}') {
      out += "\\\\";
      out += c;
    } else if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  return out;
}

// A number as gnuplot reads it back exactly, for ranges and positions.
std::string exact(double value) { return format_number("%.17g", value); }

std::string gains_label(const Gains& g) {
  return "Kp " + legend_number(g.Kp) + ", Ki " + legend_number(g.Ki) + ", Kd " + legend_number(g.Kd) +
         ", a " + legend_number(g.a) + ", b " + legend_number(g.b);
}

// The unit of a cost: the criterion summed over the channels (m and rad mixed, as the paper's
// posture error).
std::string cost_unit(Criterion c) {
  switch (c) {
    case Criterion::iae: return "m·s + rad·s";
    case Criterion::ise: return "m^2·s + rad^2·s";
    case Criterion::itae: return "m·s^2 + rad·s^2";
    case Criterion::itse: return "m^2·s^2 + rad^2·s^2";
  }
  return "";
}

// What a figure's runs simulated: the scenarios as recorded (for a robust result, its nominal
// robot), or a robust result's draws (its objective, its held-out draws).
enum class Simulated { nominal, draws };

// The torque limit those runs applied: a robust result's nominal figures also name the draws'
// limit, which the tuning met and the nominal runs do not apply.
std::string limit_label(const FigureSubject& subject, Simulated simulated) {
  const std::string symbol = "τ_{max}";
  const std::string own = scenario_torque_limit(subject.scenarios, symbol).text;
  if (!subject.result || !subject.result->robust) return own;
  const std::string drawn = drawn_torque_limit(subject.result->robust->uncertainty, subject.scenarios, symbol).text;
  if (simulated == Simulated::draws) return "drawn robots, " + drawn;
  return "nominal robot, " + own + " (the robust tuning's draws: " + drawn + ")";
}

// "IAE, GL full memory, τmax 0.5 N·m": the setting, for the figures' titles (markup).
std::string setting_label(const FigureSubject& subject, Simulated simulated) {
  const SimOptions& o = subject.options;
  std::string s = upper(to_string(o.criterion)) + ", ";
  switch (o.fractional.method) {
    case FractionalMethod::gl: s += "GL full memory"; break;
    case FractionalMethod::gl_fft: s += "GL full memory (FFT)"; break;
    case FractionalMethod::gl_short:
      s += "GL memory " + std::to_string(o.fractional.memory_length) + " samples";
      break;
    case FractionalMethod::gl_blocked:
      s += "GL " + std::to_string(o.fractional.memory_length) + " samples + blocks of " +
           std::to_string(o.fractional.block_length);
      break;
    case FractionalMethod::oustaloup:
      s += "Oustaloup N=" + std::to_string(o.fractional.oustaloup_order);
      break;
  }
  if (o.controller.structure == ControlStructure::offset_point) {
    s += ", offset point l=" + format_double(o.controller.lookahead_m) + " m";
  }
  // What a real loop adds (docs/model.md §11), when the run has it.
  if (o.loop.filtered()) s += ", derivative filter " + legend_number(o.loop.derivative_filter_s) + " s";
  if (o.loop.latency_samples > 0) s += ", latency " + count_of(static_cast<std::size_t>(o.loop.latency_samples), "sample");
  if (o.loop.torque_rate_limit_N_m_s) s += ", rate limit " + legend_number(*o.loop.torque_rate_limit_N_m_s) + " N·m/s";
  if (o.channel_weights != SimOptions{}.channel_weights) {
    s += ", weights " + legend_number(o.channel_weights[0]) + "/" + legend_number(o.channel_weights[1]) + "/" +
         legend_number(o.channel_weights[2]);
  }
  return s + ", " + limit_label(subject, simulated);
}

// The lines under a figure's title, in a smaller font: the setting, then `extra` (markup, not
// escaped), then for an interrupted result what was interrupted.
std::string subtitle(const FigureSubject& subject, const std::vector<std::string>& extra = {},
                     Simulated simulated = Simulated::nominal) {
  std::string s = "\\n{/*0.85 " + setting_label(subject, simulated) + "}";
  for (const std::string& line : extra) s += "\\n{/*0.85 " + line + "}";
  if (subject.result && result_interrupted(*subject.result)) {
    s += "\\n{/*0.85 " + literal(interruption_text(*subject.result)) + "}";
  }
  return s;
}

// A robust result's convergence figures show its objective, the risk over the draws.
Simulated convergence_runs(const FigureSubject& subject) {
  return subject.result && subject.result->robust ? Simulated::draws : Simulated::nominal;
}

bool all_paper_scenarios(const FigureSubject& subject) {
  return std::all_of(subject.scenarios.begin(), subject.scenarios.end(), is_paper_scenario);
}

struct ScenarioTraces {
  Scenario scenario;
  SimResult gains;
  std::optional<SimResult> paper;  // none when the gains drawn are the paper's
};

const char* kGainsColour = "#0072B2";   // blue
const char* kPaperColour = "#D55E00";   // vermilion, an orange
const char* kReferenceColour = "#000000";
const char* kParameterColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00"};

std::string terminal(const std::string& format, int width, int height) { return gnuplot_terminal(format, width, height); }

// The start of every figure: the axes reset, the terminal and the output NAME.FORMAT.
std::string figure_start(const std::string& name, const std::string& format, int width, int height) {
  return "reset\nset encoding utf8\nset datafile separator ','\nset grid lc rgb '#d0d0d0'\n"
         "set border lw 1\nset tics nomirror\n" +
         terminal(format, width, height) + "set output '" + name + "." + format + "'\n";
}

std::string data_file(const std::string& id, const char* which) { return "'data/" + id + "_" + which + ".csv'"; }

// The extent of everything a path figure draws: the reference and the robot's paths.
struct Extent {
  double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
  void add(double x, double y) {
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
  }
};

Extent path_extent(const ScenarioTraces& t) {
  Extent e;
  for (const SimResult* r : {&t.gains, t.paper ? &*t.paper : nullptr}) {
    if (r == nullptr) continue;
    for (const TraceRow& row : r->trace) {
      e.add(row.x, row.y);
      e.add(row.x_d, row.y_d);
    }
  }
  return e;
}

std::string path_figure(const FigureSubject& subject, const ScenarioTraces& t, const std::string& format) {
  const std::string& id = t.scenario.id;
  std::string s = figure_start(id + "_path", format, 760, 760);
  const auto figure = paper_figures_of(t.scenario);
  const std::string paper_ref = figure ? " (paper Fig. " + std::to_string(figure->path) + ")" : "";
  // Equal scales unless the path is far longer one way than the other: a 6 m by 0.1 m line on
  // equal scales is a strip a few pixels high.
  const Extent e = path_extent(t);
  const double dx = e.x_max - e.x_min, dy = e.y_max - e.y_min;
  const bool free_aspect = std::max(dx, dy) > kFreeAspectRatio * std::max(std::min(dx, dy), 1e-12);
  std::vector<std::string> scale_note;
  if (free_aspect) {
    scale_note.push_back(std::string("axes not to scale: ") + (dx > dy ? "y" : "x") + " stretched (the path spans " +
                         legend_number(dx) + " m by " + legend_number(dy) + " m)");
    s += "set size square\n";
  } else {
    s += "set size ratio -1\n";
  }
  s += "set title \"" + literal(id) + ": path of the robot" + paper_ref + subtitle(subject, scale_note) + "\"\n";
  // The key in a band of its own at the bottom of the canvas, under the x label.
  s += "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset bmargin at screen 0.17\n"
       "set key at screen 0.06, screen 0.115 left top Left reverse\n";
  s += "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  const std::string mine = data_file(id, "gains");
  const std::string crit = upper(to_string(subject.options.criterion));
  s += "plot " + mine + " skip 1 using 5:6 with lines lw 2 lc rgb '" + kGainsColour + "' title \"" +
       literal(subject.gains_name) + ": " + gains_label(subject.gains) + "; " + crit + " " +
       legend_number(t.gains.cost) + (t.gains.metrics.diverged ? ", diverged" : "") + "\", \\\n";
  if (t.paper) {
    s += "     " + data_file(id, "paper") + " skip 1 using 5:6 with lines lw 2 lc rgb '" + kPaperColour +
         "' title \"paper's gains: " + gains_label(paper_optimal_gains()) + "; " + crit + " " +
         legend_number(t.paper->cost) + (t.paper->metrics.diverged ? ", diverged" : "") + "\", \\\n";
  }
  s += "     " + mine + " skip 1 every ::0::0 using 5:6 with points pt 7 ps 1.4 lc rgb '#404040' "
       "title 'robot start', \\\n";
  s += "     " + mine + " skip 1 every ::0::0 using 2:3 with points pt 6 ps 1.4 lc rgb '#404040' "
       "title 'reference start', \\\n";
  // The reference last, thin and black, so that it stays visible on top of both paths.
  s += "     " + mine + " skip 1 using 2:3 with lines lw 1 lc rgb '" + kReferenceColour + "' title 'reference'\n";
  s += "set output\n";
  return s;
}

std::string errors_figure(const FigureSubject& subject, const ScenarioTraces& t, const std::string& format) {
  const std::string& id = t.scenario.id;
  std::string s = figure_start(id + "_errors", format, 800, 820);
  const auto figure = paper_figures_of(t.scenario);
  const std::string paper_ref = figure ? " (paper Fig. " + std::to_string(figure->errors) + ")" : "";
  s += "set multiplot layout 3,1 title \"" + literal(id) + ": posture errors" + paper_ref + subtitle(subject) + "\"\n";
  // The time axis over the whole horizon with a margin before t = 0, and 5 % of room above and
  // below the curves, so that no curve runs along the frame.
  const double horizon_s = t.scenario.horizon_s;
  // The key on a white ground: oscillating errors fill the panel up to its corner.
  s += "set key top right opaque\nset xrange [" + exact(-0.01 * horizon_s) + ":" + exact(horizon_s) + "]\n";
  s += "set offsets 0, 0, graph 0.05, graph 0.05\n";
  // Plain text: some SVG renderers garble sub- and superscripts in rotated labels.
  const char* labels[] = {"error in x (m)", "error in y (m)", "error in θ (rad)"};
  for (int c = 0; c < 3; ++c) {
    const std::string column = std::to_string(8 + c);
    s += std::string("set ylabel '") + labels[c] + "'\n";
    s += c == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n";
    if (c == 1) s += "unset key\n";
    s += "plot " + data_file(id, "gains") + " skip 1 using 1:" + column + " with lines lw 2 lc rgb '" +
         kGainsColour + "' title \"" + literal(subject.gains_name) + ": " + gains_label(subject.gains) + "\"";
    if (t.paper) {
      s += ", \\\n     " + data_file(id, "paper") + " skip 1 using 1:" + column + " with lines lw 2 lc rgb '" +
           kPaperColour + "' title \"paper's gains: " + gains_label(paper_optimal_gains()) + "\"";
    }
    s += "\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

std::string run_legend(const ResultRun& run, std::int64_t budget) {
  const std::string stop = run_stop_text(run, budget);
  return literal(run.optimizer) + ": best " + format_number("%.6g", run.best_cost) + (stop.empty() ? "" : ", " + stop);
}

// Where a regret of 0 (a run at the job's final best) is drawn on the regret panel's log axis: a
// tenth of the smallest positive regret of any run, or, without one, 1e-12 of the final best.
double regret_floor(const ResultFile& r) {
  double smallest = INFINITY;
  for (const ResultRun& run : r.runs) {
    for (const HistoryEntry& h : run.history) {
      const double regret = h.best_cost - r.optimal_cost;
      if (regret > 0) smallest = std::min(smallest, regret);
    }
  }
  if (std::isfinite(smallest)) return smallest / 10;
  return std::max(1e-12 * std::abs(r.optimal_cost), 1e-300);
}

// Two panels: the best cost against evaluations (the paper's Fig. 6c), then the regret, the best
// cost less the job's final best, on a log axis, where the end of each run stays visible.
std::string cost_figure(const FigureSubject& subject, const std::string& format) {
  const ResultFile& r = *subject.result;
  std::string s = figure_start("convergence_cost", format, 800, 860);
  const std::string paper_ref = all_paper_scenarios(subject) ? std::string(" (paper ") + kPaperCostFigure + ")" : "";
  s += "set multiplot layout 2,1 title \"Best cost against evaluations" + paper_ref +
       subtitle(subject,
                {count_of(r.scenarios.size(), "scenario") + ", budget " + std::to_string(r.budget) +
                 " evaluations per run, seed " + std::to_string(r.seed)},
                convergence_runs(subject)) +
       "\"\n";
  // Log scales, unless a cost is 0 (a scenario tracked without any error).
  bool positive = r.paper_cost > 0;
  for (const ResultRun& run : r.runs) {
    for (const HistoryEntry& h : run.history) positive = positive && h.best_cost > 0;
  }
  const std::string crit = upper(to_string(r.options.criterion));
  s += std::string("unset xlabel\nset ylabel \"best cost, ") + crit + " (" + cost_unit(r.options.criterion) + ")" +
       (positive ? ", log scale" : "") + "\"\n";
  s += positive ? "set logscale xy\n" : "set logscale x\n";
  s += "set format y '%g'\nset format x '%g'\nset key top right\n";
  // The whole budget on the x axis, so that an interrupted run ends visibly short of it; both
  // panels share fixed margins, so their x axes line up.
  s += "set xrange [1:" + std::to_string(std::max<std::int64_t>(r.budget, 2)) + "]\n";
  s += "set lmargin at screen 0.12\nset rmargin at screen 0.96\n";
  s += "set offsets 0, 0, graph 0.05, graph 0.05\n";
  s += "set arrow from graph 0, first " + exact(r.paper_cost) + " to graph 1, first " + exact(r.paper_cost) +
       " nohead dt 3 lw 1.5 lc rgb '#606060'\n";
  s += "set label \"paper's gains: " + legend_number(r.paper_cost) + "\" at graph 0.99, first " + exact(r.paper_cost) +
       " right offset 0,0.6 tc rgb '#606060'\n";
  const auto run_data = [](const ResultRun& run) { return "'data/convergence_" + run.optimizer + ".csv' skip 1"; };
  s += "plot ";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (i > 0) s += ", \\\n     ";
    s += run_data(r.runs[i]) + " using 1:2 with steps lw 2 " + line_style(i) + " title \"" +
         run_legend(r.runs[i], r.budget) + "\"";
  }
  const std::string best = exact(r.optimal_cost);
  const std::string floor = exact(regret_floor(r));
  s += "\nunset arrow\nunset label\nset logscale xy\nset key bottom left\n";
  s += "set title \"{/*0.85 regret: best cost − the job's final best " + legend_number(r.optimal_cost) +
       " (log scale; a regret of 0 is drawn on the dotted floor)}\"\n";
  s += "set xlabel 'evaluations (log scale)'\nset ylabel \"regret, " + crit + " (" + cost_unit(r.options.criterion) +
       "), log scale\"\n";
  s += "set arrow from graph 0, first " + floor + " to graph 1, first " + floor +
       " nohead dt 3 lw 1.5 lc rgb '#606060'\n";
  s += "plot ";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    if (i > 0) s += ", \\\n     ";
    s += run_data(r.runs[i]) + " using 1:($2 - " + best + " > " + floor + " ? $2 - " + best + " : " + floor +
         ") with steps lw 2 " + line_style(i) + " title \"" + literal(r.runs[i].optimizer) + "\"";
  }
  s += "\nunset multiplot\nset output\n";
  return s;
}

// The wheel torques the actuators apply (after the limit, before the disturbance) against t: one
// panel per wheel, both gains on the same axes, and the limit as dashed lines where there is one
// value of it (for a robust result also the draws' limit, which its nominal runs do not apply).
std::string torques_figure(const FigureSubject& subject, const ScenarioTraces& t, const std::string& format) {
  const std::string& id = t.scenario.id;
  std::string s = figure_start(id + "_torques", format, 800, 640);
  const auto peak = [](const SimResult& run) {
    double out = 0.0;
    for (const TraceRow& row : run.trace) out = std::max({out, std::abs(row.tau_R), std::abs(row.tau_L)});
    return legend_number(out);
  };
  std::string peaks = literal(subject.gains_name) + ": peak |τ| " + peak(t.gains) + " N·m";
  if (t.paper) peaks += "; paper's gains: peak |τ| " + peak(*t.paper) + " N·m";
  s += "set multiplot layout 2,1 title \"" + literal(id) + ": wheel torques applied (after the limit, before the " +
       "disturbance)" + subtitle(subject, {peaks}) + "\"\n";
  const double horizon_s = t.scenario.horizon_s;
  s += "set key top right opaque\nset xrange [" + exact(-0.01 * horizon_s) + ":" + exact(horizon_s) + "]\n";
  s += "set offsets 0, 0, graph 0.05, graph 0.05\n";
  std::vector<std::pair<double, std::string>> limits;  // drawn at ±value, with their legend
  const std::vector<Scenario> one = {t.scenario};
  if (const auto own = scenario_torque_limit(one, "τ_{max}").value_N_m) {
    limits.push_back({*own, "the limit ±" + legend_number(*own) + " N·m"});
  }
  if (subject.result && subject.result->robust) {
    if (const auto drawn = drawn_torque_limit(subject.result->robust->uncertainty, one, "τ_{max}").value_N_m) {
      limits.push_back({*drawn, "the draws' limit ±" + legend_number(*drawn) + " N·m (not applied here)"});
    }
  }
  const char* labels[] = {"torque, right wheel (N·m)", "torque, left wheel (N·m)"};
  for (int w = 0; w < 2; ++w) {
    const std::string column = std::to_string(13 + w);
    s += std::string("set ylabel '") + labels[w] + "'\n";
    s += w == 1 ? "set xlabel 't (s)'\nunset key\n" : "unset xlabel\n";
    s += "plot " + data_file(id, "gains") + " skip 1 using 1:" + column + " with lines lw 2 lc rgb '" + kGainsColour +
         "' title \"" + literal(subject.gains_name) + ": " + gains_label(subject.gains) + "\"";
    if (t.paper) {
      s += ", \\\n     " + data_file(id, "paper") + " skip 1 using 1:" + column + " with lines lw 2 lc rgb '" +
           kPaperColour + "' title \"paper's gains: " + gains_label(paper_optimal_gains()) + "\"";
    }
    for (std::size_t i = 0; i < limits.size(); ++i) {
      const std::string value = exact(limits[i].first);
      const std::string style = std::string(" with lines lw 1.5 dt ") + (i == 0 ? "2" : "3") + " lc rgb '#606060'";
      s += ", \\\n     " + value + style + " title \"" + limits[i].second + "\", \\\n     -" + value + style +
           " notitle";
    }
    s += "\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

std::string parameters_figure(const FigureSubject& subject, const ResultRun& run, const std::string& format) {
  const ResultFile& r = *subject.result;
  std::string s = figure_start("convergence_parameters_" + run.optimizer, format, 800, 720);
  const std::string paper_ref =
      all_paper_scenarios(subject) ? std::string(" (paper ") + kPaperParametersFigure + ")" : "";
  const std::string stop = run_stop_text(run, r.budget);
  s += "set multiplot layout 2,1 title \"Parameters of the best point against evaluations, " + literal(run.optimizer) +
       paper_ref +
       subtitle(subject, {"budget " + std::to_string(r.budget) + " evaluations" +
                          (stop.empty() ? "" : "; this run " + stop)},
                convergence_runs(subject)) +
       "\"\n";
  const std::int64_t budget = std::max<std::int64_t>(r.budget, 1);
  // Fixed margins in screen units, so that both panels share the same plot width, and each key
  // at the same place right of its panel, clear of the frame; the whole budget on the x axis,
  // with a margin before 0 so that no step runs along the frame.
  s += "set key at screen 0.82, graph 1 left top vertical Left reverse samplen 2\n"
       "set xrange [" + exact(-0.01 * static_cast<double>(budget)) + ":" + std::to_string(budget) + "]\n"
       "set lmargin at screen 0.10\nset rmargin at screen 0.80\n"
       "set autoscale yfix\nset offsets 0, 0, graph 0.05, graph 0.05\n";
  s += "set ylabel \"" + literal("gain: Kp (1/s²), Ki (1/s^(2+a)), Kd (1/s^(2−b))") + "\"\nunset xlabel\n";
  const std::string data = "'data/convergence_" + run.optimizer + ".csv'";
  s += "plot " + data + " skip 1 using 1:3 with steps lw 2 lc rgb '" + kParameterColours[0] +
       "' title 'Kp', \\\n     " + data + " skip 1 using 1:4 with steps lw 2 lc rgb '" +
       kParameterColours[1] + "' title 'Ki', \\\n     " + data +
       " skip 1 using 1:5 with steps lw 2 lc rgb '" + kParameterColours[2] + "' title 'Kd'\n";
  s += "set ylabel 'order (dimensionless)'\nset xlabel 'evaluations'\n";
  s += "plot " + data + " skip 1 using 1:6 with steps lw 2 lc rgb '" + kParameterColours[3] +
       "' title 'a (integral)', \\\n     " + data + " skip 1 using 1:7 with steps lw 2 lc rgb '" +
       kParameterColours[4] + "' title 'b (derivative)'\n";
  s += "unset multiplot\nset output\n";
  return s;
}

std::string convergence_csv(const ResultRun& run) {
  std::string out = "evaluation,best_cost,Kp,Ki,Kd,a,b\n";
  for (const HistoryEntry& h : run.history) {
    out += std::to_string(h.evaluation) + "," + exact(h.best_cost);
    for (double p : h.point) {
      out += ',';
      out += exact(p);
    }
    out += "\n";
  }
  return out;
}

bool is_executable(const std::string& path) { return ::access(path.c_str(), X_OK) == 0; }

// The program's path: itself if it names a path, else the first match on PATH; empty if none.
std::string find_program(const std::string& program) {
  if (program.find('/') != std::string::npos) return is_executable(program) ? program : "";
  const char* path = std::getenv("PATH");
  for (const std::string& dir : split(path != nullptr ? path : "", ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (is_executable(candidate) && !fs::is_directory(candidate)) return candidate;
  }
  return "";
}

bool stop_requested(const PlotOptions& options) {
  return options.stop_flag != nullptr && options.stop_flag->load();
}

// ---- the figures of a robust result (robust_figures.hpp) -----------------------------------------

std::string ecdf_figure(const FigureSubject& subject, const RobustFigureData& data, const std::string& format) {
  const ResultRobust& robust = *subject.result->robust;
  std::string s = figure_start("heldout_ecdf", format, 900, 620);
  s += "set title \"held-out cost distribution: " + std::to_string(robust.validation_draws) + " draws of the uncertainty set of " +
       literal(robust.uncertainty.file) + " (validation stream, draw seed " + std::to_string(robust.draw_seed) +
       "), never seen by the search" + subtitle(subject, {}, Simulated::draws) + "\"\n";
  s += "set xlabel 'cost of a draw: " + upper(to_string(subject.options.criterion)) +
       " summed over the scenarios (" + cost_unit(subject.options.criterion) + "), log scale'\n";
  s += "set ylabel 'fraction of draws costing at most x'\nset logscale x\nset yrange [0:1.02]\n"
       "set key bottom right opaque\n";
  s += "plot ";
  for (std::size_t i = 0; i < data.validation.size(); ++i) {
    const GainSetValidation& v = data.validation[i];
    s += (i == 0 ? "" : ", \\\n     ") + std::string("'data/heldout_ecdf_") + std::to_string(i) +
         ".csv' skip 1 using 1:2 with steps lw " + (i == data.robust_set ? "3" : "2") + " title \"" +
         literal(v.label) + ": mean " + legend_number(v.summary.mean) + ", CVaR90 " +
         legend_number(v.summary.cvar90) + "\"";
  }
  s += "\nset output\n";
  return s;
}

std::string worst_draw_title(const FigureSubject& subject, const RobustFigureData& data, const char* what) {
  return std::string("set title \"") + what + " on the worst held-out draw of the robust optimum (draw " +
         std::to_string(data.worst_draw) + ", " + literal(subject.scenarios[data.scenario].id) + ")" +
         subtitle(subject, {}, Simulated::draws) + "\"\n";
}

std::string worst_draw_legend(const RobustFigureData& data, std::size_t set, const SimResult& run) {
  const GainSetValidation& v = data.validation[set];
  return literal(v.label) + ": " + gains_label(v.gains) + "; cost " + legend_number(run.cost) +
         (run.metrics.diverged ? ", diverged" : "");
}

std::string worst_path_figure(const FigureSubject& subject, const RobustFigureData& data, const std::string& format) {
  std::string s = figure_start("worst_draw_path", format, 760, 760);
  s += worst_draw_title(subject, data, "path");
  s += "set size square\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset bmargin at screen 0.17\n"
       "set key at screen 0.06, screen 0.115 left top Left reverse\n"
       "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  s += "plot 'data/worst_draw_robust.csv' skip 1 using 5:6 with lines lw 2 lc rgb '" + std::string(kGainsColour) +
       "' title \"" + worst_draw_legend(data, data.robust_set, data.robust_run) + "\", \\\n";
  s += "     'data/worst_draw_nominal.csv' skip 1 using 5:6 with lines lw 2 lc rgb '" + std::string(kPaperColour) +
       "' title \"" + worst_draw_legend(data, data.nominal_set, data.nominal_run) + "\", \\\n";
  s += "     'data/worst_draw_robust.csv' skip 1 using 2:3 with lines lw 1 lc rgb '" + std::string(kReferenceColour) +
       "' title 'reference'\nset output\n";
  return s;
}

std::string worst_errors_figure(const FigureSubject& subject, const RobustFigureData& data, const std::string& format) {
  std::string s = figure_start("worst_draw_errors", format, 800, 820);
  std::string title = worst_draw_title(subject, data, "true posture errors");
  s += "set multiplot layout 3,1 title" + title.substr(std::string("set title").size());
  s += "set key top right opaque\n";
  const char* labels[] = {"error in x (m)", "error in y (m)", "error in θ (rad)"};
  for (int c = 0; c < 3; ++c) {
    const std::string column = std::to_string(8 + c);
    s += std::string("set ylabel '") + labels[c] + "'\n";
    s += c == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n";
    if (c == 1) s += "unset key\n";
    s += "plot 'data/worst_draw_robust.csv' skip 1 using 1:" + column + " with lines lw 2 lc rgb '" +
         std::string(kGainsColour) + "' title \"" + literal(data.validation[data.robust_set].label) + "\", \\\n" +
         "     'data/worst_draw_nominal.csv' skip 1 using 1:" + column + " with lines lw 2 lc rgb '" +
         std::string(kPaperColour) + "' title \"" + literal(data.validation[data.nominal_set].label) + "\"\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

// ---- the Pareto front of a multi-objective result --------------------------------------------

const char* kKneeColour = "#009E73";  // bluish green
const char* kReferenceColours[] = {"#D55E00", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};
const int kReferencePointTypes[] = {5, 9, 13, 11, 3};  // filled square, triangle, diamond, ...

// "criterion,effort,Kp,Ki,Kd,a,b" of each point, exactly.
std::string objective_points_csv(const std::vector<ResultObjectivePoint>& points, const ResultPareto& pareto) {
  std::string out = pareto.objectives[0] + "," + pareto.objectives[1] + ",Kp,Ki,Kd,a,b\n";
  for (const ResultObjectivePoint& p : points) {
    out += exact(p.objectives[0]);
    // One piece at a time: g++ 12 sees a -Wrestrict overlap in "," + std::string here.
    for (double v : {p.objectives[1], p.gains.Kp, p.gains.Ki, p.gains.Kd, p.gains.a, p.gains.b}) {
      out += ',';
      out += exact(v);
    }
    out += '\n';
  }
  return out;
}

std::string pareto_figure(const FigureSubject& subject, const std::string& format) {
  const ResultFile& r = *subject.result;
  const ResultPareto& pareto = *r.pareto;
  const std::string crit = upper(pareto.objectives[0]);
  std::string s = figure_start("pareto_front", format, 900, 680);
  s += "set title \"Tracking against control effort: the Pareto front (" + literal(front_search_text(r)) + ")" +
       subtitle(subject, {count_of(pareto.front.size(), "non-dominated gain set") + " of " +
                              std::to_string(pareto.evaluated) + " evaluated (" + std::to_string(pareto.diverged) +
                              " diverged, left out), seed " + std::to_string(r.seed)}) +
       "\"\n";
  // Log scales when every value drawn is positive: the front spans decades of effort.
  bool positive = true;
  for (const auto* points : {&pareto.front, &pareto.references}) {
    for (const ResultObjectivePoint& p : *points) positive = positive && p.objectives[0] > 0 && p.objectives[1] > 0;
  }
  const std::string log_note = positive ? ", log scale" : "";
  s += "set xlabel \"" + crit + " summed over the scenarios (" + cost_unit(r.options.criterion) + ")" + log_note + "\"\n";
  s += "set ylabel \"control effort E (N^2·m^2·s)" + log_note + "\"\n";
  if (positive) s += "set logscale xy\nset format x '%g'\nset format y '%g'\n";
  s += "set key top right opaque\nset offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  s += "plot 'data/pareto_front.csv' skip 1 using 1:2 with linespoints pt 7 ps 0.5 lw 1.5 lc rgb '" +
       std::string(kGainsColour) + "' title \"front: " + count_of(pareto.front.size(), "point") + "\"";
  if (pareto.knee) {
    const ResultObjectivePoint& k = pareto.front[*pareto.knee];
    const std::string at = std::to_string(*pareto.knee);
    s += ", \\\n     'data/pareto_front.csv' skip 1 every ::" + at + "::" + at +
         " using 1:2 with points pt 6 ps 3 lw 2 lc rgb '" + kKneeColour + "' title \"knee: " + gains_label(k.gains) +
         "; " + crit + " " + legend_number(k.objectives[0]) + ", E " + legend_number(k.objectives[1]) + "\"";
  }
  for (std::size_t i = 0; i < pareto.references.size(); ++i) {
    const ResultObjectivePoint& ref = pareto.references[i];
    const std::string at = std::to_string(i);
    s += ", \\\n     'data/pareto_references.csv' skip 1 every ::" + at + "::" + at + " using 1:2 with points pt " +
         std::to_string(kReferencePointTypes[i % std::size(kReferencePointTypes)]) + " ps 1.8 lc rgb '" +
         kReferenceColours[i % std::size(kReferenceColours)] + "' title \"" + literal(ref.label) + ": " +
         gains_label(ref.gains) + "; " + crit + " " + legend_number(ref.objectives[0]) + ", E " +
         legend_number(ref.objectives[1]) + (ref.diverged ? ", diverged" : "") + "\"";
  }
  s += "\nset output\n";
  return s;
}

// Refuses what gnuplot cannot draw, with what caused it.
void check_drawable(const FigureSubject& subject, const std::vector<ScenarioTraces>& traces) {
  for (const ScenarioTraces& t : traces) {
    if (t.gains.trace.empty()) {
      throw InputError(subject.source + ": scenario " + t.scenario.id +
                       " diverges at its first sample (its initial position error exceeds the error cap " +
                       format_double(subject.options.error_cap) + " m): there is no path or error to draw");
    }
  }
  if (!subject.result) return;
  for (const ResultRun& run : subject.result->runs) {
    if (run.history.empty()) {
      throw InputError(subject.source + ": run " + run.optimizer + " has no history: there is no convergence to draw");
    }
  }
}

}  // namespace

bool has_pareto_figure(const ResultFile& result) { return result.pareto.has_value() && !result.pareto->front.empty(); }

FigureSubject figures_of_result(const ResultFile& result) {
  FigureSubject subject;
  subject.source = result.source;
  subject.scenarios = result.scenarios;
  subject.options = result.options;
  subject.gains = result.optimal;
  subject.gains_name = "tuned (" + result.optimal_optimizer + ")";
  for (const ResultRun& run : result.runs) {
    if (run.optimizer == result.optimal_optimizer && run_interrupted(run)) {
      subject.gains_name = "best so far (" + result.optimal_optimizer + ", interrupted)";
    }
  }
  subject.result = result;
  return subject;
}

FigureSubject figures_of_gains(std::vector<Scenario> scenarios, const SimOptions& options, const Gains& gains,
                               std::string source) {
  FigureSubject subject;
  subject.source = std::move(source);
  subject.scenarios = std::move(scenarios);
  subject.options = options;
  subject.gains = gains;
  subject.gains_name = "gains";
  return subject;
}

FigureSubject figures_of_json(const nlohmann::json& j, const std::string& path) {
  if (j.is_object() && j.contains("schema") &&
      (j["schema"] == kSimulationSchema || j["schema"] == kSimulationSchemaV1)) {
    const SimulationRecord record = simulation_record_from_json(j, path);
    return figures_of_gains(record.scenarios, record.options, record.gains, path);
  }
  if (j.is_object() && !j.contains("schema")) {
    throw InputError(path + ": schema: missing (expected a result file of fopid_tune tune or a metrics file of "
                     "fopid_tune simulate)");
  }
  return figures_of_result(result_file_from_json(j, path));
}

void require_gnuplot(const std::string& program) {
  if (find_program(program).empty()) {
    throw InputError("PlotOptions::gnuplot = \"" + program +
                     "\": not found (the figures need gnuplot: install the Debian package "
                     "gnuplot-nox, or name the program by its path)");
  }
}

std::vector<std::string> figure_names(const FigureSubject& subject) {
  std::vector<std::string> names;
  for (const Scenario& s : subject.scenarios) {
    names.push_back(s.id + "_path");
    names.push_back(s.id + "_errors");
    names.push_back(s.id + "_torques");
  }
  if (subject.result) {
    names.push_back("convergence_cost");
    for (const ResultRun& run : subject.result->runs) names.push_back("convergence_parameters_" + run.optimizer);
    if (has_robust_figures(*subject.result)) {
      for (const std::string& name : robust_figure_names()) names.push_back(name);
    }
    if (has_pareto_figure(*subject.result)) names.push_back("pareto_front");
  }
  return names;
}

std::vector<std::string> figure_names(const ResultFile& result) { return figure_names(figures_of_result(result)); }

std::vector<std::string> plot_figures(const FigureSubject& subject, const std::string& out_dir,
                                      const PlotOptions& options) {
  options.validate();
  require_gnuplot(options.gnuplot);
  if (subject.scenarios.empty()) throw std::logic_error("plot_figures: no scenario");

  std::vector<ScenarioTraces> traces;
  SimOptions sim = subject.options;
  sim.record_trace = true;
  sim.stop = options.stop_flag;  // a long scenario's run stops too
  const bool with_paper = !(subject.gains == paper_optimal_gains());
  try {
    for (const Scenario& s : subject.scenarios) {
      const CompiledScenario compiled(s);
      ScenarioTraces t{s, simulate(compiled, subject.gains, sim), std::nullopt};
      if (with_paper) t.paper = simulate(compiled, paper_optimal_gains(), sim);
      traces.push_back(std::move(t));
      if (stop_requested(options)) throw PlotInterrupted();
    }
  } catch (const SimulationStopped&) {
    throw PlotInterrupted();
  }
  check_drawable(subject, traces);
  std::optional<RobustFigureData> robust;
  if (subject.result && has_robust_figures(*subject.result)) {
    robust = robust_figure_data(*subject.result, 0, options.stop_flag);
    if (!robust) throw PlotInterrupted();
  }
  if (stop_requested(options)) throw PlotInterrupted();

  OutputFolder folder(out_dir, "plot", options.what);
  if (robust) {
    for (std::size_t i = 0; i < robust->validation.size(); ++i) {
      folder.write("data/heldout_ecdf_" + std::to_string(i) + ".csv", ecdf_csv(robust->validation[i].costs));
    }
    folder.write("data/worst_draw_robust.csv", trace_csv(robust->robust_run.trace));
    folder.write("data/worst_draw_nominal.csv", trace_csv(robust->nominal_run.trace));
  }
  for (const ScenarioTraces& t : traces) {
    folder.write("data/" + t.scenario.id + "_gains.csv", trace_csv(t.gains.trace));
    if (t.paper) folder.write("data/" + t.scenario.id + "_paper.csv", trace_csv(t.paper->trace));
  }
  if (subject.result) {
    for (const ResultRun& run : subject.result->runs) {
      folder.write("data/convergence_" + run.optimizer + ".csv", convergence_csv(run));
    }
    if (has_pareto_figure(*subject.result)) {
      const ResultPareto& pareto = *subject.result->pareto;
      folder.write("data/pareto_front.csv", objective_points_csv(pareto.front, pareto));
      folder.write("data/pareto_references.csv", objective_points_csv(pareto.references, pareto));
    }
  }

  std::string script = "# Drawn by fopid_tune plot from " + subject.source +
                       "; redraw with: gnuplot plots.gp (in this folder)\n";
  std::vector<std::string> formats;
  if (options.png) formats.push_back("png");
  if (options.svg) formats.push_back("svg");
  for (const std::string& format : formats) {
    for (const ScenarioTraces& t : traces) {
      script += path_figure(subject, t, format);
      script += errors_figure(subject, t, format);
      script += torques_figure(subject, t, format);
    }
    if (subject.result) {
      script += cost_figure(subject, format);
      for (const ResultRun& run : subject.result->runs) script += parameters_figure(subject, run, format);
      if (has_pareto_figure(*subject.result)) script += pareto_figure(subject, format);
    }
    if (robust) {
      script += ecdf_figure(subject, *robust, format);
      script += worst_path_figure(subject, *robust, format);
      script += worst_errors_figure(subject, *robust, format);
    }
  }
  folder.write("plots.gp", script);

  std::vector<std::string> written;
  for (const std::string& format : formats) {
    for (const std::string& name : figure_names(subject)) written.push_back(name + "." + format);
  }
  run_gnuplot_script(options, folder.staging(), "plots.gp", written);
  for (const std::string& file : written) folder.add(file);
  if (stop_requested(options)) throw PlotInterrupted();
  folder.commit();
  return written;
}

std::vector<std::string> plot_result(const ResultFile& result, const std::string& out_dir,
                                     const PlotOptions& options) {
  return plot_figures(figures_of_result(result), out_dir, options);
}

}  // namespace fopid
