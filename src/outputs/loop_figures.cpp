#include "fopid/outputs/loop_figures.hpp"

#include <cmath>
#include <numbers>

#include "fopid/analysis/loop_margins.hpp"
#include "fopid/control/control_structure.hpp"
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

std::string terminal(const std::string& format) {
  if (format == "png") return "set terminal png enhanced size 900,650 font 'DejaVuSans,9' background '#ffffff'\n";
  return "set terminal svg enhanced size 900,650 font 'Sans,10' background '#ffffff'\n";
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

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

}  // namespace

std::vector<std::string> loop_figure_names() {
  return {"bode_continuous", "bode_discrete", "nyquist_continuous", "nyquist_discrete"};
}

std::vector<std::string> plot_loop_figures(const Gains& gains, double sample_time_s, const LoopElements& loop,
                                           const std::string& title, const std::string& out_dir,
                                           const PlotOptions& options) {
  options.validate();
  require_gnuplot(options.gnuplot);
  const OpenLoop continuous(gains, LoopDomain::continuous, sample_time_s, loop);
  const OpenLoop discrete(gains, LoopDomain::discrete, sample_time_s, loop);
  const LoopMargins mc = loop_margins(continuous), md = loop_margins(discrete);
  const double nyquist_rad_s = std::numbers::pi / sample_time_s;
  const auto rc = frequency_response(continuous, kLowest_rad_s, kHighestContinuous_rad_s, kFrequencies);
  const auto rd = frequency_response(discrete, kLowest_rad_s, nyquist_rad_s * (1 - 1e-9), kFrequencies);
  OutputFolder folder(out_dir, "loop_plot", options.what);
  folder.write("data/loop_continuous.csv", csv(rc));
  folder.write("data/loop_discrete.csv", csv(rd));
  std::string script = "# The loop figures of fopid_tune analyze; redraw with: gnuplot loops.gp (in this folder)\n";
  std::vector<std::string> formats;
  if (options.png) formats.push_back("png");
  if (options.svg) formats.push_back("svg");
  std::vector<std::string> written;
  for (const std::string& format : formats) {
    script += bode("continuous", mc, title, format) + bode("discrete", md, title, format);
    script += nyquist("continuous", mc, title, format) + nyquist("discrete", md, title, format);
    for (const std::string& name : loop_figure_names()) written.push_back(name + "." + format);
  }
  folder.write("loops.gp", script);
  run_gnuplot_script(options, folder.staging(), "loops.gp", written);
  for (const std::string& file : written) folder.add(file);
  if (options.stop_flag != nullptr && options.stop_flag->load()) throw PlotInterrupted();
  folder.commit();
  return written;
}

std::vector<std::string> plot_analysis_file(const nlohmann::json& analysis, const std::string& source,
                                            const std::string& out_dir, const PlotOptions& options) {
  const ObjectReader top(analysis, source, "");
  if (top.string("schema") != kAnalysisSchema) {
    top.fail("schema", " = \"" + top.string("schema") + "\": not an analysis file (expected \"" + kAnalysisSchema + "\")");
  }
  const Gains gains = gains_from_json(top.field("gains"), source + ": gains");
  const double T0 = top.number("sample_time_s", NumberRule::positive());
  const ControllerSettings controller = ControllerSettings::from_json(top.field("controller"), source + ": controller");
  // The loop elements as the settings record them (the rest of the settings documents the run).
  LoopElements loop;
  if (top.has("settings")) {
    nlohmann::json settings = top.field("settings");
    settings.erase("scenario_definitions");
    settings.erase("scenario_selector");
    loop = SimOptions::from_json(settings, source, "settings").loop;
  }
  const std::string law = controller.structure == ControlStructure::offset_point
                              ? "offset point l=" + six_digits(controller.lookahead_m) + " m"
                              : std::string("paper's law");
  return plot_loop_figures(gains, T0, loop, to_string(gains) + ", " + law + ", T0 " + six_digits(T0) + " s", out_dir,
                           options);
}

bool is_analysis_file(const std::string& path) {
  try {
    const nlohmann::json j = read_json_file(path);
    return j.is_object() && j.value("schema", nlohmann::json()) == kAnalysisSchema;
  } catch (const InputError&) {
    return false;
  }
}

std::vector<std::string> plot_analysis_path(const std::string& path, const std::string& out_dir,
                                            const PlotOptions& options) {
  return plot_analysis_file(read_json_file(path), path, out_dir, options);
}

}  // namespace fopid
