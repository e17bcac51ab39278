// libFuzzer target for the plant inputs (docs/plants.md): the --plant expression parser and the
// plant JSON file. An InputError is the expected answer to a bad input; any other exception, a
// crash, a sanitizer report or a hang is a bug. What is accepted must also write out as an
// expression that reads back as the same transfer function, and compile and run a short closed
// loop (the factoring of its polynomials, the discrete sections) without anything but InputErrors.
//
// Build: cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DFOPID_FUZZ=ON, then
//   build-asan/fopid_fuzz_plant_expression -max_total_time=60 NEW_INPUTS_DIR tests/fuzz/plant_corpus
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/model/plant_expression.hpp"
#include "fopid/model/siso_plant.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/support/errors.hpp"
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

// A plant that was accepted: its text form reads back as itself, and a short loop on it runs.
void exercise(const fopid::SisoPlant& plant) {
  const fopid::TransferFunction again = fopid::parse_transfer_function(plant.transfer.to_expression(), "again");
  if (!(again == plant.transfer)) broken("an accepted plant does not read back from its expression");
  expect_only_input_errors("the closed loop", [&] {
    fopid::SisoScenario scenario = fopid::make_siso_scenario(plant, fopid::SisoTask::load);
    scenario.timing.steps = std::min<std::size_t>(scenario.timing.steps, 40);  // a short run is enough
    const fopid::CompiledSisoScenario compiled(scenario);
    fopid::SisoOptions options;
    const fopid::SisoResult r = fopid::simulate_siso(compiled, {1.0, 0.5, 0.1, 0.9, 0.7}, options);
    if (!(r.cost >= 0.0)) broken("a closed loop's cost is negative or not a number");
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  expect_only_input_errors("parse_transfer_function", [&] {
    fopid::SisoPlant plant;
    plant.transfer = fopid::parse_transfer_function(text, "--plant");
    exercise(plant);
  });

  // What read_json_file does with a file's text: parse errors and number overflows are reported
  // as InputError there, and a key given twice is one here already.
  nlohmann::json j;
  try {
    j = fopid::parse_json_text(text, "fuzz.json");
  } catch (const nlohmann::json::exception&) {
    return 0;
  } catch (const fopid::InputError&) {
    return 0;
  }
  expect_only_input_errors("siso_plant_from_json", [&] {
    const fopid::SisoPlant plant = fopid::siso_plant_from_json(j, "fuzz.json");
    if (!(fopid::siso_plant_from_json(fopid::siso_plant_to_json(plant), "again.json") == plant)) {
      broken("a plant file does not read back as itself");
    }
    exercise(plant);
  });
  return 0;
}
