// --uncertainty (every command that simulates) and the flags of the robust objective.
#include "commands.hpp"
#include "flag_checks.hpp"

#include "fopid/sim/risk.hpp"
#include "fopid/support/errors.hpp"

namespace fopid::cli {

std::optional<UncertaintySet> ModelFlags::uncertainty_set(const std::vector<Scenario>& selected) const {
  if (uncertainty.empty() || uncertainty == "none") return std::nullopt;
  UncertaintySet set = resolve_uncertainty(uncertainty, "--uncertainty");
  set.check_for_run(selected);
  return set;
}

void ModelFlags::refuse_uncertainty(const std::string& why) const {
  if (!uncertainty.empty() && uncertainty != "none") throw InputError("--uncertainty = \"" + uncertainty + "\": " + why);
}

void RobustFlags::add_to(CLI::App& command, bool validation, bool with_draw_seed) {
  options.push_back(command
                        .add_option("--samples", samples,
                                    "training draws per candidate (with --uncertainty; every candidate "
                                    "is scored on the same draws)")
                        ->check(whole_number_of<std::int64_t>())
                        ->capture_default_str());
  options.push_back(command
                        .add_option("--risk", risk,
                                    "what is minimised over a candidate's draw costs: mean, cvar:Q (the "
                                    "mean of the worst (1-Q) share) or worst (with --uncertainty)")
                        ->capture_default_str());
  if (with_draw_seed) {
    draw_seed_option = command
                           .add_option("--draw-seed", draw_seed,
                                       "seed of the training (and validation) draws, in [0, 2^64 - 1] "
                                       "(with --uncertainty; default: tune's --seed, study's --seed-base)")
                           ->check(unsigned_whole_number());
    options.push_back(draw_seed_option);
  }
  if (!validation) return;
  options.push_back(command
                        .add_option("--validate", validate,
                                    "held-out draws that score the paper's gains, the initial point, "
                                    "every optimum and --validate-gains after tuning (0: none; with "
                                    "--uncertainty)")
                        ->check(whole_number_of<std::int64_t>())
                        ->capture_default_str());
  options.push_back(command
                        .add_option("--validate-gains", validate_gains,
                                    "also validate these gains: a result file of tune (its "
                                    "table1.optimal) or a gains file; repeatable (with --uncertainty)")
                        ->check(not_empty()));
}

const CLI::Option* RobustFlags::options_given(const std::string& name) const {
  for (const CLI::Option* option : options) {
    if (option->get_name() == name && option->count() > 0) return option;
  }
  return nullptr;
}

std::optional<RobustSettings> RobustFlags::settings(const std::optional<UncertaintySet>& set) const {
  if (!set) {
    for (const CLI::Option* option : options) {
      if (option->count() > 0) {
        throw InputError(option->get_name() + " = \"" + option->as<std::string>() +
                         "\": only used with --uncertainty (robust tuning); give --uncertainty too, "
                         "or leave it out");
      }
    }
    return std::nullopt;
  }
  RobustSettings settings;
  settings.uncertainty = *set;
  settings.samples = samples;
  settings.risk = parse_risk(risk, "--risk");
  settings.validation_draws = validate;
  if (draw_seed_option != nullptr && draw_seed_option->count() > 0) settings.draw_seed = draw_seed;
  settings.validate();
  return settings;
}

}  // namespace fopid::cli
