// `fopid_tune eval` end to end: the JSON-lines protocol (single lines, batch lines, bad lines,
// order, one answer line per candidate), its costs against the library, and a flush per batch.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/eval_protocol.hpp"  // kMaxEvalLineBytes
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::run_cli;

std::vector<nlohmann::json> answer_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

const char* kPaper = R"({"Kp": 5.7632, "Ki": 0.005596, "Kd": 3.296, "a": 0.893, "b": 0.394})";
const char* kInitial = R"({"Kp": 1, "Ki": 1, "Kd": 1, "a": 0.7, "b": 0.1})";
const char* kOther = R"({"Kp": 12, "Ki": 0.5, "Kd": 6, "a": 0.5, "b": 0.6})";

double library_cost(const std::string& id, const Gains& g) {
  return simulate(CompiledScenario(builtin_scenario(id)), g, SimOptions{}).cost;
}

TEST(CliEval, OneLinePerCandidateWithCostsEqualToTheLibrarys) {
  const auto r = run_cli("eval --scenario circle,line", std::string(kPaper) + "\n" + kInitial + "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto lines = answer_lines(r.out);
  ASSERT_EQ(lines.size(), 2u);
  const auto& paper = lines[0];
  ASSERT_TRUE(paper.contains("cost")) << paper;
  EXPECT_EQ(paper["diverged"], false);
  // The scenarios in run order, and the cost their sum, bit for bit as the library computes them.
  std::vector<std::string> ids;
  for (const auto& [id, cost] : paper["scenarios"].items()) ids.push_back(id);
  const std::string line0 = r.out.substr(0, r.out.find('\n'));
  EXPECT_LT(line0.find("\"circle\""), line0.find("\"line\"")) << line0;
  const double circle = library_cost("circle", paper_optimal_gains());
  const double line = library_cost("line", paper_optimal_gains());
  EXPECT_EQ(paper["scenarios"]["circle"].get<double>(), circle);
  EXPECT_EQ(paper["scenarios"]["line"].get<double>(), line);
  EXPECT_EQ(paper["cost"].get<double>(), 0.0 + circle + line);
  EXPECT_EQ(lines[1]["diverged"], true);  // the paper's initial values diverge
}

TEST(CliEval, ABatchLineAnswersInOrderAsTheSingleLinesDo) {
  const auto singles = run_cli("eval --scenario circle", std::string(kOther) + "\n" + kPaper + "\n" + kInitial + "\n");
  const auto batch = run_cli("eval --scenario circle --threads 2",
                             std::string("[") + kOther + ", " + kPaper + ", " + kInitial + "]\n");
  ASSERT_EQ(singles.exit_code, 0) << singles.err;
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_EQ(answer_lines(batch.out).size(), 3u);
  EXPECT_EQ(batch.out, singles.out);
}

TEST(CliEval, BadLinesGetErrorLinesAndTheStreamGoesOn) {
  const std::string input = std::string("not json\n") +                       // 1: one error
                            R"({"Kp": 1, "Ki": 1})" + "\n" +                     // 2: one error
                            "5\n" +                                              // 3: one error
                            "[" + kPaper + ", {\"Kq\": 1}, " + kOther + "]\n" +  // 4: ok, error, ok
                            "\n" +                                               // blank: skipped
                            "[]\n" +                                             // no candidate
                            R"({"Kp": 1, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5, "c": 2})" + "\n" +  // error
                            kPaper + "\n" +                                    // ok
                            R"([{"Kp": -1, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5}, {"Kp": 30, "Ki": 1, "Kd": 1, "a": 2.5, "b": 0.5}, {"Kp": 30, "Ki": 9, "Kd": 15, "a": 1.5, "b": 2}])" + "\n";
  const auto r = run_cli("eval --scenario circle", input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = answer_lines(r.out);
  ASSERT_EQ(lines.size(), 12u) << r.out;
  // The rule of `simulate --gains`; outside the paper's box is fine.
  EXPECT_EQ(lines[9]["error"], "line 9[0]: Kp = -1: gains must be >= 0");
  EXPECT_EQ(lines[10]["error"], "line 9[1]: a = 2.5: orders must lie in [0, 2]");
  EXPECT_TRUE(lines[11].contains("cost")) << lines[11];
  EXPECT_THAT(lines[0]["error"].get<std::string>(), HasSubstr("line 1: not valid JSON"));
  EXPECT_THAT(lines[1]["error"].get<std::string>(), HasSubstr("line 2: Kd: missing"));
  EXPECT_THAT(lines[2]["error"].get<std::string>(), HasSubstr("line 3"));
  EXPECT_TRUE(lines[3].contains("cost"));
  EXPECT_THAT(lines[4]["error"].get<std::string>(), HasSubstr("line 4[1]"));
  EXPECT_TRUE(lines[5].contains("cost"));
  EXPECT_EQ(lines[6], nlohmann::json::array());  // the empty batch, answered by one
  EXPECT_THAT(lines[7]["error"].get<std::string>(), HasSubstr("line 7: c"));
  EXPECT_THAT(lines[7]["error"].get<std::string>(), HasSubstr("unknown field"));
  EXPECT_EQ(lines[8], lines[3]);
  for (const auto& l : lines) {
    if (!l.is_array()) {
      EXPECT_EQ(l.size(), l.contains("error") ? 1u : 3u) << l;
    }
  }
}

// A single candidate that breaks the rule is named by its line, with the colon every other
// message has ("line 7: Kp", not "line 7 Kp").
TEST(CliEval, ACandidateBreakingTheRuleIsNamedByItsLineAndAColon) {
  const auto r = run_cli("eval --scenario circle", std::string(R"({"Kp": -1, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4})") +
                                                       "\n" + R"({"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 3})" + "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = answer_lines(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  EXPECT_EQ(lines[0]["error"], "line 1: Kp = -1: gains must be >= 0");
  EXPECT_EQ(lines[1]["error"], "line 2: b = 3: orders must lie in [0, 2]");
}

// Bytes that are not UTF-8 (outside a string, inside one, in a key) get an error line that shows
// them as \xHH, and the next line is answered: the session lives on (issue 21, defect 2).
TEST(CliEval, BytesThatAreNotUtf8GetAnErrorLineAndTheStreamGoesOn) {
  const std::string input = std::string("\xfe\n") + kPaper + "\n" + "{\"Kp\": \"\xff\", \"Ki\": 1}\n" +
                            "{\"K\xc0\x80\": 1}\n" + kPaper + "\n";
  const auto r = run_cli("eval --scenario circle", input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto lines = answer_lines(r.out);
  ASSERT_EQ(lines.size(), 5u) << r.out;
  EXPECT_EQ(lines[0]["error"].get<std::string>(),
            "line 1: not valid JSON: parse error at line 1, column 1: syntax error while parsing value - invalid "
            "literal; last read: '\\xfe'");
  EXPECT_TRUE(lines[1].contains("cost")) << lines[1];
  EXPECT_THAT(lines[2]["error"].get<std::string>(), HasSubstr("line 3: not valid JSON"));
  EXPECT_THAT(lines[2]["error"].get<std::string>(), HasSubstr("\\xff"));
  EXPECT_THAT(lines[3]["error"].get<std::string>(), HasSubstr("\\xc0"));
  EXPECT_EQ(lines[4], lines[1]);
}

// A line longer than eval takes is answered by one error line, without the memory it would take;
// the next line is answered as usual.
TEST(CliEval, ALineLongerThanTheLimitGetsOneErrorLine) {
  const std::string input = std::string(kMaxEvalLineBytes + 1, ' ') + "x\n" + kPaper + "\n";
  const auto r = run_cli("eval --scenario circle", input);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = answer_lines(r.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["error"], "line 1: longer than 67108864 bytes (64 MiB), the longest line eval takes (send a "
                               "large batch as several lines)");
  EXPECT_TRUE(lines[1].contains("cost"));
}

// eval --uncertainty: each scenario's number is its share of `cost`, its mean over the draws the
// risk measure averages, so the scenarios add up to the cost for every measure; for CVaR they
// are not the means over all draws (what the answer held before, which did not add up).
TEST(CliEval, RobustScenarioSharesAddUpToTheCost) {
  const std::string gains = std::string(kPaper) + "\n" + kOther + "\n";
  std::vector<std::vector<nlohmann::json>> answers;
  for (const std::string risk : {"mean", "cvar:0.6", "worst"}) {
    const auto r = run_cli("eval --scenario line,circle,s_shape --uncertainty default --samples 6 --seed 3 --risk " +
                               risk, gains);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    answers.push_back(answer_lines(r.out));
    ASSERT_EQ(answers.back().size(), 2u);
    for (const nlohmann::json& answer : answers.back()) {
      double sum = 0.0;
      for (const auto& [id, share] : answer["scenarios"].items()) sum += share.get<double>();
      EXPECT_NEAR(sum, answer["cost"].get<double>(), 1e-12 * answer["cost"].get<double>()) << risk << answer;
    }
  }
  // The worst two of six draws are not all six: CVaR's shares are not the means.
  for (std::size_t c = 0; c < 2; ++c) EXPECT_NE(answers[1][c]["scenarios"], answers[0][c]["scenarios"]) << c;
  // The measures order as they must: mean <= CVaR <= worst.
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_LE(answers[0][c]["cost"].get<double>(), answers[1][c]["cost"].get<double>());
    EXPECT_LE(answers[1][c]["cost"].get<double>(), answers[2][c]["cost"].get<double>());
  }
}

// A client that sends `[]` reads one answer line, as for any other line: `[]` (an empty batch
// of answers), so it does not wait for ever.
TEST(CliEval, AnEmptyBatchIsAnsweredByAnEmptyBatch) {
  const auto r = run_cli("eval --scenario circle", "[]\n" + std::string(kPaper) + "\n[ ]\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::StartsWith("[]\n{\"cost\":"));
  EXPECT_THAT(r.out, ::testing::EndsWith("}\n[]\n"));
  EXPECT_EQ(answer_lines(r.out).size(), 3u);
}

// A key given twice is refused, naming it: with "last one wins", {"Kp": 1, "Kp": 20} would be
// evaluated as Kp = 20 by us and as Kp = 1 by a reader that keeps the first.
TEST(CliEval, AKeyGivenTwiceIsAnErrorNamingIt) {
  const auto r = run_cli("eval --scenario circle",
                         std::string(R"({"Kp": 1, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5, "Kp": 20})") + "\n" +
                             "[" + kPaper + R"(, {"Kp": 1, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5, "b": 0.6}])" + "\n" +
                             kPaper + "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = answer_lines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_EQ(lines[0]["error"], "line 1: Kp: key given twice in one object (each key must appear once; JSON "
                               "readers disagree on which one counts)");
  // The line is not JSON as we read it: one error line, as for any unreadable line.
  EXPECT_THAT(lines[1]["error"].get<std::string>(), ::testing::StartsWith("line 2: [1].b: key given twice"));
  EXPECT_TRUE(lines[2].contains("cost"));
}

TEST(CliEval, NonFiniteAndOverflowingNumbersAreErrors) {
  const auto r = run_cli("eval --scenario circle", R"({"Kp": 1e999, "Ki": 1, "Kd": 1, "a": 0.5, "b": 0.5})" "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = answer_lines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].contains("error")) << lines[0];
}

TEST(CliEval, TakesTheModelFlagsOfSimulate) {
  const std::string in = std::string(kPaper) + "\n";
  const auto iae = run_cli("eval --scenario circle", in);
  const auto ise = run_cli("eval --scenario circle --criterion ise", in);
  const auto oustaloup = run_cli("eval --scenario circle --fractional oustaloup", in);
  const auto limited = run_cli("eval --scenario circle --tau-max 0.05", in);
  for (const auto* r : {&iae, &ise, &oustaloup, &limited}) ASSERT_EQ(r->exit_code, 0) << r->err;
  SimOptions ise_options;
  ise_options.criterion = Criterion::ise;
  EXPECT_EQ(answer_lines(ise.out)[0]["cost"].get<double>(),
            simulate(CompiledScenario(builtin_scenario("circle")), paper_optimal_gains(), ise_options).cost);
  EXPECT_NE(iae.out, oustaloup.out);
  EXPECT_NE(iae.out, limited.out);
}

// Every model flag with a valid value gives the library's cost for the same settings, bit for bit
// (the values the independent model checks: tests/independent/simulated_costs_test.py).
TEST(CliEval, EveryModelFlagWithAValidValueGivesTheLibrarysCost) {
  testing_support::TempDir dir;
  const Robot robot{0.8, 0.3, 0.12, 0.035, 0.02, std::nullopt};
  testing_support::write_file(dir.file("robot.json"), robot_to_json(robot).dump());
  struct Flags {
    std::string flags;
    std::function<void(Scenario&, SimOptions&)> apply;
  };
  const std::vector<Flags> cases = {
      {"--robot " + dir.file("robot.json"), [&](Scenario& s, SimOptions&) { s.robot = robot; }},
      {"--substeps 4", [](Scenario& s, SimOptions&) { s.substeps = 4; }},
      {"--tau-max 0.7", [](Scenario& s, SimOptions&) { s.robot.tau_max_N_m = 0.7; }},
      {"--error-cap 3 --criterion itse", [](Scenario&, SimOptions& o) { o.error_cap = 3; o.criterion = Criterion::itse; }},
      {"--fractional gl_short --memory-length 50",
       [](Scenario&, SimOptions& o) { o.fractional.method = FractionalMethod::gl_short; o.fractional.memory_length = 50; }},
      {"--fractional gl_blocked --memory-length 60 --block-length 5",
       [](Scenario&, SimOptions& o) {
         o.fractional.method = FractionalMethod::gl_blocked;
         o.fractional.memory_length = 60;
         o.fractional.block_length = 5;
       }},
      {"--fractional oustaloup --oustaloup-order 7 --band-low 0.01 --band-high 15",
       [](Scenario&, SimOptions& o) {
         o.fractional.method = FractionalMethod::oustaloup;
         o.fractional.oustaloup_order = 7;
         o.fractional.band_low_rad_s = 0.01;
         o.fractional.band_high_rad_s = 15;
       }},
      {"--controller offset_point --lookahead 0.3",
       [](Scenario&, SimOptions& o) {
         o.controller.structure = ControlStructure::offset_point;
         o.controller.lookahead_m = 0.3;
       }},
  };
  for (const Flags& c : cases) {
    const auto r = run_cli("eval --scenario circle,line " + c.flags, std::string(kPaper) + "\n");
    ASSERT_EQ(r.exit_code, 0) << c.flags << ": " << r.err;
    const nlohmann::json answer = answer_lines(r.out).at(0);
    double total = 0.0;
    for (const char* id : {"circle", "line"}) {
      Scenario s = builtin_scenario(id);
      SimOptions options;
      c.apply(s, options);
      const double cost = simulate(CompiledScenario(s), paper_optimal_gains(), options).cost;
      EXPECT_EQ(answer["scenarios"][id].get<double>(), cost) << c.flags << ": " << id;
      total += cost;
    }
    EXPECT_EQ(answer["cost"].get<double>(), 0.0 + total) << c.flags;
  }
}

TEST(CliEval, BadFlagsAreRefusedBeforeReading) {
  const auto r = run_cli("eval --criterion iaee", std::string(kPaper) + "\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--criterion = \"iaee\": unknown criterion"));
  EXPECT_EQ(r.out, "");
  const auto threads = run_cli("eval --threads -1", "");
  EXPECT_EQ(threads.exit_code, 2);
  EXPECT_THAT(threads.err, HasSubstr("--threads = -1"));
}

// Reads one line from `fd` within `timeout_ms`; "" on timeout or end of file.
std::string read_line(int fd, int timeout_ms) {
  std::string line;
  char c = 0;
  while (true) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return "";
    if (::read(fd, &c, 1) != 1) return "";
    if (c == '\n') return line;
    line += c;
  }
}

// A forked child that is killed if the test ends (a check failed) before it reaped the child.
class ChildGuard {
 public:
  explicit ChildGuard(pid_t child) : child_(child) {}
  ~ChildGuard() {
    if (child_ > 0 && ::waitpid(child_, nullptr, WNOHANG) == 0) {
      ::kill(child_, SIGKILL);
      ::waitpid(child_, nullptr, 0);
    }
  }
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;
  void reaped() { child_ = -1; }

 private:
  pid_t child_;
};

TEST(CliEval, AnswersEachBatchBeforeTheNextLineArrives) {
  int to_child[2], from_child[2];
  ASSERT_EQ(::pipe(to_child), 0);
  ASSERT_EQ(::pipe(from_child), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::dup2(to_child[0], STDIN_FILENO);
    ::dup2(from_child[1], STDOUT_FILENO);
    ::close(to_child[1]);
    ::close(from_child[0]);
    ::execl(FOPID_TUNE_BINARY, FOPID_TUNE_BINARY, "eval", "--scenario", "circle", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ChildGuard guard(child);
  ::close(to_child[0]);
  ::close(from_child[1]);
  auto send = [&](const std::string& text) {
    ASSERT_EQ(::write(to_child[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
  };
  // The input stays open: an answer can only arrive if it is flushed after its batch.
  send(std::string("[") + kPaper + ", " + kOther + "]\n");
  const std::string first = read_line(from_child[0], 60000);
  const std::string second = read_line(from_child[0], 60000);
  EXPECT_THAT(first, HasSubstr("\"cost\""));
  EXPECT_THAT(second, HasSubstr("\"cost\""));
  send("oops\n");
  EXPECT_THAT(read_line(from_child[0], 60000), HasSubstr("\"error\""));
  send(std::string(kPaper) + "\n");
  EXPECT_EQ(read_line(from_child[0], 60000), first);
  ::close(to_child[1]);  // end of input: the program ends with status 0
  EXPECT_EQ(read_line(from_child[0], 60000), "");
  int status = 0;
  ::waitpid(child, &status, 0);
  guard.reaped();
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ::close(from_child[0]);
}

// The protocol's edges: a last line without its newline is answered; CRLF line ends (a Windows
// client) answer as LF ones do; a batch line of thousands of candidates (some 200 kB) gets an
// answer each, in order; a line of 20 MB that is no JSON gets one error line, and the stream goes
// on after it.
TEST(CliEval, ALastLineWithoutNewlineCrlfAndVeryLongLinesAreAnswered) {
  const std::string paper(kPaper);
  const auto plain = run_cli("eval --scenario line", paper + "\n");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(answer_lines(plain.out).size(), 1u);
  const auto unterminated = run_cli("eval --scenario line", paper);
  EXPECT_EQ(unterminated.exit_code, 0) << unterminated.err;
  EXPECT_EQ(unterminated.out, plain.out);
  const auto crlf = run_cli("eval --scenario line", paper + "\r\n[" + paper + "]\r\n");
  EXPECT_EQ(crlf.exit_code, 0) << crlf.err;
  EXPECT_EQ(crlf.out, plain.out + plain.out);

  const int candidates = testing_support::sized_for_build(3000, 200);
  std::string batch = "[";
  for (int i = 0; i < candidates; ++i) batch += (i == 0 ? "" : ", ") + paper;
  batch += "]\n";
  const auto big = run_cli("eval --scenario line --threads 2", batch + std::string(20'000'000, 'x') + "\n" + paper + "\n");
  ASSERT_EQ(big.exit_code, 0) << big.err.substr(0, 1000);
  const auto lines = answer_lines(big.out);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(candidates) + 2);
  for (int i = 0; i < candidates; ++i) ASSERT_EQ(lines[i], lines[0]) << i;
  EXPECT_EQ(lines[0], answer_lines(plain.out)[0]);
  EXPECT_THAT(lines[candidates]["error"].get<std::string>(), HasSubstr("line 2"));
  EXPECT_LT(lines[candidates].dump().size(), 1000u) << "the error line does not echo the 20 MB";
  EXPECT_EQ(lines[candidates + 1], lines[0]);
}

// A client that closes its end of the answers (it stopped reading) ends the session: eval ends
// (by SIGPIPE, the rule of a program whose reader left, or by exiting) instead of waiting or
// spinning, and says nothing of an internal error.
TEST(CliEval, AClientThatClosesThePipeEndsTheSession) {
  testing_support::TempDir dir;
  int to_child[2], from_child[2];
  ASSERT_EQ(::pipe(to_child), 0);
  ASSERT_EQ(::pipe(from_child), 0);
  const std::string err = dir.file("err.txt");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::dup2(to_child[0], STDIN_FILENO);
    ::dup2(from_child[1], STDOUT_FILENO);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(err_fd, STDERR_FILENO);
    ::close(to_child[1]);
    ::close(from_child[0]);
    ::execl(FOPID_TUNE_BINARY, FOPID_TUNE_BINARY, "eval", "--scenario", "line", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ChildGuard guard(child);
  ::close(to_child[0]);
  ::close(from_child[1]);
  ::close(from_child[0]);  // the client leaves before reading anything
  // The test's own writes to a pipe whose reader died must not kill the test.
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  std::string batch = "[";
  for (int i = 0; i < 50; ++i) batch += std::string(i == 0 ? "" : ", ") + kPaper;
  batch += "]\n";
  for (int i = 0; i < 20; ++i) {
    if (::write(to_child[1], batch.data(), batch.size()) < 0) break;  // eval has ended
  }
  ::close(to_child[1]);
  ::sigaction(SIGPIPE, &previous, nullptr);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  pid_t ended = 0;
  while ((ended = ::waitpid(child, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (ended == 0) FAIL() << "eval went on for a minute after its reader left";  // the guard kills it
  guard.reaped();
  EXPECT_TRUE((WIFSIGNALED(status) && WTERMSIG(status) == SIGPIPE) || WIFEXITED(status)) << status;
  const std::string said = testing_support::read_file(err);
  EXPECT_EQ(said.find("internal error"), std::string::npos) << said;
}

TEST(EvalSession, EvaluationsCountCandidatesNotErrorsAndThreadsDoNotChangeAnswers) {
  const std::vector<Scenario> scenarios = {builtin_scenario("circle"), builtin_scenario("line_disturbed")};
  EvalSession one(scenarios, SimOptions{}, 1);
  EvalSession two(scenarios, SimOptions{}, 2);
  const std::string batch = std::string("[") + kPaper + ", " + kOther + ", 7, " + kInitial + "]";
  const auto a = one.answer(batch, 1);
  const auto b = two.answer(batch, 1);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(one.evaluations(), 3);
  EXPECT_TRUE(one.answer("   ", 2).empty());
  EXPECT_EQ(one.evaluations(), 3);
}

}  // namespace
}  // namespace fopid
