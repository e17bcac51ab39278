#include "fopid/outputs/study_figures.hpp"

#include <algorithm>
#include <limits>

#include "fopid/support/output_folder.hpp"
#include "outputs/csv_field.hpp"
#include "outputs/gnuplot_runner.hpp"
#include "outputs/line_styles.hpp"
#include "outputs/wording.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

std::string terminal(const std::string& format, int width, int height) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  // pngcairo, not libgd's png: it draws the dash patterns that tell up to 16 optimisers apart
  // (line_styles.hpp) and the transparent fills of the regret bands.
  if (format == "png") {
    return "set terminal pngcairo noenhanced size " + size + " font 'DejaVuSans,9' background '#ffffff'\n";
  }
  return "set terminal svg noenhanced size " + size + " font 'Sans,10' background '#ffffff'\n";
}

std::string header(const std::string& name, const std::string& format, int width, int height) {
  return "reset\nset encoding utf8\nset datafile separator ','\nset grid lc rgb '#d0d0d0'\n"
         "set border lw 1\nset tics nomirror\n" +
         terminal(format, width, height) + "set output '" + name + "." + format + "'\n";
}

// "best known 12.3247 (the study's best final cost), budget 4000, 15 runs per optimiser".
std::string setting(const StudyStatistics& s) {
  int fewest = std::numeric_limits<int>::max();
  int most = 0;
  for (const OptimizerStatistics& o : s.optimizers) {
    fewest = std::min(fewest, o.runs);
    most = std::max(most, o.runs);
  }
  const std::string runs =
      fewest == most ? std::to_string(most) : std::to_string(fewest) + "-" + std::to_string(most);
  return "best known " + six_digits(s.best_known) +
         (s.best_known_given ? " (given)" : " (the study's best final cost)") + ", budget " +
         std::to_string(s.budget) + ", " + runs + " runs per optimiser";
}

std::string ecdf_figure(const StudyStatistics& s, const std::string& format) {
  std::string g = header("study_ecdf", format, 800, 560);
  g += "set title " +
       gnuplot_quoted("Runtime ECDF: share of (runs x " + std::to_string(s.ecdf_precisions.size()) +
              " targets) reached, targets best known x (1 + 1e-4 ... 10)\n" + setting(s)) +
       "\n";
  g += "set xlabel 'evaluations (log scale)'\nset ylabel 'share of (run, target) pairs reached'\n";
  g += "set logscale x\nset format x '%g'\nset xrange [1:" + std::to_string(s.budget) +
       "]\nset yrange [0:1]\nset key top left\n";
  g += "plot ";
  for (std::size_t i = 0; i < s.optimizers.size(); ++i) {
    if (i > 0) g += ", \\\n     ";
    g += "'data/study_ecdf.csv' skip 1 using 1:" + std::to_string(2 + i) + " with steps lw 2 " +
         line_style(i) + " title " + gnuplot_quoted(s.optimizers[i].optimizer);
  }
  return g + "\nset output\n";
}

// The positive range of every quartile drawn, widened a little: a logarithmic axis that gnuplot
// would otherwise autoscale from nothing when a whole series is <= 0.
std::pair<double, double> regret_range(const StudyStatistics& s) {
  double low = std::numeric_limits<double>::infinity();
  double high = 0.0;
  for (const OptimizerStatistics& o : s.optimizers) {
    for (const BudgetQuartiles& q : o.regret) {
      if (!q.cost) continue;
      for (double v : {q.cost->q1, q.cost->median, q.cost->q3}) {
        if (v > 0.0) {
          low = std::min(low, v);
          high = std::max(high, v);
        }
      }
    }
  }
  if (high == 0.0) return {1e-6, 1.0};
  return {low / 1.5, high * 1.5};
}

std::string regret_figure(const StudyStatistics& s, const std::string& format) {
  std::string g = header("study_regret", format, 800, 560);
  g += "set title " +
       gnuplot_quoted("Median regret (best cost so far - best known) with the interquartile band\n" + setting(s)) +
       "\n";
  g += "set xlabel 'evaluations (log scale)'\nset ylabel 'regret (log scale)'\n";
  const auto [low, high] = regret_range(s);
  g += "set logscale xy\nset format x '%g'\nset format y '%g'\nset xrange [1:" + std::to_string(s.budget) +
       "]\nset yrange [" + format_double(low) + ":" + format_double(high) + "]\nset key bottom left\n";
  g += "plot ";
  for (std::size_t i = 0; i < s.optimizers.size(); ++i) {
    const std::string q1 = std::to_string(2 + 3 * i);
    const std::string median = std::to_string(3 + 3 * i);
    const std::string q3 = std::to_string(4 + 3 * i);
    if (i > 0) g += ", \\\n     ";
    g += "'data/study_regret.csv' skip 1 using 1:" + q1 + ":" + q3 +
         " with filledcurves fs transparent solid 0.15 noborder " + line_style(i) + " notitle, \\\n     ";
    g += "'data/study_regret.csv' skip 1 using 1:" + median + " with lines lw 2 " + line_style(i) +
         " title " + gnuplot_quoted(s.optimizers[i].optimizer);
  }
  return g + "\nset output\n";
}

