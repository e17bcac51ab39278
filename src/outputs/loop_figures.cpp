#include "fopid/outputs/loop_figures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fopid/analysis/loop_margins.hpp"
#include "fopid/control/control_structure.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/stability_report.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/output_folder.hpp"
#include "outputs/gnuplot_runner.hpp"
#include "outputs/wording.hpp"
#include "support/json_reader.hpp"

namespace fopid {

namespace {

constexpr std::size_t kFrequencies = 600;
constexpr double kLowest_rad_s = 1e-2;
constexpr double kHighestContinuous_rad_s = 1e2;
constexpr double kNyquistClip = 10.0;

std::string terminal(const std::string& format) { return gnuplot_terminal(format, 900, 650); }

std::string quoted(const std::string& text) { return gnuplot_quoted(text); }

std::string csv(const std::vector<FrequencyPoint>& points) {
  std::string out = "omega,magnitude,phase_deg,real,imag\n";
  for (const FrequencyPoint& p : points) {
    out += format_number("%.10g", p.omega_rad_s) + "," + format_number("%.10g", p.magnitude) + "," +
           format_number("%.10g", p.phase_deg) + "," + format_number("%.10g", p.real) + "," +
           format_number("%.10g", p.imag) + "\n";
  }
  return out;
}

std::string bode(const std::string& domain, const LoopMargins& m, const std::string& title, const std::string& format) {
  const std::string data = "'data/loop_" + domain + ".csv'";
  std::string s = "reset\nset encoding utf8\nset datafile separator ','\n" + terminal(format);
  s += "set output 'bode_" + domain + "." + format + "'\nset multiplot layout 2,1 title " +
       quoted("Bode, " + domain + ": " + title) + "\nset logscale x\nset grid\nset key off\n";
  if (m.crossover_rad_s) s += "set arrow from " + format_number("%.10g", *m.crossover_rad_s) + ", graph 0 to " +
                              format_number("%.10g", *m.crossover_rad_s) + ", graph 1 nohead dt 2 lc rgb '#808080'\n";
  s += "set ylabel '|L| (dB)'\nplot " + data + " using 1:(20*log10($2)) skip 1 with lines lw 2 lc rgb '#0072B2', 0 with lines lc rgb '#000000'\n";
  std::string pm = m.phase_margin_deg ? "phase margin " + six_digits(*m.phase_margin_deg) + "°" : "no gain crossover";
  s += "set xlabel 'ω (rad/s)'\nset ylabel '∠L (°)'\nset title " + quoted(pm + ", Ms " + six_digits(m.max_sensitivity)) + "\n";
  s += "plot " + data + " using 1:3 skip 1 with lines lw 2 lc rgb '#D55E00', -180 with lines lc rgb '#000000'\n";
  s += "unset multiplot\nunset output\n";
  return s;
}

std::string nyquist(const std::string& domain, const LoopMargins& m, const std::string& title, const std::string& format) {
  const std::string data = "'data/loop_" + domain + ".csv'";
  const std::string clip = format_number("%g", kNyquistClip);
  std::string s = "reset\nset encoding utf8\nset datafile separator ','\n" + terminal(format);
  s += "set output 'nyquist_" + domain + "." + format + "'\nset title " +
       quoted("Nyquist, " + domain + ": " + title + " (Ms " + six_digits(m.max_sensitivity) + ", closed loop " +
              (m.nyquist.stable ? "stable" : "unstable") + ")") +
       "\nset size ratio -1\nset grid\nset xrange [-4:2]\nset yrange [-3:3]\nset xlabel 'Re L'\nset ylabel 'Im L'\n"
       "set parametric\nset trange [0:2*pi]\nset key bottom right\n";
  s += "plot " + data + " using ($2 <= " + clip + " ? $4 : NaN):($2 <= " + clip +
       " ? $5 : NaN) skip 1 with lines lw 2 lc rgb '#0072B2' title 'L(jω), ω > 0', " + data + " using ($2 <= " + clip +
       " ? $4 : NaN):($2 <= " + clip + " ? -$5 : NaN) skip 1 with lines lw 1 dt 2 lc rgb '#0072B2' title 'ω < 0', "
       "cos(t), sin(t) with lines lc rgb '#a0a0a0' title '|L| = 1', "
       "'+' using (-1):(0) every ::0::0 with points pt 2 ps 2 lc rgb '#D55E00' title '−1'\n";
  s += "unset output\n";
  return s;
}

// The largest |e_lat| of each second of the probe's run (of each sample when T0 > 1 s), exactly:
// "t_s,lateral_error_m", the time the block's first sample's.
std::string lateral_csv(const SimResult& run, double sample_time_s) {
  const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(1.0 / sample_time_s)));
  std::string out = "t_s,lateral_error_m\n";
  for (std::size_t k = 0; k < run.trace.size(); k += block) {
    double largest = 0.0;
    for (std::size_t j = k; j < std::min(run.trace.size(), k + block); ++j) {
      largest = std::max(largest, std::abs(lateral_error_m(run.trace[j])));
    }
    out += format_number("%.10g", run.trace[k].t) + "," + format_number("%.10g", largest) + "\n";
  }
  return out;
}

