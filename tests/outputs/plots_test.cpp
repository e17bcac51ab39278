// Figures (plots.hpp) and result files read back (result_file.hpp): `fopid_tune plot`,
// `tune --plot`, valid PNG and SVG files with the expected labels, a missing gnuplot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>
#include <nlohmann/json.hpp>
#include <vector>

#include "fopid/outputs/plots.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/figure_checks.hpp"
#include "support/output_fixtures.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing_support::is_figure;
using testing_support::is_png;
using testing_support::names_in;
using testing_support::read_file;
using testing_support::refused_in_one_line;
using testing_support::run_cli;
using testing_support::TempDir;

// A small well-formedness check of XML: balanced, properly nested elements with quoted
// attributes, comments, processing instructions, a DOCTYPE without an internal subset, CDATA,
// entity references. Returns the root element's name, or "" with `error` set.
std::string xml_root(const std::string& s, std::string& error) {
  std::vector<std::string> open;
  std::string root;
  std::size_t i = 0;
  auto is_name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == ':' || c == '.';
  };
  auto fail = [&](const std::string& what) {
    error = what + " at offset " + std::to_string(i);
    return std::string();
  };
  while (i < s.size()) {
    if (s[i] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(s[i]))) return fail("text outside the root");
      if (s[i] == '&') {
        const std::size_t semi = s.find(';', i);
        if (semi == std::string::npos || semi - i > 12) return fail("bad entity reference");
        i = semi;
      }
      ++i;
      continue;
    }
    auto skip_to = [&](const std::string& end) {
      const std::size_t at = s.find(end, i);
      if (at == std::string::npos) return false;
      i = at + end.size();
      return true;
    };
    if (s.compare(i, 4, "<!--") == 0) {
      if (!skip_to("-->")) return fail("unclosed comment");
    } else if (s.compare(i, 9, "<![CDATA[") == 0) {
      if (open.empty()) return fail("CDATA outside the root");
      if (!skip_to("]]>")) return fail("unclosed CDATA");
    } else if (s.compare(i, 2, "<?") == 0) {
      if (!skip_to("?>")) return fail("unclosed processing instruction");
    } else if (s.compare(i, 2, "<!") == 0) {
      if (!root.empty()) return fail("DOCTYPE after the root");
      if (!skip_to(">")) return fail("unclosed DOCTYPE");
    } else if (s.compare(i, 2, "</") == 0) {
      std::size_t j = i + 2;
      while (j < s.size() && is_name_char(s[j])) ++j;
      const std::string name = s.substr(i + 2, j - i - 2);
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size() || s[j] != '>') return fail("bad end tag");
      if (open.empty() || open.back() != name) return fail("end tag </" + name + "> does not match");
      open.pop_back();
      i = j + 1;
    } else {
      std::size_t j = i + 1;
      while (j < s.size() && is_name_char(s[j])) ++j;
      const std::string name = s.substr(i + 1, j - i - 1);
      if (name.empty()) return fail("empty element name");
      if (open.empty() && !root.empty()) return fail("a second root element <" + name + ">");
      bool self_closing = false;
      while (true) {
        while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j >= s.size()) return fail("unclosed tag <" + name + ">");
        if (s[j] == '>') break;
        if (s.compare(j, 2, "/>") == 0) {
          self_closing = true;
          ++j;
          break;
        }
        const std::size_t attribute = j;
        while (j < s.size() && is_name_char(s[j])) ++j;
        if (j == attribute) return fail("bad attribute in <" + name + ">");
        while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j >= s.size() || s[j] != '=') return fail("attribute without value in <" + name + ">");
        ++j;
        while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j >= s.size() || (s[j] != '"' && s[j] != '\'')) return fail("unquoted attribute in <" + name + ">");
        const std::size_t close = s.find(s[j], j + 1);
        if (close == std::string::npos) return fail("unclosed attribute value");
        if (s.find('<', j + 1) < close) return fail("'<' in an attribute value");
        j = close + 1;
      }
      if (root.empty()) root = name;
      if (!self_closing) open.push_back(name);
      i = j + 1;
    }
  }
  if (!open.empty()) return fail("unclosed element <" + open.back() + ">");
  if (root.empty()) return fail("no root element");
  return root;
}

// A PNG of `width` x `height` RGB pixels, each row's filter `filter` (0: none, 2: up), pixel (x, y)
// coloured by `colour(x, y)`: the figure checker's test input.
std::string make_png(std::uint32_t width, std::uint32_t height, int filter,
                     const std::function<std::array<unsigned char, 3>(std::uint32_t, std::uint32_t)>& colour) {
  const auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& body) {
    const std::string typed = type + body;
    return be32(static_cast<std::uint32_t>(body.size())) + typed +
           be32(static_cast<std::uint32_t>(
               crc32(0, reinterpret_cast<const Bytef*>(typed.data()), static_cast<uInt>(typed.size()))));
  };
  std::string raw;
  for (std::uint32_t y = 0; y < height; ++y) {
    raw.push_back(static_cast<char>(filter));
    for (std::uint32_t x = 0; x < width; ++x) {
      const auto c = colour(x, y), above = y == 0 ? std::array<unsigned char, 3>{} : colour(x, y - 1);
      for (int i = 0; i < 3; ++i) raw.push_back(static_cast<char>(filter == 2 ? c[i] - above[i] : c[i]));
    }
  }
  std::string packed(compressBound(static_cast<uLong>(raw.size())), '\0');
  uLongf size = static_cast<uLongf>(packed.size());
  compress(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
           static_cast<uLong>(raw.size()));
  packed.resize(size);
  const std::string header = be32(width) + be32(height) + std::string{8, 2, 0, 0, 0};  // 8-bit RGB
  return "\x89PNG\r\n\x1a\n" + chunk("IHDR", header) + chunk("IDAT", packed) + chunk("IEND", "");
}

