// libFuzzer target for the plant inputs (docs/plants.md): the --plant expression parser and the
// plant JSON file. An InputError is the expected answer to a bad input; any other exception, a
// crash, a sanitizer report or a hang is a bug. An accepted expression must also write out as one
// that reads back as the same transfer function, an accepted file as JSON that reads back as the
// same plant, and either must compile and run a short closed loop (the factoring of its
// polynomials, the discrete sections) with nothing but InputErrors.
//
// Build: cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DFOPID_FUZZ=ON, then
//   build-asan/fopid_fuzz_plant_expression -max_total_time=60 NEW_INPUTS_DIR tests/fuzz/plant_corpus
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/model/plant_expression.hpp"
#include "fopid/model/siso_plant.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/support/errors.hpp"
#include "fuzz_support.hpp"

namespace {

using fopid::fuzzing::broken;
using fopid::fuzzing::expect_only_input_errors;

// A short closed loop on a plant that was accepted runs (its polynomials factored, its sections
// compiled) with nothing but InputErrors.
void exercise(const fopid::SisoPlant& plant) {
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
    // The parser's form is canonical (terms sorted, exponents tidied): its text reads back as itself.
    if (!(fopid::parse_transfer_function(plant.transfer.to_expression(), "again") == plant.transfer)) {
      broken("an accepted expression does not read back from its own text form");
    }
    exercise(plant);
  });

  const std::optional<nlohmann::json> j = fopid::fuzzing::json_document(text);
  if (!j) return 0;
  expect_only_input_errors("siso_plant_from_json", [&] {
    const fopid::SisoPlant plant = fopid::siso_plant_from_json(*j, "fuzz.json");
    if (!(fopid::siso_plant_from_json(fopid::siso_plant_to_json(plant), "again.json") == plant)) {
      broken("a plant file does not read back as itself");
    }
    exercise(plant);
  });
  return 0;
}