struct ProbeFigureData {
  std::string id;
  ProbeResult verdict;
  EnvelopeFit fit;
  bool any_error = false;  // some |e_lat| > 0: a log axis has something to draw
};

ProbeFigureData probe_figure_data(const AnalysisFigureSubject& subject, const Scenario& scenario, OutputFolder& folder) {
  const SimResult run = probe_run(scenario, subject.gains, subject.options, subject.probe);
  ProbeFigureData data{scenario.id, probe_result(scenario, run, subject.options, subject.probe), {}, false};
  std::vector<double> times, lateral;
  for (const TraceRow& row : run.trace) {
    times.push_back(row.t);
    lateral.push_back(lateral_error_m(row));
    data.any_error = data.any_error || lateral.back() != 0.0;
  }
  data.fit = fit_envelope_growth(times, lateral, subject.probe.horizon_s);
  folder.write("data/probe_" + scenario.id + ".csv", lateral_csv(run, scenario.sample_time_s));
  std::string windows = "mid_time_s,envelope_m\n";
  for (const EnvelopeWindow& w : data.fit.fitted) {
    windows += format_number("%.17g", w.mid_time_s) + "," + format_number("%.17g", w.envelope_m) + "\n";
  }
  folder.write("data/probe_" + scenario.id + "_windows.csv", windows);
  std::string line = "t_s,fitted_envelope_m\n";
  if (data.fit.log_envelope_at_zero && data.fit.growth_rate_per_s && data.fit.fitted.size() >= 2) {
    for (const EnvelopeWindow* w : {&data.fit.fitted.front(), &data.fit.fitted.back()}) {
      const double fitted = std::exp(*data.fit.log_envelope_at_zero + *data.fit.growth_rate_per_s * w->mid_time_s);
      line += format_number("%.17g", w->mid_time_s) + "," + format_number("%.17g", fitted) + "\n";
    }
  }
  folder.write("data/probe_" + scenario.id + "_fit.csv", line);
  return data;
}

// "stable: σ = -0.000468 /s (stable below 9.63e-05 /s)", "unstable: σ = 0.00181 /s, doubling
// every 384 s (m d v / I = 0.00181 /s)", "diverged at t = 812 s".
std::string probe_verdict(const ProbeResult& p) {
  if (p.diverged) {
    return "unstable: diverged" + (p.diverged_at_s ? " at t = " + six_digits(*p.diverged_at_s) + " s" : std::string());
  }
  if (!p.growth_rate_per_s) return "no growth rate: too few windows to fit";
  std::string s = std::string(p.stable ? "stable" : "unstable") + ": σ = " + format_number("%.3g", *p.growth_rate_per_s) +
                  " /s";
  if (p.doubling_time_s && !p.stable) s += ", doubling every " + format_number("%.3g", *p.doubling_time_s) + " s";
  s += " (stable below " + format_number("%.3g", p.tolerance_per_s) + " /s";
  if (p.predicted_growth_rate_per_s) s += "; m d v / I = " + format_number("%.3g", *p.predicted_growth_rate_per_s) + " /s";
  return s + ")";
}

