#include "fopid/outputs/plant_figures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fopid/analysis/open_loop.hpp"
#include "fopid/analysis/plant_loop.hpp"
#include "fopid/outputs/siso_report.hpp"
#include "fopid/support/output_folder.hpp"
#include "outputs/gnuplot_runner.hpp"
#include "outputs/wording.hpp"

namespace fopid {

namespace {

constexpr std::size_t kFrequencies = 800;
constexpr double kDecadesBelowCrossover = 3.0;
constexpr double kDecadesAboveCrossover = 2.0;
constexpr double kNyquistClip = 10.0;
// With dead time the phase falls without end; below this the phase panel is cut (the gain
// crossover and the phase margin lie far above it in any loop with a margin).
constexpr double kLowestPhaseDeg = -720.0;
constexpr const char* kOutputColour = "#0072B2";
constexpr const char* kInputColour = "#D55E00";
constexpr const char* kReferenceColour = "#000000";
constexpr const char* kLoadColour = "#009E73";
constexpr const char* kMarkColour = "#808080";

std::string number(double value) { return format_number("%.10g", value); }

std::string csv(const std::vector<FrequencyPoint>& points) {
  std::string out = "omega,magnitude,phase_deg,real,imag\n";
  for (const FrequencyPoint& p : points) {
    out += number(p.omega_rad_s) + "," + number(p.magnitude) + "," + number(p.phase_deg) + "," + number(p.real) +
           "," + number(p.imag) + "\n";
  }
  return out;
}

std::string figure_start(const std::string& name, const std::string& format, int width, int height) {
  return "reset\nset encoding utf8\nset datafile separator ','\n" + gnuplot_terminal(format, width, height) +
         "set termoption noenhanced\nset output '" + name + "." + format + "'\nset grid lc rgb '#d0d0d0'\n";
}

std::string title_of(const PlantRecord& loop) {
  return "Plant " + siso_plant_label(loop.scenarios.front().plant) + "\n" +
         std::string(to_string(loop.controller.spec.form)) + " " + siso_gains_text(loop.controller) +
         (loop.controller.spec.derivative_filter_s ? ", Tf " + six_digits(*loop.controller.spec.derivative_filter_s) + " s"
                                                   : std::string());
}

std::string response_figure(const PlantRecord& loop, const SisoRun& run, const std::string& format) {
  const SisoMetrics& m = run.result.metrics;
  const std::string data = "'data/" + run.id + ".csv'";
  std::string summary = upper(to_string(loop.options.criterion)) + " " + six_digits(run.result.cost);
  if (m.overshoot_percent) summary += ", overshoot " + format_number("%.3g", *m.overshoot_percent) + " %";
  summary += m.settling_time_s ? ", settling (2 %) " + format_number("%.4g", *m.settling_time_s) + " s"
                               : std::string(", not settled within 2 %");
  if (m.diverged) summary += ", diverged";
  const bool load = run.scenario.task == SisoTask::load;
  std::string s = figure_start(run.id + "_response", format, 900, 700);
  s += "set multiplot layout 2,1 title " +
       gnuplot_quoted((load ? "Load step at the plant input: " : "Set-point step: ") + title_of(loop) + "\n" + summary) +
       "\nset key top right opaque\nset offsets 0, 0, graph 0.05, graph 0.05\nset xrange [0:" + number(run.scenario.timing.horizon_s()) + "]\n";
  s += "set ylabel 'output'\nplot " + data + " skip 1 using 1:3 with lines lw 2 lc rgb '" + kOutputColour +
       "' title 'y', " + data + " skip 1 using 1:2 with lines lw 1 dt 2 lc rgb '" + kReferenceColour + "' title 'r'";
  if (load) s += ", " + data + " skip 1 using 1:6 with lines lw 1 dt 3 lc rgb '" + kLoadColour + "' title 'load d'";
  s += "\nset xlabel 't (s)'\nset ylabel 'plant input'\nplot " + data + " skip 1 using 1:5 with lines lw 2 lc rgb '" +
       kInputColour + "' title 'u (after the limits)'";
  const ActuatorLimits& limits = run.scenario.plant.limits;
  for (const std::optional<double>& limit : {limits.min, limits.max}) {
    if (limit) s += ", " + number(*limit) + " with lines lw 1 dt 2 lc rgb '" + kMarkColour + "' notitle";
  }
  return s + "\nunset multiplot\nunset output\n";
}

std::string bode_figure(const PlantRecord& loop, const PlantLoopAnalysis& analysis, const std::string& format) {
  const LoopMargins& m = analysis.continuous;
  std::string s = figure_start("bode", format, 900, 700);
  std::string head = "Ms " + six_digits(m.max_sensitivity) + ", Mt " + six_digits(m.max_complementary_sensitivity) +
                     ", closed loop " +
                     (!analysis.stability_decided ? std::string("undecided") : m.nyquist.stable ? "stable" : "unstable");
  s += "set multiplot layout 2,1 title " + gnuplot_quoted("Bode: " + title_of(loop) + "\n" + head) +
       "\nset logscale x\nset format x '%g'\nset key bottom left opaque\n";
  const std::string continuous = "'data/loop_continuous.csv'", discrete = "'data/loop_discrete.csv'";
  if (m.crossover_rad_s) {
    s += "set arrow 1 from " + number(*m.crossover_rad_s) + ", graph 0 to " + number(*m.crossover_rad_s) +
         ", graph 1 nohead dt 2 lc rgb '" + kMarkColour + "'\n";
  }
  if (m.gain_margin_upper_db && m.upper_phase_crossover_rad_s) {
    const std::string w = number(*m.upper_phase_crossover_rad_s);
    s += "set arrow 2 from " + w + ", " + number(-*m.gain_margin_upper_db) + " to " + w + ", 0 lw 2 lc rgb '" +
         kInputColour + "'\nset label 2 " + gnuplot_quoted(" GM " + format_number("%.3g", *m.gain_margin_upper_db) + " dB") +
         " at " + w + ", " + number(-0.5 * *m.gain_margin_upper_db) + " left tc rgb '" + kInputColour + "'\n";
  }
  s += "set ylabel '|L| (dB)'\nplot " + continuous + " skip 1 using 1:(20*log10($2)) with lines lw 2 lc rgb '" +
       kOutputColour + "' title 'L(jω), exact', " + discrete + " skip 1 using 1:(20*log10($2)) with lines lw 1 dt 2 lc rgb '" +
       kInputColour + "' title " + gnuplot_quoted("discrete, h = " + six_digits(analysis.sample_time_s) + " s") +
       ", 0 with lines lc rgb '" + kReferenceColour + "' notitle\n";
  s += "unset arrow 2\nunset label 2\n";
  std::string margin = "no gain crossover";
  if (m.crossover_rad_s && m.phase_margin_deg) {
    const std::string w = number(*m.crossover_rad_s);
    s += "set arrow 3 from " + w + ", -180 to " + w + ", " + number(-180.0 + *m.phase_margin_deg) + " lw 2 lc rgb '" +
         kOutputColour + "'\nset label 3 " + gnuplot_quoted(" PM " + format_number("%.3g", *m.phase_margin_deg) + "°") +
         " at " + w + ", " + number(-180.0 + 0.5 * *m.phase_margin_deg) + " left tc rgb '" + kOutputColour + "'\n";
    margin = "crossover " + six_digits(*m.crossover_rad_s) + " rad/s, phase margin " + six_digits(*m.phase_margin_deg) + "°";
  }
  if (m.gain_margin_upper_db) margin += ", gain margin " + six_digits(*m.gain_margin_upper_db) + " dB";
  s += "set title " + gnuplot_quoted(margin) + "\nset xlabel 'ω (rad/s)'\nset ylabel '∠L (°)'\nset yrange [" +
       number(kLowestPhaseDeg) + ":*]\nset key off\n";
  s += "plot " + continuous + " skip 1 using 1:3 with lines lw 2 lc rgb '" + kOutputColour + "', " + discrete +
       " skip 1 using 1:3 with lines lw 1 dt 2 lc rgb '" + kInputColour + "', -180 with lines lc rgb '" +
       kReferenceColour + "'\n";
  return s + "unset multiplot\nunset output\n";
}

std::string nyquist_figure(const PlantRecord& loop, const PlantLoopAnalysis& analysis, const std::string& format) {
  const LoopMargins& m = analysis.continuous;
  const std::string clip = format_number("%g", kNyquistClip);
  const auto clipped = [&](const std::string& file, const std::string& imag) {
    return file + " skip 1 using ($2 <= " + clip + " ? $4 : NaN):($2 <= " + clip + " ? " + imag + " : NaN)";
  };
  const std::string continuous = "'data/loop_continuous.csv'", discrete = "'data/loop_discrete.csv'";
  std::string s = figure_start("nyquist", format, 800, 700);
  s += "set title " +
       gnuplot_quoted("Nyquist: " + title_of(loop) + "\nMs " + six_digits(m.max_sensitivity) + " (nearest approach " +
                      six_digits(1.0 / m.max_sensitivity) + " to −1), closed loop " +
                      (!analysis.stability_decided ? std::string("undecided") : m.nyquist.stable ? "stable" : "unstable")) +
       "\nset size ratio -1\nset xrange [-4:2]\nset yrange [-3:3]\nset xlabel 'Re L'\nset ylabel 'Im L'\n"
       "set parametric\nset trange [0:2*pi]\nset key bottom right opaque\n";
  const std::string radius = std::isfinite(m.max_sensitivity) && m.max_sensitivity > 0 ? number(1.0 / m.max_sensitivity)
                                                                                       : std::string("0");
  s += "plot " + clipped(continuous, "$5") + " with lines lw 2 lc rgb '" + kOutputColour + "' title 'L(jω), ω > 0', " +
       clipped(continuous, "-$5") + " with lines lw 1 dt 2 lc rgb '" + kOutputColour + "' title 'ω < 0', " +
       clipped(discrete, "$5") + " with lines lw 1 dt 3 lc rgb '" + kInputColour + "' title " +
       gnuplot_quoted("discrete, h = " + six_digits(analysis.sample_time_s) + " s") +
       ", cos(t), sin(t) with lines lc rgb '#a0a0a0' title '|L| = 1', -1 + " + radius + "*cos(t), " + radius +
       "*sin(t) with lines lc rgb '" + kLoadColour + "' title '|1 + L| = 1/Ms', "
       "'+' using (-1):(0) every ::0::0 with points pt 2 ps 2 lc rgb '" + kReferenceColour + "' title '−1'\n";
  return s + "unset output\n";
}

// The figures' band: decades around the crossover, within the analysis's band.
std::pair<double, double> figure_band(const PlantRecord& loop, const PlantLoopAnalysis& analysis) {
  const double centre = analysis.continuous.crossover_rad_s
                            ? *analysis.continuous.crossover_rad_s
                            : 1.0 / plant_time_scale_s(loop.scenarios.front().plant.transfer);
  const double low = std::pow(10.0, std::floor(std::log10(centre) - kDecadesBelowCrossover));
  const double high = std::pow(10.0, std::ceil(std::log10(centre) + kDecadesAboveCrossover));
  return {std::max(low, 1e-6), std::min(high, analysis.band_high_rad_s)};
}

}  // namespace

std::vector<std::string> plant_figure_names(const PlantRecord& loop) {
  std::vector<std::string> names;
  for (const SisoScenario& s : loop.scenarios) names.push_back(std::string(to_string(s.task)) + "_response");
  names.push_back("bode");
  names.push_back("nyquist");
  return names;
}

std::vector<std::string> plot_plant_figures(const PlantRecord& loop, const std::string& out_dir, const PlotOptions& options) {
  options.validate();
  require_gnuplot(options.gnuplot);
  const auto stopped = [&] { return options.stop_flag != nullptr && options.stop_flag->load(); };
  const TransferFunction& plant = loop.scenarios.front().plant.transfer;
  const double h = loop.scenarios.front().timing.sample_time_s;
  const PlantLoopAnalysis analysis = analyze_plant_loop(loop.controller, plant, h);
  const auto [low, high] = figure_band(loop, analysis);
  LoopAnalysisSettings continuous_settings;
  continuous_settings.band_low_rad_s = 1e-6;
  continuous_settings.band_high_rad_s = analysis.band_high_rad_s;
  const OpenLoop continuous(loop.controller, plant, LoopDomain::continuous, h);
  const OpenLoop discrete(loop.controller, plant, LoopDomain::discrete, h);
  LoopAnalysisSettings discrete_settings;
  discrete_settings.band_low_rad_s = 1e-6;
  const double nyquist_rad_s = std::numbers::pi / h * (1 - 1e-9);
  const auto rc = frequency_response(continuous, low, high, kFrequencies, continuous_settings);
  const auto rd = frequency_response(discrete, low, std::min(high, nyquist_rad_s), kFrequencies, discrete_settings);
  std::vector<SisoRun> runs;
  SisoOptions run_options = loop.options;
  run_options.record_trace = true;
  for (const SisoScenario& scenario : loop.scenarios) {
    runs.push_back({std::string(to_string(scenario.task)), scenario,
                    simulate_siso(CompiledSisoScenario(scenario), loop.controller.gains, run_options)});
    if (stopped()) throw PlotInterrupted();
  }
  OutputFolder folder(out_dir, "plot", options.what);
  for (const SisoRun& run : runs) folder.write("data/" + run.id + ".csv", siso_trace_csv(run.result.trace));
  folder.write("data/loop_continuous.csv", csv(rc));
  folder.write("data/loop_discrete.csv", csv(rd));
  std::string script = "# The figures of fopid_tune plot on a plant's loop; redraw with: gnuplot plots.gp (in this folder)\n";
  std::vector<std::string> formats;
  if (options.png) formats.push_back("png");
  if (options.svg) formats.push_back("svg");
  std::vector<std::string> written;
  for (const std::string& format : formats) {
    for (const SisoRun& run : runs) script += response_figure(loop, run, format);
    script += bode_figure(loop, analysis, format) + nyquist_figure(loop, analysis, format);
    for (const std::string& name : plant_figure_names(loop)) written.push_back(name + "." + format);
  }
  folder.write("plots.gp", script);
  run_gnuplot_script(options, folder.staging(), "plots.gp", written);
  for (const std::string& file : written) folder.add(file);
  if (stopped()) throw PlotInterrupted();
  folder.commit();
  return written;
}

}  // namespace fopid