TEST(FigureCheck, DecodesAWholePngAndRejectsBrokenOrBlankOnes) {
  const auto striped = [](std::uint32_t x, std::uint32_t y) {
    return std::array<unsigned char, 3>{static_cast<unsigned char>(40 * (x % 3)), static_cast<unsigned char>(y), 9};
  };
  for (const int filter : {0, 2}) {
    const std::string good = make_png(30, 20, filter, striped);
    EXPECT_TRUE(testing_support::is_png(good)) << filter;
    const testing_support::DecodedPng image = testing_support::decode_png(good);
    EXPECT_EQ(image.error, "");
    EXPECT_EQ(image.width, 30u);
    EXPECT_EQ(image.height, 20u);
    EXPECT_TRUE(testing_support::is_png_of_svg_size(good, "<svg width=\"30\" height=\"20\">"));
    EXPECT_FALSE(testing_support::is_png_of_svg_size(good, "<svg width=\"30\" height=\"21\">"));
    EXPECT_FALSE(testing_support::is_png(good.substr(0, good.size() - 20))) << "truncated";
    std::string flipped = good;
    flipped[40] = static_cast<char>(flipped[40] ^ 1);  // inside IDAT: the CRC no longer matches
    EXPECT_FALSE(testing_support::is_png(flipped));
  }
  EXPECT_FALSE(testing_support::is_png(make_png(30, 20, 0, [](std::uint32_t, std::uint32_t) {
    return std::array<unsigned char, 3>{255, 255, 255};
  }))) << "blank";
  EXPECT_FALSE(testing_support::is_png(make_png(30, 20, 7, striped))) << "an unknown filter";
  EXPECT_FALSE(testing_support::is_png(std::string(2000, 'x'))) << "no signature";
}

TEST(XmlCheck, AcceptsWellFormedAndRejectsBroken) {
  std::string error;
  EXPECT_EQ(xml_root("<?xml version=\"1.0\"?>\n<!-- c --><svg a='1'><g><text>x &amp; y</text></g><p/></svg>\n", error),
            "svg");
  EXPECT_EQ(xml_root("<svg><g></svg>", error), "");
  EXPECT_EQ(xml_root("<svg><g></g>", error), "");
  EXPECT_EQ(xml_root("<svg a=1></svg>", error), "");
  EXPECT_EQ(xml_root("<svg></svg><svg></svg>", error), "");
}

// All the text of an SVG file's elements, joined, for label checks (gnuplot splits enhanced
// text such as "e_x" into several <tspan>s).
std::string svg_text(const std::string& svg) {
  std::string out;
  bool in_tag = false;
  for (char c : svg) {
    if (c == '<') in_tag = true;
    if (!in_tag) out += c;
    if (c == '>') in_tag = false;
  }
  return out;
}

void expect_svg(const std::string& path, const std::vector<std::string>& labels) {
  const std::string svg = read_file(path);
  std::string error;
  EXPECT_EQ(xml_root(svg, error), "svg") << path << ": " << error;
  const std::string text = svg_text(svg);
  for (const std::string& label : labels) EXPECT_THAT(text, HasSubstr(label)) << path;
}

// A tiny tuning result on two scenarios with two optimisers: the base of the figure tests.
class PlotFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = run_cli("--scenario circle,line_disturbed --budget 40 --optimizer all --quiet --out " +
                           dir_->file("r.json") + " --plot " + dir_->file("tune-plot"));
    tune_status_ = r.exit_code;
    tune_err_ = r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    SKIP_WITHOUT_GNUPLOT();
  }
  static TempDir* dir_;
  static int tune_status_;
  static std::string tune_err_;
};
TempDir* PlotFigures::dir_ = nullptr;
int PlotFigures::tune_status_ = -1;
std::string PlotFigures::tune_err_;

