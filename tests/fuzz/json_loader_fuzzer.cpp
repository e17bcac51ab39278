// libFuzzer target for everything a user can hand the program as text or bytes:
//   - the loaders of a user's JSON and flag text: scenario, robot and gains objects, uncertainty
//     sets, checkpoints, the --gains list, --bounds and --risk, the --fix, --variants and
//     --objectives parsers, and the readers of result, study and metrics files. An InputError is
//     the expected answer to a bad input; any other exception, a crash, a sanitizer report or a
//     hang is a bug.
//   - the command line: the input's NUL-separated words as fopid_tune's arguments (an input with
//     a NUL byte, or one that starts with "-"), parsed and
//     checked as the program does (files named are read), in the checks-only mode that stops
//     where the work would begin (program.hpp). Its answer must be an exit status of 0 or 2 (or
//     130), never 1 ("internal error"), with UTF-8 text on stderr.
//   - the lines of `eval` (the input's newline-separated lines, any bytes) to a session on a
//     short scenario, nominal and robust: every answer must be one line of UTF-8 JSON, one per
//     candidate (or one error line), and answering must never throw.
//
// Build: cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DFOPID_FUZZ=ON, then
//   build-asan/fopid_fuzz_json -max_total_time=60 NEW_INPUTS_DIR tests/fuzz/corpus  (.ci/run).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/outputs/study_file.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/utf8.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/eval_protocol.hpp"
#include "fopid/tuning/fixed_parameters.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/problem.hpp"
#include "mpi_startup.hpp"           // tuner/
#include "program.hpp"               // tuner/: run_program in the checks-only mode
#include "fopid/tuning/study.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"
#include "support/json_reader.hpp"  // parse_json_text, as read_json_file parses

namespace {

template <typename Load>
void expect_only_input_errors(const char* what, Load load) {
  try {
    load();
  } catch (const fopid::InputError&) {
    // the expected answer to a bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s threw something else than InputError: %s\n", what, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s threw something else than an exception\n", what);
    std::abort();
  }
}

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

// std::cout and std::cerr into strings while it lives (the program's output, checked, not shown).
class CapturedOutput {
 public:
  CapturedOutput() : out_(std::cout.rdbuf(out_text_.rdbuf())), err_(std::cerr.rdbuf(err_text_.rdbuf())) {}
  ~CapturedOutput() {
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }
  CapturedOutput(const CapturedOutput&) = delete;
  CapturedOutput& operator=(const CapturedOutput&) = delete;
  std::string err() const { return err_text_.str(); }