std::string probe_figure(const AnalysisFigureSubject& subject, const ProbeFigureData& d, const std::string& format) {
  const std::string prefix = "'data/probe_" + d.id;
  const double horizon = subject.probe.horizon_s;
  std::string s = "reset\nset encoding utf8\nset datafile separator ','\n" + terminal(format);
  s += "set termoption noenhanced\nset output 'probe_" + d.id + "." + format + "'\n";
  s += "set title " +
       quoted(d.id + ": long-horizon probe, lateral error over " + six_digits(horizon) + " s\n" + subject.title + "\n" +
              probe_verdict(d.verdict)) +
       "\n";
  s += "set grid\nset xlabel 't (s)'\nset key bottom left opaque\nset xrange [0:" + format_number("%.17g", horizon) +
       "]\n";
  // The first quarter is the transient, which the fit leaves out.
  s += "set object 1 rect from 0, graph 0 to " + format_number("%.17g", 0.25 * horizon) +
       ", graph 1 behind fc rgb '#eeeeee' fs solid noborder\n";
  if (d.any_error) {
    s += "set logscale y\nset format y '%.0e'\nset ylabel '|e_lat| (m), log scale'\n";
  } else {
    s += "set ylabel '|e_lat| (m)'\n";
  }
  s += "plot " + prefix + ".csv' skip 1 using 1:(" + (d.any_error ? "$2 > 0 ? $2 : NaN" : "$2") +
       ") with lines lw 1 lc rgb '#0072B2' title 'largest |e_lat| of each second (shaded: the transient, not fitted)'";
  if (!d.fit.fitted.empty()) {
    s += ", \\\n     " + prefix + "_windows.csv' skip 1 using 1:2 with points pt 7 ps 1.2 lc rgb '#D55E00' title " +
         quoted(count_of(d.fit.fitted.size(), "window") + " fitted: each one's largest |e_lat|");
  }
  if (d.fit.fitted.size() >= 2 && d.fit.log_envelope_at_zero) {
    s += ", \\\n     " + prefix + "_fit.csv' skip 1 using 1:2 with lines lw 2 dt 2 lc rgb '#000000' title " +
         quoted("Theil–Sen fit: envelope ∝ exp(σ t), σ = " + format_number("%.3g", *d.fit.growth_rate_per_s) + " /s");
  }
  s += "\nunset output\n";
  return s;
}

}  // namespace

AnalysisFigureSubject analysis_figures_of(const Gains& gains, double sample_time_s, std::vector<Scenario> scenarios,
                                          const SimOptions& options, const ProbeSettings& probe) {
  const std::string law = options.controller.structure == ControlStructure::offset_point
                              ? "offset point l=" + six_digits(options.controller.lookahead_m) + " m"
                              : std::string("paper's law");
  return {gains, sample_time_s, to_string(gains) + ", " + law + ", T0 " + six_digits(sample_time_s) + " s",
          std::move(scenarios), options, probe};
}

