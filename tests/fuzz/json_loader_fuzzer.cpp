// libFuzzer target for everything that reads a user's JSON or flag text: scenario, robot and
// gains objects, uncertainty sets, checkpoints, the --gains list, --bounds and --risk, the --fix,
// --variants and --objectives parsers, and the readers of result, study and metrics files. An
// InputError is the expected answer to a bad input; any other exception, a crash, a sanitizer
// report or a hang is a bug.
//
// Build: cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DFOPID_FUZZ=ON, then
//   build-asan/fopid_fuzz_json -max_total_time=60 NEW_INPUTS_DIR tests/fuzz/corpus  (.ci/run).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/outputs/result_file.hpp"
#include "fopid/outputs/simulation_report.hpp"
#include "fopid/outputs/study_file.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/checkpoint.hpp"
#include "fopid/tuning/fixed_parameters.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "fopid/tuning/problem.hpp"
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

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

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
