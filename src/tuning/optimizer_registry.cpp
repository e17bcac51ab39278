#include "fopid/tuning/optimizer_registry.hpp"

#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizers/ea.hpp"
#include "fopid/tuning/optimizers/nlopt.hpp"

namespace fopid {

const std::vector<std::string>& optimizer_names() {
  static const std::vector<std::string> names = {"ea", "crs2", "isres", "esch"};
  return names;
}

std::unique_ptr<Optimizer> make_optimizer(std::string_view name, const std::string& where) {
  if (name == "ea") return std::make_unique<EvolutionaryOptimizer>();
  if (name == "crs2") return std::make_unique<NloptOptimizer>(NloptAlgorithm::crs2);
  if (name == "isres") return std::make_unique<NloptOptimizer>(NloptAlgorithm::isres);
  if (name == "esch") return std::make_unique<NloptOptimizer>(NloptAlgorithm::esch);
  std::string expected;
  for (const std::string& valid : optimizer_names()) {
    expected += (expected.empty() ? "" : ", ") + valid;
  }
  throw InputError(where + " = \"" + std::string(name) +
                   "\": unknown optimiser (expected one of: " + expected + ")");
}

}  // namespace fopid