AnalysisFigureSubject analysis_figures_of_file(const nlohmann::json& analysis, const std::string& source) {
  const ObjectReader top(analysis, source, "");
  if (top.string("schema") != kAnalysisSchema) {
    top.fail("schema", " = \"" + top.string("schema") + "\": not an analysis file (expected \"" + kAnalysisSchema + "\")");
  }
  const Gains gains = gains_from_json(top.field("gains"), source + ": gains");
  const double T0 = top.number("sample_time_s", NumberRule::positive());
  // The settings as `analyze` records them: the simulation's, with the scenarios as run.
  nlohmann::json settings = top.field("settings");
  const ObjectReader definitions = top.object("settings").object("scenario_definitions");
  settings.erase("scenario_definitions");
  settings.erase("scenario_selector");
  const SimOptions options = SimOptions::from_json(settings, source, "settings");
  ProbeSettings probe;
  probe.horizon_s = top.number("probe_horizon_s", NumberRule::positive());
  std::vector<Scenario> scenarios;
  for (const ObjectReader& p : top.object_array("probes")) {
    const std::string id = p.string("scenario");
    if (!definitions.has(id)) definitions.fail(id, ": missing (a probe's scenario)");
    scenarios.push_back(scenario_from_json(definitions.field(id), source + ": settings.scenario_definitions." + id));
    probe.validate(scenarios.back());
  }
  return analysis_figures_of(gains, T0, std::move(scenarios), options, probe);
}

std::vector<std::string> analysis_figure_names(const AnalysisFigureSubject& subject) {
  std::vector<std::string> names = {"bode_continuous", "bode_discrete", "nyquist_continuous", "nyquist_discrete"};
  for (const Scenario& s : subject.scenarios) names.push_back("probe_" + s.id);
  return names;
}

std::vector<std::string> plot_analysis_figures(const AnalysisFigureSubject& subject, const std::string& out_dir,
                                               const PlotOptions& options) {
  options.validate();
  require_gnuplot(options.gnuplot);
  const OpenLoop continuous(subject.gains, LoopDomain::continuous, subject.sample_time_s, subject.options.loop);
  const OpenLoop discrete(subject.gains, LoopDomain::discrete, subject.sample_time_s, subject.options.loop);
  const LoopMargins mc = loop_margins(continuous), md = loop_margins(discrete);
  const double nyquist_rad_s = std::numbers::pi / subject.sample_time_s;
  const auto rc = frequency_response(continuous, kLowest_rad_s, kHighestContinuous_rad_s, kFrequencies);
  const auto rd = frequency_response(discrete, kLowest_rad_s, nyquist_rad_s * (1 - 1e-9), kFrequencies);
  OutputFolder folder(out_dir, "loop_plot", options.what);
  folder.write("data/loop_continuous.csv", csv(rc));
  folder.write("data/loop_discrete.csv", csv(rd));
  std::vector<ProbeFigureData> probes;
  for (const Scenario& scenario : subject.scenarios) {
    probes.push_back(probe_figure_data(subject, scenario, folder));
    if (options.stop_flag != nullptr && options.stop_flag->load()) throw PlotInterrupted();
  }
  std::string script = "# The figures of fopid_tune analyze; redraw with: gnuplot loops.gp (in this folder)\n";
  std::vector<std::string> formats;
  if (options.png) formats.push_back("png");
  if (options.svg) formats.push_back("svg");
  std::vector<std::string> written;
  for (const std::string& format : formats) {
    script += bode("continuous", mc, subject.title, format) + bode("discrete", md, subject.title, format);
    script += nyquist("continuous", mc, subject.title, format) + nyquist("discrete", md, subject.title, format);
    for (const ProbeFigureData& p : probes) script += probe_figure(subject, p, format);
    for (const std::string& name : analysis_figure_names(subject)) written.push_back(name + "." + format);
  }
  folder.write("loops.gp", script);
  run_gnuplot_script(options, folder.staging(), "loops.gp", written);
  for (const std::string& file : written) folder.add(file);
  if (options.stop_flag != nullptr && options.stop_flag->load()) throw PlotInterrupted();
  folder.commit();
  return written;
}

bool is_analysis_json(const nlohmann::json& j) {
  return j.is_object() && j.value("schema", nlohmann::json()) == kAnalysisSchema;
}

}  // namespace fopid
