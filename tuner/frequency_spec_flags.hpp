#pragma once
// tune --plant's frequency-domain specifications (issue 24; tuning/frequency_specs.hpp): the flags
// --crossover, --phase-margin, --flat-phase, --noise-rejection, --disturbance-rejection read into
// FrequencySpecs (the result file's "frequency_specs": outputs/plant_result_file.hpp).
#include <optional>

#include "commands.hpp"
#include "fopid/tuning/frequency_specs.hpp"

namespace fopid::cli {

// The specifications if --crossover is given, else none. Refused in one line (InputError): a
// companion flag without --crossover, --crossover without --phase-margin, --max-sensitivity beside
// --crossover (the specifications replace the criterion and its constraint), a bad value.
std::optional<FrequencySpecs> frequency_specs_of(const TuneCommand& command);

}  // namespace fopid::cli
