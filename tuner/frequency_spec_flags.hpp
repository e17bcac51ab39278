#pragma once
// tune --plant's frequency-domain specifications (issue 24; tuning/frequency_specs.hpp): the flags
// --crossover, --phase-margin, --flat-phase, --noise-rejection, --disturbance-rejection read into
// FrequencySpecs, and the result file's "frequency_specs" object.
#include <optional>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "fopid/tuning/frequency_specs.hpp"

namespace fopid::cli {

// The specifications if --crossover is given, else none. Refused in one line (InputError): a
// companion flag without --crossover, --crossover without --phase-margin, --max-sensitivity beside
// --crossover (the specifications replace the criterion and its constraint), a bad value.
std::optional<FrequencySpecs> frequency_specs_of(const TuneCommand& command);

// {crossover_rad_s, phase_margin_deg, flat_phase, noise_rejection, disturbance_rejection,
//  residuals: {log_magnitude, phase_rad, phase_slope_rad, noise_excess_db, disturbance_excess_db}, cost}
nlohmann::json frequency_specs_json(const FrequencySpecs& specs, const FrequencySpecResiduals& residuals);

}  // namespace fopid::cli