 private:
  std::ostringstream out_text_, err_text_;
  std::streambuf* out_;
  std::streambuf* err_;
};

// The input's NUL-separated words as the arguments of fopid_tune, up to where the work begins.
void check_command_line(const std::string& text) {
  constexpr std::size_t kMaxWords = 48;
  std::vector<std::string> words = {"fopid_tune"};
  std::size_t start = 0;
  while (words.size() <= kMaxWords) {
    const std::size_t end = text.find('\0', start);
    words.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  static char program[] = "fopid_tune";
  static char* argv_for_mpi[] = {program, nullptr};
  static int argc_for_mpi = 1;
  static char** argv_pointer = argv_for_mpi;
  static fopid::cli::MpiStartup mpi(argc_for_mpi, argv_pointer);  // no launcher: does nothing
  int status = 0;
  std::string err;
  {
    const CapturedOutput captured;
    try {
      status = fopid::cli::run_program(static_cast<int>(words.size()), argv.data(), mpi);
    } catch (const std::exception& e) {
      err = e.what();
      status = -1;
    }
    if (status != -1) err = captured.err();
  }
  if (status == -1) {
    std::fprintf(stderr, "the command line threw: %s\n", err.c_str());
    std::abort();
  }
  // The program's own internal-error line (report_internal_error), not the words "internal
  // error" that a refusal quotes back from the arguments.
  const bool internal_line = err.starts_with("fopid_tune: internal error:") ||
                             err.find("\nfopid_tune: internal error:") != std::string::npos;
  if (status == 1 || internal_line) {
    std::fprintf(stderr, "the command line reached an internal error (status %d): %s\n", status, err.c_str());
    std::abort();
  }
  if (status != 0 && status != 2 && status != 130) {
    std::fprintf(stderr, "the command line ended with status %d: %s\n", status, err.c_str());
    std::abort();
  }
  if (!fopid::is_valid_utf8(err)) broken("the program wrote bytes that are not UTF-8 to stderr");
}

// A short scenario (2 s of the circle), so that a candidate costs microseconds.
std::vector<fopid::Scenario> short_circle() {
  std::vector<fopid::Scenario> scenarios = fopid::resolve_scenarios("circle");
  scenarios[0].horizon_s = 2.0;
  return scenarios;
}

void check_answers(fopid::EvalSession& session, const std::string& line, std::int64_t number) {
  std::vector<std::string> answers;
  try {
    answers = session.answer(line, number);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "EvalSession::answer threw: %s\n", e.what());
    std::abort();
  }
  for (const std::string& a : answers) {
    if (a.find('\n') != std::string::npos) broken("an eval answer holds a newline");
    if (!fopid::is_valid_utf8(a)) broken("an eval answer is not UTF-8");
    const nlohmann::json j = nlohmann::json::parse(a, nullptr, false);
    if (j.is_discarded()) broken("an eval answer is not JSON");
    if (!(j.is_object() || (j.is_array() && j.empty()))) broken("an eval answer is neither an object nor []");
  }
}

// The input's lines as `eval` reads them, to a nominal and a robust session.
void check_eval_lines(const std::string& text) {
  constexpr std::int64_t kMaxLines = 16;
  static fopid::EvalSession nominal(short_circle(), {}, 1);
  static fopid::EvalSession robust = [] {
    fopid::RobustSettings settings;
    settings.uncertainty = fopid::resolve_uncertainty("default");
    settings.samples = 3;
    settings.risk = fopid::parse_risk("cvar:0.5", "--risk");
    return fopid::EvalSession(short_circle(), {}, 1, settings, 1);
  }();
  std::size_t start = 0;
  for (std::int64_t number = 1; number <= kMaxLines && start <= text.size(); ++number) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    check_answers(nominal, line, number);
    check_answers(robust, line, number);
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

// The --fix, --variants and --objectives parsers: what they accept reads back as itself.
void fuzz_list_parsers(const std::string& text) {
  expect_only_input_errors("parse_fixed_parameters", [&] {
    const fopid::FixedParameters fixed = fopid::parse_fixed_parameters(text, "--fix");
    if (!fixed.empty() && fopid::parse_fixed_parameters(fixed.to_string(), "--fix").to_string() != fixed.to_string()) {
      broken("fixed parameters do not read back as themselves");
    }
  });
  expect_only_input_errors("parse_study_variants", [&] {
    std::string again;
    for (const fopid::StudyVariant& v : fopid::parse_study_variants(text, "--variants")) {
      again += (again.empty() ? "" : ";") + v.name + ":" + v.fixed.to_string();
    }
    std::string twice;
    for (const fopid::StudyVariant& v : fopid::parse_study_variants(again, "--variants")) {
      twice += (twice.empty() ? "" : ";") + v.name + ":" + v.fixed.to_string();
    }
    if (twice != again) broken("study variants do not read back as themselves");
  });
  expect_only_input_errors("parse_objectives", [&] {
    const fopid::TrackingEffortObjectives o = fopid::parse_objectives(text, "--objectives");
    if (fopid::parse_objectives(o.to_string(), "--objectives").to_string() != o.to_string()) {
      broken("objectives do not read back as themselves");
    }
  });
}

// The readers of the files the tool writes and reads back: result, study and metrics files.
void fuzz_output_readers(const nlohmann::json& j) {
  expect_only_input_errors("result_file_from_json", [&] { fopid::result_file_from_json(j, "fuzz.json"); });
  expect_only_input_errors("study_file_from_json", [&] { fopid::study_file_from_json(j, "fuzz.json"); });
  expect_only_input_errors("simulation_record_from_json",
                           [&] { fopid::simulation_record_from_json(j, "fuzz.json"); });
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // No argument may make the program wait on the fuzzer's own standard input: /dev/null, a
  // device, is refused as an input file.
  if (std::freopen("/dev/null", "r", stdin) == nullptr) broken("cannot reopen stdin on /dev/null");
  fopid::cli::set_checks_only(true);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // A command line is a few words: an input with a NUL byte between them, or one word that is a
  // flag (the parse costs more than the loaders below, which every input gets).
  if (text.find('\0') != std::string::npos || text.starts_with("-")) check_command_line(text);
  check_eval_lines(text);

  // The flag parsers that take free text (they read no file when the text has an '=').
  if (text.find('=') != std::string::npos) {
    expect_only_input_errors("parse_gains", [&] { fopid::parse_gains(text, "--gains", fopid::paper_gains_names()); });
  }
  expect_only_input_errors("Bounds::apply_overrides", [&] {
    fopid::Bounds bounds = fopid::paper_bounds();
    bounds.apply_overrides(text, "--bounds");
    if (!bounds.contains(bounds.lower) || !bounds.contains(bounds.upper)) broken("bounds accepted but empty");
  });
  fuzz_list_parsers(text);
  expect_only_input_errors("parse_risk", [&] {
    const fopid::RiskMeasure risk = fopid::parse_risk(text, "--risk");
    if (!(fopid::parse_risk(risk.to_string(), "--risk") == risk)) broken("a risk measure does not read back as itself");
  });

  // What read_json_file does with a file's text: parse errors and number overflows are
  // reported as InputError there, and a key given twice is one here already.
  nlohmann::json j;
  try {
    j = fopid::parse_json_text(text, "fuzz.json");
  } catch (const nlohmann::json::exception&) {
    return 0;
  } catch (const fopid::InputError&) {
    return 0;
  }
  expect_only_input_errors("scenario_from_json", [&] {
    const fopid::Scenario s = fopid::scenario_from_json(j, "fuzz.json");
    // What is accepted writes out and reads back as the same scenario.
    if (!(fopid::scenario_from_json(fopid::scenario_to_json(s), "again.json") == s)) {
      broken("a scenario does not read back as itself");
    }
  });
  expect_only_input_errors("robot_from_json", [&] { fopid::robot_from_json(j, "fuzz.json", ""); });
  expect_only_input_errors("gains_from_json", [&] {
    const fopid::Gains g = fopid::gains_from_json(j, "fuzz.json");
    if (!(fopid::gains_from_json(fopid::gains_to_json(g), "again.json") == g)) {
      broken("gains do not read back as themselves");
    }
  });
  expect_only_input_errors("uncertainty_from_json", [&] {
    const fopid::UncertaintySet u = fopid::uncertainty_from_json(j, "fuzz.json");
    if (!(fopid::uncertainty_from_json(fopid::uncertainty_to_json(u), "again.json") == u)) {
      broken("an uncertainty set does not read back as itself");
    }
  });
  expect_only_input_errors("checkpoint_from_json", [&] {
    const fopid::Checkpoint c = fopid::checkpoint_from_json(j, "fuzz.json");
    if (fopid::checkpoint_to_json(c).dump() !=
        fopid::checkpoint_to_json(fopid::checkpoint_from_json(fopid::checkpoint_to_json(c), "again.json")).dump()) {
      broken("a checkpoint does not read back as itself");
    }
  });
  fuzz_output_readers(j);
  return 0;
}