TEST_F(PlotFigures, TuneWithPlotDrawsEveryFigureAsPngAndSvg) {
  ASSERT_EQ(tune_status_, 0) << tune_err_;
  const std::string d = dir_->file("tune-plot") + "/";
  const std::vector<std::string> names = {"circle_path", "circle_errors", "circle_torques", "line_disturbed_path",
                                          "line_disturbed_errors", "line_disturbed_torques", "convergence_cost",
                                          "convergence_parameters_ea", "convergence_parameters_crs2",
                                          "convergence_parameters_isres", "convergence_parameters_esch"};
  for (const std::string& name : names) {
    EXPECT_TRUE(testing_support::is_png_of_svg_size(read_file(d + name + ".png"), read_file(d + name + ".svg")))
        << name;
    std::string error;
    EXPECT_EQ(xml_root(read_file(d + name + ".svg"), error), "svg") << name << ": " << error;
  }
  // What the PNGs show: the size each was drawn at, and the tuned gains (blue) beside the paper's
  // (vermilion) as curves, not only in the key (a key sample is some 60 pixels).
  const std::vector<std::string> both = {"#0072B2", "#D55E00"};
  EXPECT_TRUE(is_figure(d + "circle_path.png", 760, 760, both, 300));
  EXPECT_TRUE(is_figure(d + "circle_errors.png", 800, 820, both, 300));
  EXPECT_TRUE(is_figure(d + "line_disturbed_torques.png", 800, 640, both, 300));
  // One colour per run, the four of `all`, on both panels of the convergence figure.
  EXPECT_TRUE(is_figure(d + "convergence_cost.png", 800, 860, {"#0072B2", "#D55E00", "#009E73", "#CC79A7"}, 150));
  expect_svg(d + "circle_torques.svg", {"wheel torques applied", "torque, right wheel (N·m)", "torque, left wheel (N·m)",
                                        "peak |τ|", "no torque limit"});
  expect_svg(d + "convergence_cost.svg", {"regret: best cost − the job's final best", "regret, IAE"});
  expect_svg(d + "circle_path.svg", {"x (m)", "y (m)", "reference", "tuned (", "paper's gains", "Fig. 7"});
  expect_svg(d + "line_disturbed_errors.svg", {"t (s)", "(rad)", "(m)", "tuned (", "paper's gains", "Fig. 16"});
  expect_svg(d + "convergence_cost.svg", {"evaluations", "best cost, IAE", "ea: best", "crs2: best"});
  expect_svg(d + "convergence_parameters_ea.svg", {"evaluations", "Kp", "Ki", "Kd", "a (integral)", "b (derivative)",
                                                   "order (dimensionless)"});
  EXPECT_TRUE(std::filesystem::exists(d + "plots.gp"));
  EXPECT_TRUE(std::filesystem::exists(d + "data/circle_gains.csv"));
  EXPECT_FALSE(std::filesystem::exists(d + "gnuplot.log"));  // removed after success
}

