#include "fopid/tuning/optimizer_registry.hpp"

#include "fopid/support/errors.hpp"
#include "fopid/tuning/optimizers/ea.hpp"
#include "fopid/tuning/optimizers/nlopt.hpp"
#include "fopid/tuning/optimizers/pagmo.hpp"
#include "fopid/tuning/optimizers/random_search.hpp"

namespace fopid {

const std::vector<std::string>& classic_optimizer_names() {
  static const std::vector<std::string> names = {"ea", "crs2", "isres", "esch"};
  return names;
}

const std::vector<std::string>& optimizer_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out = classic_optimizer_names();
    for (const char* local : {"neldermead", "sbplx"}) out.emplace_back(local);
    for (const std::string& name : pagmo_optimizer_names()) out.push_back(name);
    out.emplace_back("random");
    return out;
  }();
  return names;
}

std::unique_ptr<Optimizer> make_optimizer(std::string_view name, const std::string& where) {
  if (name == "ea") return std::make_unique<EvolutionaryOptimizer>();
  if (name == "crs2") return std::make_unique<NloptOptimizer>(NloptAlgorithm::crs2);
  if (name == "isres") return std::make_unique<NloptOptimizer>(NloptAlgorithm::isres);
  if (name == "esch") return std::make_unique<NloptOptimizer>(NloptAlgorithm::esch);
  if (name == "neldermead") return std::make_unique<NloptOptimizer>(NloptAlgorithm::neldermead);
  if (name == "sbplx") return std::make_unique<NloptOptimizer>(NloptAlgorithm::sbplx);
  if (name == "random") return std::make_unique<RandomSearch>();
  constexpr PagmoAlgorithm kPagmo[] = {PagmoAlgorithm::cmaes, PagmoAlgorithm::xnes,
                                       PagmoAlgorithm::pso,   PagmoAlgorithm::sade,
                                       PagmoAlgorithm::de1220, PagmoAlgorithm::gaco,
                                       PagmoAlgorithm::nsga2};
  for (const PagmoAlgorithm algorithm : kPagmo) {
    auto optimizer = std::make_unique<PagmoOptimizer>(algorithm);
    if (optimizer->name() == name) return optimizer;
  }
  std::string expected;
  for (const std::string& valid : optimizer_names()) {
    expected += (expected.empty() ? "" : ", ") + valid;
  }
  throw InputError(where + " = \"" + std::string(name) +
                   "\": unknown optimiser (expected one of: " + expected + ")");
}

std::vector<std::unique_ptr<Optimizer>> make_optimizers(const std::vector<std::string>& names,
                                                        const std::string& where) {
  std::vector<std::unique_ptr<Optimizer>> made;
  for (std::size_t i = 0; i < names.size(); ++i) {
    made.push_back(make_optimizer(names[i], where));
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) {
        throw InputError(where + ": \"" + names[i] + "\" is given twice (its second run, on the same seed, "
                         "would repeat the first)");
      }
    }
  }
  return made;
}

}  // namespace fopid
