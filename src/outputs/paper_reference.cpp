#include "outputs/paper_reference.hpp"

#include <algorithm>
#include <map>
#include <string>

namespace fopid {

bool is_paper_scenario(const Scenario& scenario) {
  const std::vector<std::string>& ids = paper_scenario_ids();
  if (std::find(ids.begin(), ids.end(), scenario.id) == ids.end()) return false;
  Scenario paper = builtin_scenario(scenario.id);
  paper.robot.tau_max_N_m = scenario.robot.tau_max_N_m;
  paper.substeps = scenario.substeps;
  return paper == scenario;
}

std::optional<PaperFigureNumbers> paper_figures_of(const Scenario& scenario) {
  static const std::map<std::string, PaperFigureNumbers> figures = {
      {"circle", {7, 8}}, {"s_shape", {9, 10}}, {"lemniscate", {11, 12}}, {"line", {13, 14}},
      {"line_disturbed", {15, 16}}};
  if (!is_paper_scenario(scenario)) return std::nullopt;
  const auto found = figures.find(scenario.id);
  if (found == figures.end()) return std::nullopt;
  return found->second;
}

}  // namespace fopid