TEST_F(PlotFigures, PlotCommandDrawsOnlyTheChosenFormat) {
  ASSERT_TRUE(std::filesystem::exists(dir_->file("r.json")));
  const auto r = run_cli("plot " + dir_->file("r.json") + " --out " + dir_->file("svg-only") + " --format svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("wrote"));
  EXPECT_TRUE(std::filesystem::exists(dir_->file("svg-only/circle_path.svg")));
  EXPECT_FALSE(std::filesystem::exists(dir_->file("svg-only/circle_path.png")));
}

TEST(PlotErrors, MissingGnuplotIsAnInputErrorNamingThePackageAndWritesNothing) {
  TempDir dir;
  const std::string result = testing_support::source_path("results/table1.json");
  const auto r = run_cli("plot " + result + " --out " + dir.file("figs") + " --gnuplot /nonexistent/gnuplot");
  EXPECT_TRUE(refused_in_one_line(r, "gnuplot = \"/nonexistent/gnuplot\": not found"));
  EXPECT_THAT(r.err, HasSubstr("gnuplot-nox"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("figs")));
}

TEST(PlotErrors, TuneChecksGnuplotBeforeTheRun) {
  TempDir dir;
  const auto r = run_cli("--scenario circle --budget 10 --quiet --out " + dir.file("r.json") + " --plot " +
                         dir.file("figs") + " --gnuplot /nonexistent/gnuplot");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("gnuplot-nox"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

TEST(PlotErrors, BadInputsAreOneLineAndStatusTwo) {
  TempDir dir;
  testing_support::write_file(dir.file("gains.json"), R"({"Kp": 1, "Ki": 1, "Kd": 1, "a": 1, "b": 1})");
  const std::string result = testing_support::source_path("results/table1.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plot /nonexistent/r.json --out " + dir.file("a"), "/nonexistent/r.json: file not found"},
      {"plot " + dir.file("gains.json") + " --out " + dir.file("a"), "schema: missing"},
      {"plot " + result + " --out " + dir.file("a") + " --format gif", "--format = \"gif\": unknown format"},
      {"plot " + result, "--out is required"},
  };
  for (const auto& [arguments, message] : cases) {
    EXPECT_TRUE(refused_in_one_line(run_cli(arguments), message)) << arguments;
  }
}

// A stand-in for gnuplot: a shell script with `body`, made executable.
std::string fake_gnuplot(const TempDir& dir, const std::string& name, const std::string& body) {
  const std::string path = dir.file(name);
  testing_support::write_file(path, "#!/bin/sh\n" + body + "\n");
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

// A failing gnuplot leaves nothing: not the folder it was to make, not a file in one that exists.
class PlotGnuplotFails : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(PlotGnuplotFails, OneLineWithItsMessageStatusTwoAndNothingWritten) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const std::string program = GetParam().first == "/bin/false" ? "/bin/false" : fake_gnuplot(dir, "gp", GetParam().first);
  const std::string result = testing_support::source_path("results/table1.json");
  const auto r = run_cli("plot " + result + " --out " + dir.file("new") + " --format svg --gnuplot " + program);
  EXPECT_TRUE(refused_in_one_line(r, "fopid_tune: --gnuplot = " + program + ": " + GetParam().second));
  EXPECT_THAT(r.err, HasSubstr("; no figure was written\n"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("new")));

  std::filesystem::create_directories(dir.file("old"));
  testing_support::write_file(dir.file("old/notes.txt"), "mine");
  const auto again = run_cli("plot " + result + " --out " + dir.file("old") + " --format svg --gnuplot " + program);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_EQ(names_in(dir.file("old")), std::vector<std::string>{"notes.txt"});
}

INSTANTIATE_TEST_SUITE_P(
    Programs, PlotGnuplotFails,
    ::testing::Values(
        std::make_pair(std::string("/bin/false"), std::string("failed with status 1 on plots.gp and printed nothing")),
        // gnuplot's own error line, not its warnings or the command it echoes.
        std::make_pair(std::string("echo '\"plots.gp\" line 3: warning: Skipping data file' >&2\n"
                                   "echo 'plot x with lines' >&2\necho '     ^' >&2\n"
                                   "echo '\"plots.gp\" line 7: undefined variable: foo' >&2\nexit 1"),
                       std::string("failed with status 1 on plots.gp: \"plots.gp\" line 7: undefined variable: foo")),
        std::make_pair(std::string("exit 0"), std::string("exited with status 0 but did not draw circle_path.svg"))));

// A signal test (suite ...Signal: its own CTest entry); a lost signal ends with the fake gnuplot's
// minute.
TEST(PlotSignal, SigintWhileGnuplotDrawsLeavesNoFileAndExits130) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const std::string slow = fake_gnuplot(dir, "slow-gnuplot", "exec sleep 60");
  const std::string result = testing_support::source_path("results/table1.json");
  for (const bool folder_exists : {false, true}) {
    const std::string out = dir.file(folder_exists ? "existing" : "new");
    if (folder_exists) {
      std::filesystem::create_directories(out);
      testing_support::write_file(out + "/notes.txt", "mine");
    }
    testing_support::Background plot({"plot", result, "--out", out, "--format", "svg", "--gnuplot", slow},
                                     dir.file("out.txt"), dir.file("err.txt"));
    ASSERT_TRUE(plot.started());
    // gnuplot runs once the script is in the staging folder.
    const auto script_staged = [&] {
      if (!std::filesystem::is_directory(out)) return false;
      for (const auto& entry : std::filesystem::directory_iterator(out)) {
        if (std::filesystem::exists(entry.path() / "plots.gp")) return true;
      }
      return false;
    };
    ASSERT_TRUE(testing_support::wait_until(plot, script_staged)) << read_file(dir.file("err.txt"));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    plot.signal(SIGINT);
    const int status = plot.wait();
    ASSERT_TRUE(WIFEXITED(status)) << "killed by SIGINT instead of stopping";
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_EQ(read_file(dir.file("err.txt")), "fopid_tune: interrupted; no figure written\n");
    if (folder_exists) {
      EXPECT_EQ(names_in(out), std::vector<std::string>{"notes.txt"});
    } else {
      EXPECT_FALSE(std::filesystem::exists(out));
    }
  }
}

TEST(PlotDegenerate, AResultThatDivergesAtTheFirstSampleIsRefusedWithAClearLine) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto tune = run_cli("--scenario circle --budget 10 --error-cap 1e-9 --quiet --out " + dir.file("cap.json"));
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  const auto r = run_cli("plot " + dir.file("cap.json") + " --out " + dir.file("figs"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "fopid_tune: " + dir.file("cap.json") +
                       ": scenario circle diverges at its first sample (its initial position error exceeds the "
                       "error cap 1e-09 m): there is no path or error to draw\n");
  EXPECT_FALSE(std::filesystem::exists(dir.file("figs")));
}

// Figures drawn once for a whole suite by `Suite::SetUpTestSuite` into dir_, which sets status_
// (0: drawn) and err_; each test is skipped without gnuplot and fails if the drawing did.
template <typename Suite>
class FiguresDrawnOnce : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    SKIP_WITHOUT_GNUPLOT();
    ASSERT_EQ(status_, 0) << err_;
  }
  static inline TempDir* dir_ = nullptr;
  static inline int status_ = -1;
  static inline std::string err_;
};

// The committed Table 1, drawn once for the tests of the figures' text.
class CommittedFigures : public FiguresDrawnOnce<CommittedFigures> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = run_cli("plot " + testing_support::source_path("results/table1.json") + " --out " +
                           dir_->file("figs") + " --format svg");
    status_ = r.exit_code;
    err_ = r.err;
  }
  static std::string text(const std::string& figure) { return svg_text(read_file(dir_->file("figs/" + figure + ".svg"))); }
};

