#include "frequency_spec_flags.hpp"

#include "fopid/support/errors.hpp"

namespace fopid::cli {

std::optional<FrequencySpecs> frequency_specs_of(const TuneCommand& command) {
  const std::vector<CLI::Option*>& o = command.spec_options;  // crossover, phase margin, flat, noise, disturbance
  if (o[0]->count() == 0) {
    for (std::size_t i = 1; i < o.size(); ++i) {
      if (o[i]->count() > 0) throw InputError(o[i]->get_name() + ": a specification at the crossover; give --crossover too");
    }
    return std::nullopt;
  }
  if (o[1]->count() == 0) {
    throw InputError("--crossover = " + o[0]->as<std::string>() + ": needs --phase-margin (the phase margin at it, degrees)");
  }
  if (command.max_sensitivity_option->count() > 0) {
    throw InputError("--max-sensitivity: not used with --crossover (the specifications are the objective; bound Ms "
                     "with --disturbance-rejection instead)");
  }
  FrequencySpecs specs;
  specs.crossover_rad_s = command.crossover_rad_s;
  specs.phase_margin_deg = command.spec_phase_margin_deg;
  specs.flat_phase = command.flat_phase;
  if (o[3]->count() > 0) specs.noise_rejection = parse_frequency_bound(command.noise_rejection, "--noise-rejection");
  if (o[4]->count() > 0) {
    specs.disturbance_rejection = parse_frequency_bound(command.disturbance_rejection, "--disturbance-rejection");
  }
  specs.validate();
  return specs;
}

}  // namespace fopid::cli
