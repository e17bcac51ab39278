#include "fopid/outputs/plots.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fopid/outputs/simulation_report.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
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

// The paper's figure numbers (path, errors) of its scenarios.
const std::map<std::string, std::pair<int, int>>& paper_figures() {
  static const std::map<std::string, std::pair<int, int>> figures = {
      {"circle", {7, 8}},  {"s_shape", {9, 10}},         {"lemniscate", {11, 12}},
      {"line", {13, 14}}, {"line_disturbed", {15, 16}}};
  return figures;
}

std::string number(double value, const char* pattern = "%.4g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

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

std::string gains_label(const Gains& g) {
  return "Kp " + number(g.Kp) + ", Ki " + number(g.Ki) + ", Kd " + number(g.Kd) + ", a " +
         number(g.a, "%.3g") + ", b " + number(g.b, "%.3g");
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

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// "IAE, GL full memory, τmax 0.5 N·m": the setting, for the figures' titles.
std::string setting_label(const ResultFile& r) {
  std::string s = upper(to_string(r.options.criterion)) + ", ";
  switch (r.options.fractional.method) {
    case FractionalMethod::gl: s += "GL full memory"; break;
    case FractionalMethod::gl_short:
      s += "GL memory " + std::to_string(r.options.fractional.memory_length) + " samples";
      break;
    case FractionalMethod::gl_blocked:
      s += "GL " + std::to_string(r.options.fractional.memory_length) + " samples + blocks of " +
           std::to_string(r.options.fractional.block_length);
      break;
    case FractionalMethod::oustaloup:
      s += "Oustaloup N=" + std::to_string(r.options.fractional.oustaloup_order);
      break;
  }
  const auto& limit = r.scenarios.front().robot.tau_max_N_m;
  bool same_limit = true;
  for (const Scenario& sc : r.scenarios) same_limit = same_limit && sc.robot.tau_max_N_m == limit;
  if (!same_limit) {
    s += ", torque limits per scenario";
  } else if (limit) {
    s += ", τ_{max} " + number(*limit) + " N·m";
  } else {
    s += ", no torque limit";
  }
  return s;
}

struct ScenarioTraces {
  std::string id;
  SimResult tuned;
  SimResult paper;
};

const char* kTunedColour = "#0072B2";   // blue
const char* kPaperColour = "#D55E00";   // vermilion
const char* kReferenceColour = "#000000";
const char* kRunColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"};
const char* kParameterColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00"};

std::string terminal(const std::string& format, int width, int height) {
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  // PNG with libgd rather than cairo: no anti-aliasing, but files a fifth of the size, which
  // matters for the figures committed under results/.
  if (format == "png") return "set terminal png enhanced size " + size + " font 'DejaVuSans,9' background '#ffffff'\n";
  return "set terminal svg enhanced size " + size + " font 'Sans,10' background '#ffffff'\n";
}

void reset_axes(std::string& s) {
  s += "reset\nset encoding utf8\nset datafile separator ','\nset grid lc rgb '#d0d0d0'\n"
       "set border lw 1\nset tics nomirror\n";
}

std::string path_figure(const ResultFile& r, const ScenarioTraces& t, const std::string& format,
                        const std::string& title_tail) {
  const std::string id = t.id;
  std::string s;
  reset_axes(s);
  s += terminal(format, 760, 700);
  s += "set output '" + id + "_path." + format + "'\n";
  const auto figure = paper_figures().find(id);
  const std::string paper_ref =
      figure != paper_figures().end() ? " (paper Fig. " + std::to_string(figure->second.first) + ")" : "";
  s += "set title \"" + literal(id) + ": path of the robot" + paper_ref + "\\n{/*0.85 " + title_tail +
       "}\"\n";
  s += "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\nset key below Left reverse\n";
  s += "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n";
  const std::string tuned = "'data/" + id + "_tuned.csv'";
  const std::string paper = "'data/" + id + "_paper.csv'";
  const std::string crit = upper(to_string(r.options.criterion));
  s += "plot " + tuned + " skip 1 using 5:6 with lines lw 2 lc rgb '" + kTunedColour + "' title \"tuned (" +
       literal(r.optimal_optimizer) + "): " + gains_label(r.optimal) + "; " + crit + " " +
       number(t.tuned.cost) + (t.tuned.metrics.diverged ? ", diverged" : "") + "\", \\\n";
  s += "     " + paper + " skip 1 using 5:6 with lines lw 2 lc rgb '" + kPaperColour +
       "' title \"paper's gains: " + gains_label(r.paper) + "; " + crit + " " + number(t.paper.cost) +
       (t.paper.metrics.diverged ? ", diverged" : "") + "\", \\\n";
  s += "     " + tuned + " skip 1 every ::0::0 using 5:6 with points pt 7 ps 1.4 lc rgb '#404040' "
       "title 'robot start', \\\n";
  s += "     " + tuned + " skip 1 every ::0::0 using 2:3 with points pt 6 ps 1.4 lc rgb '#404040' "
       "title 'reference start', \\\n";
  // The reference last, thin and black, so that it stays visible on top of both paths.
  s += "     " + tuned + " skip 1 using 2:3 with lines lw 1 lc rgb '" + kReferenceColour +
       "' title 'reference'\n";
  s += "set output\n";
  return s;
}

std::string errors_figure(const ResultFile& r, const ScenarioTraces& t, const std::string& format,
                          const std::string& title_tail) {
  const std::string id = t.id;
  std::string s;
  reset_axes(s);
  s += terminal(format, 800, 820);
  s += "set output '" + id + "_errors." + format + "'\n";
  const auto figure = paper_figures().find(id);
  const std::string paper_ref = figure != paper_figures().end()
                                    ? " (paper Fig. " + std::to_string(figure->second.second) + ")"
                                    : "";
  s += "set multiplot layout 3,1 title \"" + literal(id) + ": posture errors" + paper_ref +
       "\\n{/*0.85 " + title_tail + "}\"\n";
  s += "set key top right\nset autoscale xfix\n";
  const std::string tuned = "'data/" + id + "_tuned.csv'";
  const std::string paper = "'data/" + id + "_paper.csv'";
  // Plain text: some SVG renderers garble sub- and superscripts in rotated labels.
  const char* labels[] = {"error in x (m)", "error in y (m)", "error in θ (rad)"};
  for (int c = 0; c < 3; ++c) {
    const std::string column = std::to_string(8 + c);
    s += std::string("set ylabel '") + labels[c] + "'\n";
    s += c == 2 ? "set xlabel 't (s)'\n" : "unset xlabel\n";
    if (c == 1) s += "unset key\n";
    s += "plot " + tuned + " skip 1 using 1:" + column + " with lines lw 2 lc rgb '" + kTunedColour +
         "' title \"tuned (" + literal(r.optimal_optimizer) + "): " + gains_label(r.optimal) +
         "\", \\\n";
    s += "     " + paper + " skip 1 using 1:" + column + " with lines lw 2 lc rgb '" + kPaperColour +
         "' title \"paper's gains: " + gains_label(r.paper) + "\"\n";
  }
  s += "unset multiplot\nset output\n";
  return s;
}

std::string cost_figure(const ResultFile& r, const std::string& format, const std::string& title_tail) {
  std::string s;
  reset_axes(s);
  s += terminal(format, 800, 560);
  s += "set output 'convergence_cost." + format + "'\n";
  s += "set title \"Best cost against evaluations (paper Fig. 8)\\n{/*0.85 " + title_tail + ", " +
       std::to_string(r.scenarios.size()) + " scenarios, budget " + std::to_string(r.budget) +
       ", seed " + std::to_string(r.seed) + "}\"\n";
  s += "set xlabel 'evaluations (log scale)'\nset ylabel \"best cost, " + upper(to_string(r.options.criterion)) +
       " (" + cost_unit(r.options.criterion) + ")\"\n";
  s += "set logscale xy\nset format y '%g'\nset format x '%g'\nset key top right\nset autoscale xfix\n";
  s += "set arrow from graph 0, first " + number(r.paper_cost, "%.17g") + " to graph 1, first " +
       number(r.paper_cost, "%.17g") + " nohead dt 3 lw 1.5 lc rgb '#606060'\n";
  s += "set label \"paper's gains: " + number(r.paper_cost) + "\" at graph 0.99, first " +
       number(r.paper_cost, "%.17g") + " right offset 0,0.6 tc rgb '#606060'\n";
  s += "plot ";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const ResultRun& run = r.runs[i];
    if (i > 0) s += ", \\\n     ";
    s += "'data/convergence_" + run.optimizer + ".csv' skip 1 using 1:2 with steps lw 2 lc rgb '" +
         kRunColours[i % std::size(kRunColours)] + "' title \"" + literal(run.optimizer) + ": best " +
         number(run.best_cost, "%.6g") + "\"";
  }
  s += "\nset output\n";
  return s;
}

std::string parameters_figure(const ResultFile& r, const ResultRun& run, const std::string& format,
                              const std::string& title_tail) {
  std::string s;
  reset_axes(s);
  s += terminal(format, 800, 720);
  s += "set output 'convergence_parameters_" + run.optimizer + "." + format + "'\n";
  s += "set multiplot layout 2,1 title \"Parameters of the best point against evaluations, " +
       literal(run.optimizer) + " (paper Fig. 6)\\n{/*0.85 " + title_tail + ", budget " +
       std::to_string(r.budget) + "}\"\n";
  // Fixed margins in screen units, so that both panels share the same plot width.
  s += "set key outside right top vertical Left reverse\nset autoscale xfix\n"
       "set lmargin at screen 0.10\nset rmargin at screen 0.80\n"
       "set autoscale yfix\nset offsets 0, 0, graph 0.04, graph 0.04\n";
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
    out += std::to_string(h.evaluation) + "," + number(h.best_cost, "%.17g");
    for (double p : h.point) {
      out += ',';
      out += number(p, "%.17g");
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

// Runs `program script` in `dir` with stdout and stderr into `log`; returns the exit status
// (127 if it could not be started).
int run_in_directory(const std::string& program, const std::string& dir, const std::string& script,
                     const std::string& log) {
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error(std::string("cannot start gnuplot: fork: ") + std::strerror(errno));
  if (child == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) {
      ::dup2(null_in, STDIN_FILENO);
      ::close(null_in);
    }
    char* const argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(script.c_str()), nullptr};
    ::execv(program.c_str(), argv);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string first_lines(const std::string& path, std::size_t count) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return "";
  std::string out;
  char line[512];
  for (std::size_t i = 0; i < count && std::fgets(line, sizeof line, f) != nullptr; ++i) {
    std::string l = trim(line);
    if (l.empty()) {
      --i;
      continue;
    }
    out += (out.empty() ? "" : " | ") + l;
  }
  std::fclose(f);
  return out;
}

}  // namespace

void require_gnuplot(const std::string& program) {
  if (find_program(program).empty()) {
    throw InputError("PlotOptions::gnuplot = \"" + program +
                     "\": not found (the figures need gnuplot: install the Debian package "
                     "gnuplot-nox, or name the program by its path)");
  }
}

std::vector<std::string> figure_names(const ResultFile& result) {
  std::vector<std::string> names;
  for (const Scenario& s : result.scenarios) {
    names.push_back(s.id + "_path");
    names.push_back(s.id + "_errors");
  }
  names.push_back("convergence_cost");
  for (const ResultRun& run : result.runs) names.push_back("convergence_parameters_" + run.optimizer);
  return names;
}

std::vector<std::string> plot_result(const ResultFile& result, const std::string& out_dir,
                                     const PlotOptions& options) {
  options.validate();
  require_gnuplot(options.gnuplot);
  const std::string program = find_program(options.gnuplot);
  ensure_writable_directory(out_dir, options.what);

  std::vector<ScenarioTraces> traces;
  SimOptions sim = result.options;
  sim.record_trace = true;
  for (const Scenario& s : result.scenarios) {
    const CompiledScenario compiled(s);
    traces.push_back({s.id, simulate(compiled, result.optimal, sim), simulate(compiled, result.paper, sim)});
  }

  const std::string data_dir = out_dir + "/data";
  for (const ScenarioTraces& t : traces) {
    write_file_atomically(data_dir + "/" + t.id + "_tuned.csv", trace_csv(t.tuned.trace), options.what);
    write_file_atomically(data_dir + "/" + t.id + "_paper.csv", trace_csv(t.paper.trace), options.what);
  }
  for (const ResultRun& run : result.runs) {
    write_file_atomically(data_dir + "/convergence_" + run.optimizer + ".csv", convergence_csv(run),
                          options.what);
  }

  const std::string tail = setting_label(result);
  std::string script = "# Drawn by fopid_tune plot from " + result.source +
                       "; redraw with: gnuplot plots.gp (in this folder)\n";
  std::vector<std::string> formats;
  if (options.png) formats.push_back("png");
  if (options.svg) formats.push_back("svg");
  for (const std::string& format : formats) {
    for (const ScenarioTraces& t : traces) {
      script += path_figure(result, t, format, tail);
      script += errors_figure(result, t, format, tail);
    }
    script += cost_figure(result, format, tail);
    for (const ResultRun& run : result.runs) script += parameters_figure(result, run, format, tail);
  }
  write_file_atomically(out_dir + "/plots.gp", script, options.what);

  const std::string log = fs::absolute(out_dir + "/gnuplot.log").string();
  const int status = run_in_directory(program, out_dir, "plots.gp", log);
  if (status != 0) {
    throw std::runtime_error("gnuplot (" + program + ") failed with status " + std::to_string(status) +
                             " on " + out_dir + "/plots.gp: " + first_lines(log, 3));
  }
  std::vector<std::string> written;
  for (const std::string& format : formats) {
    for (const std::string& name : figure_names(result)) {
      const std::string file = name + "." + format;
      std::error_code ec;
      if (fs::file_size(out_dir + "/" + file, ec) == 0 || ec) {
        throw std::runtime_error("gnuplot did not write " + out_dir + "/" + file + ": " + first_lines(log, 3));
      }
      written.push_back(file);
    }
  }
  std::error_code ec;
  fs::remove(log, ec);
  return written;
}

}  // namespace fopid