TEST_F(CommittedFigures, TheLinesAreDrawnStretchedAndSaySoTheRestToScale) {
  for (const char* id : {"line", "line_disturbed"}) {
    EXPECT_THAT(text(std::string(id) + "_path"), HasSubstr("axes not to scale: y stretched (the path spans 6.1")) << id;
  }
  for (const char* id : {"circle", "s_shape", "lemniscate"}) {
    EXPECT_THAT(text(std::string(id) + "_path"), Not(HasSubstr("not to scale"))) << id;
  }
  const std::string script = read_file(dir_->file("figs/plots.gp"));
  const std::size_t line = script.find("set output 'line_path.svg'");
  const std::size_t circle = script.find("set output 'circle_path.svg'");
  ASSERT_NE(line, std::string::npos);
  ASSERT_NE(circle, std::string::npos);
  EXPECT_EQ(script.find("set size", line), script.find("set size square", line));
  EXPECT_EQ(script.find("set size", circle), script.find("set size ratio -1", circle));
}

TEST_F(CommittedFigures, LegendsPrintFourDigitsAndTinyParametersAsZero) {
  // The optimum's a is 4.8e-16 in the file.
  const ResultFile r = read_result_file(testing_support::source_path("results/table1.json"));
  ASSERT_LT(r.optimal.a, 1e-6);
  const std::string legend = text("circle_path");
  EXPECT_THAT(legend, HasSubstr("tuned (ea): Kp 20, Ki 5, Kd 9.507, a 0, b 0.6724; IAE"));
  EXPECT_THAT(legend, HasSubstr("paper's gains: Kp 5.763, Ki 0.005596, Kd 3.296, a 0.893, b 0.394"));
  EXPECT_THAT(legend, Not(HasSubstr("e-1")));
}

TEST_F(CommittedFigures, EveryFigureNamesThePaperFigureItReproduces) {
  // Checked against the paper: Figs. 7–16 are path and errors of each scenario in turn; Fig. 6 is
  // the optimiser's record (a, b: parameters; c: the objective).
  const std::vector<std::pair<std::string, std::string>> figures = {
      {"circle_path", "Fig. 7)"},          {"circle_errors", "Fig. 8)"},         {"s_shape_path", "Fig. 9)"},
      {"s_shape_errors", "Fig. 10)"},      {"lemniscate_path", "Fig. 11)"},      {"lemniscate_errors", "Fig. 12)"},
      {"line_path", "Fig. 13)"},           {"line_errors", "Fig. 14)"},          {"line_disturbed_path", "Fig. 15)"},
      {"line_disturbed_errors", "Fig. 16)"}, {"convergence_cost", "Fig. 6c)"},
      {"convergence_parameters_ea", "Fig. 6a, b)"}};
  for (const auto& [figure, reference] : figures) EXPECT_THAT(text(figure), HasSubstr("(paper " + reference)) << figure;
}

TEST_F(CommittedFigures, TheRegretPanelIsTheBestCostLessTheJobsFinalBestOnALogAxis) {
  // The job's final best and the floor a regret of 0 is drawn on, worked out from the file: the
  // lowest final cost of the runs, and a tenth of the smallest positive regret of any history.
  const nlohmann::json j =
      nlohmann::json::parse(read_file(testing_support::source_path("results/table1.json")));
  double best = INFINITY;
  for (const auto& run : j["runs"]) best = std::min(best, run["best_cost"].get<double>());
  double smallest = INFINITY;
  for (const auto& run : j["runs"]) {
    for (const auto& h : run["history"]) {
      const double regret = h["best_cost"].get<double>() - best;
      if (regret > 0) smallest = std::min(smallest, regret);
    }
  }
  char expression[128];
  std::snprintf(expression, sizeof expression, "using 1:($2 - %.17g > %.17g ? $2 - %.17g : %.17g)", best,
                smallest / 10, best, smallest / 10);
  const std::string script = read_file(dir_->file("figs/plots.gp"));
  const std::size_t start = script.find("set output 'convergence_cost.svg'");
  ASSERT_NE(start, std::string::npos);
  const std::string figure = script.substr(start, script.find("unset multiplot", start) - start);
  const std::size_t regret = figure.find("set title \"{/*0.85 regret");
  ASSERT_NE(regret, std::string::npos);
  // The second panel: log scales on both axes, set after the first panel's plot.
  const std::size_t second_panel = figure.find("unset arrow\nunset label\nset logscale xy\n");
  ASSERT_NE(second_panel, std::string::npos);
  EXPECT_LT(figure.find("plot "), second_panel);
  EXPECT_LT(second_panel, regret);
  for (const char* run : {"ea", "crs2", "isres", "esch"}) {
    EXPECT_THAT(figure.substr(regret), HasSubstr("'data/convergence_" + std::string(run) + ".csv' skip 1 " + expression))
        << run;
  }
  EXPECT_THAT(text("convergence_cost"), HasSubstr("the job's final best 12.32"));
}