std::string win_rate_figure(const StudyStatistics& s, const std::string& format) {
  const int n = static_cast<int>(s.optimizers.size());
  const int side = 260 + 60 * n;
  std::string g = header("study_win_rate", format, side + 160, side);
  g +=
      "set title " +
      gnuplot_quoted("Win rate: share of seed pairs in which the row's final cost beats the column's (ties: half)\n" +
             setting(s)) +
      "\n";
  g += "unset grid\nset size ratio 1\nset xlabel 'column: the optimiser beaten'\nset ylabel 'row: the "
       "winner'\n";
  g += "set xrange [-0.5:" + std::to_string(n) + "-0.5]\nset yrange [" + std::to_string(n) +
       "-0.5:-0.5]\nset xtics rotate by -30 left\nset cbrange [0:1]\nset cblabel 'W(row, column)'\n";
  g += "set palette defined (0 '#D55E00', 0.5 '#f7f7f7', 1 '#0072B2')\nset tics scale 0\n";
  g += "plot 'data/study_win_rate.csv' matrix rowheaders columnheaders using 1:2:3 with image notitle, \\\n"
       "     'data/study_win_rate.csv' matrix rowheaders columnheaders using 1:2:(sprintf('%.2f', $3)) "
       "with labels notitle\n";
  return g + "set output\n";
}

// Appends ",field" (appending the pieces one by one also keeps g++ 12's false -Wrestrict quiet).
void add_field(std::string& line, const std::string& field) {
  line += ',';
  line += field;
}

std::string ecdf_csv(const StudyStatistics& s) {
  std::string out = "evaluations";
  for (const OptimizerStatistics& o : s.optimizers) add_field(out, csv_field(o.optimizer));
  out += '\n';
  for (std::size_t k = 0; k < s.ecdf_evaluations.size(); ++k) {
    out += std::to_string(s.ecdf_evaluations[k]);
    for (const OptimizerStatistics& o : s.optimizers) add_field(out, format_double(o.ecdf[k]));
    out += '\n';
  }
  return out;
}

std::string regret_csv(const StudyStatistics& s) {
  std::string out = "evaluations";
  for (const OptimizerStatistics& o : s.optimizers) {
    for (const char* column : {"_q1", "_median", "_q3"}) add_field(out, csv_field(o.optimizer + column));
  }
  out += '\n';
  for (std::size_t k = 0; k < s.ecdf_evaluations.size(); ++k) {
    out += std::to_string(s.ecdf_evaluations[k]);
    for (const OptimizerStatistics& o : s.optimizers) {
      const std::optional<Quartiles>& q = o.regret[k].cost;
      for (double Quartiles::*member : {&Quartiles::q1, &Quartiles::median, &Quartiles::q3}) {
        add_field(out, q ? format_double((*q).*member) : "NaN");
      }
    }
    out += '\n';
  }
  return out;
}

std::string win_rate_csv(const StudyStatistics& s) {
  std::string out;
  for (const OptimizerStatistics& o : s.optimizers) add_field(out, csv_field(o.optimizer));
  out += '\n';
  for (std::size_t a = 0; a < s.optimizers.size(); ++a) {
    out += csv_field(s.optimizers[a].optimizer);
    for (std::size_t b = 0; b < s.optimizers.size(); ++b) add_field(out, format_double(s.win_rate[a][b]));
    out += '\n';
  }
  return out;
}

std::vector<std::string> formats(const PlotOptions& options) {
  std::vector<std::string> out;
  if (options.png) out.push_back("png");
  if (options.svg) out.push_back("svg");
  return out;
}

}  // namespace

std::vector<std::string> study_figure_names() { return {"study_ecdf", "study_regret", "study_win_rate"}; }

std::vector<std::pair<std::string, std::string>> study_figure_data(const StudyStatistics& s) {
  return {{"data/study_ecdf.csv", ecdf_csv(s)},
          {"data/study_regret.csv", regret_csv(s)},
          {"data/study_win_rate.csv", win_rate_csv(s)}};
}

std::string study_figure_script(const StudyStatistics& s, const PlotOptions& options) {
  std::string script =
      "# The figures of an optimiser study, drawn by fopid_tune; redraw with: gnuplot study.gp "
      "(in this folder)\n";
  for (const std::string& format : formats(options)) {
    script += ecdf_figure(s, format);
    script += regret_figure(s, format);
    script += win_rate_figure(s, format);
  }
  return script;
}

std::vector<std::string> plot_study(const StudyStatistics& s, const std::string& out_dir,
                                    const PlotOptions& options) {
  options.validate();
  require_gnuplot(options.gnuplot);
  OutputFolder folder(out_dir, "study_plot", options.what);
  for (const auto& [path, content] : study_figure_data(s)) folder.write(path, content);
  folder.write("study.gp", study_figure_script(s, options));
  std::vector<std::string> written;
  for (const std::string& format : formats(options)) {
    for (const std::string& name : study_figure_names()) written.push_back(name + "." + format);
  }
  run_gnuplot_script(options, folder.staging(), "study.gp", written);
  for (const std::string& file : written) folder.add(file);
  if (options.stop_flag != nullptr && options.stop_flag->load()) throw PlotInterrupted();
  folder.commit();
  return written;
}

}  // namespace fopid