// The largest |τR|, |τL| of a trace file of `simulate` (columns 13 and 14).
double peak_torque(const std::string& csv) {
  double peak = 0.0;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // the header
  while (std::getline(lines, line)) {
    std::vector<double> values;
    std::istringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
    peak = std::max({peak, std::abs(values.at(12)), std::abs(values.at(13))});
  }
  return peak;
}

TEST(PlotTorques, TheWheelsTorquesAfterTheLimitWithTheLimitDrawnAndThePeakNamed) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  // High gains saturate the wheels at 0.5 N·m: the figure shows what the wheels get.
  const auto r = run_cli("plot --gains 20,5,9.5,0,0.67 --scenario circle --tau-max 0.5 --out " + dir.file("figs") +
                         " --format png,svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double limited = peak_torque(read_file(dir.file("figs/data/circle_gains.csv")));
  EXPECT_EQ(limited, 0.5);
  const std::string limited_text = svg_text(read_file(dir.file("figs/circle_torques.svg")));
  EXPECT_THAT(limited_text, HasSubstr("gains: peak |τ| 0.5 N·m"));
  EXPECT_THAT(limited_text, HasSubstr("the limit ±0.5 N·m"));
  EXPECT_THAT(limited_text, HasSubstr("τmax 0.5 N·m"));
  const std::string script = read_file(dir.file("figs/plots.gp"));
  EXPECT_THAT(script, HasSubstr(", \\\n     0.5 with lines lw 1.5 dt 2 lc rgb '#606060'"));
  EXPECT_THAT(script, HasSubstr(", \\\n     -0.5 with lines lw 1.5 dt 2 lc rgb '#606060' notitle"));
  // Both gains as curves, the limit's lines across the panels.
  EXPECT_TRUE(is_figure(dir.file("figs/circle_torques.png"), 800, 640, {"#0072B2", "#D55E00", "#606060"}, 300));

  // Unlimited: the peak in the title is the trace's, to four digits.
  const auto free = run_cli("plot --gains 20,5,9.5,0,0.67 --scenario circle --out " + dir.file("free") + " --format svg");
  ASSERT_EQ(free.exit_code, 0) << free.err;
  const double peak = peak_torque(read_file(dir.file("free/data/circle_gains.csv")));
  EXPECT_GT(peak, 0.5);
  char expected[64];
  std::snprintf(expected, sizeof expected, "gains: peak |τ| %.4g N·m", peak);
  const std::string free_text = svg_text(read_file(dir.file("free/circle_torques.svg")));
  EXPECT_THAT(free_text, HasSubstr(expected));
  EXPECT_THAT(free_text, HasSubstr("no torque limit"));
  EXPECT_THAT(free_text, Not(HasSubstr("the limit ±")));
}

// A robust result's figures state the limit their runs applied: its nominal robot's (none) beside
// the draws' (the default set's 0.5 N·m), and the draws' on the figures of the draws.
class RobustFigures : public FiguresDrawnOnce<RobustFigures> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    status_ = 0;
    testing_support::write_file(dir_->file("ranged_set.json"),
                                R"({"schema": "fopid-tune/uncertainty/1", "default": {)"
                                R"("tau_max_N_m": {"type": "uniform", "low": 0.4, "high": 0.6}}})");
    for (const auto& [name, set] : {std::pair<std::string, std::string>{"fixed", "default"},
                                    std::pair<std::string, std::string>{"ranged", dir_->file("ranged_set.json")}}) {
      const auto tune = run_cli("--scenario line --budget 20 --uncertainty " + set + " --samples 2 --validate 10 --quiet --out " +
                                dir_->file(name + ".json"));
      const auto plot = run_cli("plot " + dir_->file(name + ".json") + " --out " + dir_->file(name) + " --format svg");
      status_ = status_ == 0 ? (tune.exit_code != 0 ? tune.exit_code : plot.exit_code) : status_;
      err_ += tune.err + plot.err;
    }
  }
  static std::string text(const std::string& set, const std::string& figure) {
    return svg_text(read_file(dir_->file(set + "/" + figure + ".svg")));
  }
};

TEST_F(RobustFigures, TheNominalFiguresNameTheDrawsLimitBesideTheirOwn) {
  for (const char* figure : {"line_path", "line_errors", "line_torques"}) {
    EXPECT_THAT(text("fixed", figure), HasSubstr("nominal robot, no torque limit (the robust tuning's draws: τmax 0.5 N·m)"))
        << figure;
    EXPECT_THAT(text("ranged", figure),
                HasSubstr("nominal robot, no torque limit (the robust tuning's draws: τmax uniform in [0.4, 0.6] N·m)"))
        << figure;
  }
  EXPECT_THAT(text("fixed", "line_torques"), HasSubstr("the draws' limit ±0.5 N·m (not applied here)"));
  EXPECT_THAT(text("ranged", "line_torques"), Not(HasSubstr("the draws' limit")));  // no one value to draw
}

TEST_F(RobustFigures, TheFiguresOfTheDrawsSayTheDrawsLimit) {
  for (const char* figure : {"convergence_cost", "convergence_parameters_ea", "heldout_ecdf", "worst_draw_path",
                             "worst_draw_errors"}) {
    EXPECT_THAT(text("fixed", figure), HasSubstr("GL full memory, drawn robots, τmax 0.5 N·m")) << figure;
    EXPECT_THAT(text("fixed", figure), Not(HasSubstr("no torque limit"))) << figure;
    EXPECT_THAT(text("ranged", figure), HasSubstr("drawn robots, τmax uniform in [0.4, 0.6] N·m")) << figure;
  }
}

TEST(PlotSubjects, AMetricsFileOfSimulateIsDrawnFromTheSameTracesSimulateWrote) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto sim = run_cli("simulate --scenario circle,line --gains 5,0,3,0.9,0.4 --tau-max 0.5 --out " + dir.file("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const auto r = run_cli("plot " + dir.file("sim/metrics.json") + " --out " + dir.file("figs") + " --format svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "wrote 6 figures to " + dir.file("figs") + "\n");
  for (const char* id : {"circle", "line"}) {
    EXPECT_EQ(read_file(dir.file(std::string("figs/data/") + id + "_gains.csv")),
              read_file(dir.file(std::string("sim/") + id + ".csv")))
        << id;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("figs/convergence_cost.svg")));
  EXPECT_THAT(svg_text(read_file(dir.file("figs/circle_path.svg"))), HasSubstr("gains: Kp 5, Ki 0, Kd 3, a 0.9, b 0.4"));
  EXPECT_THAT(svg_text(read_file(dir.file("figs/circle_path.svg"))), HasSubstr("0.5 N·m"));
}

TEST(PlotSubjects, GainsAndScenariosOnTheCommandLine) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const auto sim = run_cli("simulate --scenario circle --gains 5,0,3,0.9,0.4 --criterion ise --out " + dir.file("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const auto r = run_cli("plot --gains Kp=5,Ki=0,Kd=3,a=0.9,b=0.4 --scenario circle --criterion ise --out " +
                         dir.file("figs") + " --format svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(dir.file("figs/data/circle_gains.csv")), read_file(dir.file("sim/circle.csv")));
  EXPECT_THAT(svg_text(read_file(dir.file("figs/circle_errors.svg"))), HasSubstr("ISE"));
  // The paper's gains are drawn once, not twice.
  const auto paper = run_cli("plot --gains paper --scenario circle --out " + dir.file("paper") + " --format svg");
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("paper/data/circle_paper.csv")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("paper/data/circle_gains.csv")));
}

TEST(PlotSubjects, AScenarioOtherThanThePapersClaimsNoPaperFigure) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  std::string text = read_file(testing_support::source_path("scenarios/circle.json"));
  text.replace(text.find("\"horizon_s\": 63"), 15, "\"horizon_s\": 30");
  testing_support::write_file(dir.file("short_circle.json"), text);
  const auto r = run_cli("plot --gains paper --scenario " + dir.file("short_circle.json") + " --out " +
                         dir.file("figs") + " --format svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(svg_text(read_file(dir.file("figs/circle_path.svg"))), Not(HasSubstr("paper Fig")));
  EXPECT_THAT(svg_text(read_file(dir.file("figs/circle_errors.svg"))), Not(HasSubstr("paper Fig")));
}

TEST(PlotSubjects, AFileOrGainsButNotBothAndModelFlagsOnlyWithGains) {
  const std::string result = testing_support::source_path("results/table1.json");
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plot " + result + " --gains paper --out " + dir.file("a"), "plot: give a file or --gains, not both"},
      {"plot --out " + dir.file("a"), "plot: nothing to draw"},
      {"plot " + result + " --scenario circle --out " + dir.file("a"), "--scenario: only with --gains"},
      {"plot " + result + " --tau-max 0.5 --out " + dir.file("a"), "--tau-max: only with --gains"},
      {"plot --gains 1,2,3 --scenario circle --out " + dir.file("a"), "expected five values"},
      {"plot --gains 1,1,1,3,1 --scenario circle --out " + dir.file("a"), "--gains a = 3: orders must lie in [0, 2]"},
  };
  for (const auto& [arguments, message] : cases) {
    EXPECT_TRUE(refused_in_one_line(run_cli(arguments), message)) << arguments;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("a")));
}

TEST(PlotReuse, AFolderPlottedAgainKeepsOnlyTheNewFiguresAndTheUsersFiles) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  const std::string figs = dir.file("figs");
  const auto first = run_cli("plot --gains paper --scenario circle,line --out " + figs + " --format png");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  testing_support::write_file(figs + "/notes.txt", "mine");
  const auto second = run_cli("plot --gains paper --scenario line --out " + figs + " --format svg");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(names_in(figs), (std::vector<std::string>{".fopid_tune-plot-files", "data", "line_errors.svg",
                                                      "line_path.svg", "line_torques.svg", "notes.txt", "plots.gp"}));
  EXPECT_EQ(names_in(figs + "/data"), std::vector<std::string>{"line_gains.csv"});
}

TEST(PlotInterrupted, TheFiguresOfAnInterruptedJobSaySo) {
  SKIP_WITHOUT_GNUPLOT();
  TempDir dir;
  nlohmann::json j = testing_support::interrupted_table1();
  j["scenarios"] = {"circle"};
  testing_support::write_file(dir.file("all.json"), j.dump());
  const auto r = run_cli("plot " + dir.file("all.json") + " --out " + dir.file("figs") + " --format svg");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string note = "Interrupted: crs2 stopped after 1421 of 4000 evaluations; isres and esch did not run.";
  for (const char* figure : {"circle_path", "circle_errors", "convergence_cost", "convergence_parameters_ea"}) {
    EXPECT_THAT(svg_text(read_file(dir.file(std::string("figs/") + figure + ".svg"))), HasSubstr(note)) << figure;
  }
  EXPECT_THAT(svg_text(read_file(dir.file("figs/convergence_cost.svg"))),
              HasSubstr(", interrupted after 1421 of 4000 evaluations"));
  EXPECT_THAT(svg_text(read_file(dir.file("figs/convergence_parameters_crs2.svg"))),
              HasSubstr("this run interrupted after 1421 of 4000 evaluations"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("figs/convergence_parameters_isres.svg")));
}

TEST(ResultFile, ReadsTheCommittedTable1AndItsOptimumReSimulatesToItsCost) {
  const ResultFile r = read_result_file(testing_support::source_path("results/table1.json"));
  ASSERT_EQ(r.scenarios.size(), 5u);
  EXPECT_EQ(r.scenarios[0].id, "circle");
  EXPECT_EQ(r.runs.size(), 4u);
  EXPECT_EQ(r.runs[0].optimizer, "ea");
  EXPECT_EQ(r.runs[0].history.back().evaluation, r.budget);
  EXPECT_EQ(r.paper, paper_optimal_gains());
  EXPECT_EQ(r.bounds.upper, paper_bounds().upper);
  double tuned = 0.0, paper = 0.0;
  for (const Scenario& s : r.scenarios) {
    const CompiledScenario compiled(s);
    tuned += simulate(compiled, r.optimal, r.options).cost;
    paper += simulate(compiled, r.paper, r.options).cost;
  }
  if (testing_support::kSanitizedBuild) {
    // The committed costs are a Release build's; the sanitizer build's -O1 does not vectorise the
    // controller's `omp simd` sums, which then round in another order.
    EXPECT_NEAR(tuned, r.optimal_cost, 1e-12 * r.optimal_cost);
    EXPECT_NEAR(paper, r.paper_cost, 1e-12 * r.paper_cost);
  } else {
    EXPECT_DOUBLE_EQ(tuned, r.optimal_cost);
    EXPECT_DOUBLE_EQ(paper, r.paper_cost);
  }
}

TEST(ResultFile, TheTorqueLimitComesBackFromTheScenarioDefinitions) {
  const ResultFile r = read_result_file(testing_support::source_path("results/table1_tau_max_0.5.json"));
  for (const Scenario& s : r.scenarios) {
    ASSERT_TRUE(s.robot.tau_max_N_m.has_value()) << s.id;
    EXPECT_EQ(*s.robot.tau_max_N_m, 0.5);
  }
}

TEST(ResultFile, BadFieldsNameTheFileAndTheField) {
  nlohmann::json j = nlohmann::json::parse(read_file(testing_support::source_path("results/table1.json")));
  {
    nlohmann::json bad = j;
    bad["table1"]["optimal"].erase("Kd");
    EXPECT_THAT([&] { result_file_from_json(bad, "r.json"); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("r.json: table1.optimal.Kd: missing")));
  }
  {
    nlohmann::json bad = j;
    bad["settings"]["criterion"] = "iaee";
    EXPECT_THAT([&] { result_file_from_json(bad, "r.json"); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("unknown criterion")));
  }
  {
    nlohmann::json bad = j;
    bad["scenarios"].push_back("nowhere");
    EXPECT_THAT([&] { result_file_from_json(bad, "r.json"); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("scenario_definitions.nowhere: missing")));
  }
  {
    nlohmann::json bad = j;
    bad["schema"] = "other/1";
    EXPECT_THAT([&] { result_file_from_json(bad, "r.json"); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("not a result file")));
  }
}

TEST(PlotOptions, Formats) {
  PlotOptions o;
  o.set_formats("svg", "--format");
  EXPECT_FALSE(o.png);
  EXPECT_TRUE(o.svg);
  o.set_formats("svg, png", "--format");
  EXPECT_TRUE(o.png);
  EXPECT_THAT([&] { o.set_formats("", "--format"); }, ::testing::Throws<InputError>());
}

TEST(PlotFigureNames, ThreePerScenarioThenConvergence) {
  const ResultFile r = read_result_file(testing_support::source_path("results/table1.json"));
  const std::vector<std::string> names = figure_names(r);
  ASSERT_EQ(names.size(), 5u * 3 + 1 + 4);
  EXPECT_EQ(names[0], "circle_path");
  EXPECT_EQ(names[1], "circle_errors");
  EXPECT_EQ(names[2], "circle_torques");
  EXPECT_EQ(names[15], "convergence_cost");
  EXPECT_EQ(names[16], "convergence_parameters_ea");
}

}  // namespace
}  // namespace fopid
