#include "fopid/outputs/robust_figures.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "fopid/engine/draw_set.hpp"
#include "fopid/sim/drawn_scenario.hpp"
#include "fopid/tuning/tuning_problem.hpp"

namespace fopid {

bool has_robust_figures(const ResultFile& result) {
  return result.robust.has_value() && result.robust->validation_draws > 0 && !result.robust->gain_sets.empty();
}

std::vector<std::string> robust_figure_names() { return {"heldout_ecdf", "worst_draw_path", "worst_draw_errors"}; }

std::optional<RobustFigureData> robust_figure_data(const ResultFile& result, int threads,
                                                   const std::atomic<bool>* stop) {
  if (!has_robust_figures(result)) throw std::logic_error("robust_figure_data: not a validated robust result");
  const ResultRobust& robust = *result.robust;
  std::vector<LabelledGains> sets;
  RobustFigureData data;
  bool found_robust = false;
  bool found_given = false;
  for (std::size_t i = 0; i < robust.gain_sets.size(); ++i) {
    const ResultGainSet& g = robust.gain_sets[i];
    sets.push_back({g.label, g.gains});
    if (!found_robust && g.gains == result.optimal && g.label.ends_with(" optimum")) {
      data.robust_set = i;
      found_robust = true;
    }
    // The sets after the job's own (paper, initial, the optima) are --validate-gains files.
    const bool own = g.label == "paper (Table 1)" || g.label == "initial" || g.label.ends_with(" optimum");
    if (!found_given && !own) {
      data.nominal_set = i;
      found_given = true;
    }
  }
  if (!found_given) data.nominal_set = 0;  // the paper's gains come first
  const TuningProblem problem(result.scenarios, result.options, threads, robust.uncertainty);
  const auto draws = static_cast<std::size_t>(robust.validation_draws);
  const ValidationProgress go_on = [stop](std::size_t, std::size_t) { return stop == nullptr || !stop->load(); };
  data.validation = validate_gain_sets(problem, robust.draw_seed, draws, sets, go_on);
  if (data.validation.front().costs.size() < draws) return std::nullopt;
  data.worst_draw = data.validation[data.robust_set].worst_draw;
  const DrawSet draw(problem.scenarios(), robust.uncertainty, robust.draw_seed, DrawStream::validation, data.worst_draw, 1);
  SimOptions options = result.options;
  options.record_trace = true;
  double highest = -1.0;
  for (std::size_t s = 0; s < problem.scenarios().size(); ++s) {
    SimResult run = simulate(problem.scenarios()[s], data.validation[data.robust_set].gains, draw.at(0, s), options);
    if (run.cost > highest) {
      highest = run.cost;
      data.scenario = s;
      data.robust_run = std::move(run);
    }
  }
  data.nominal_run = simulate(problem.scenarios()[data.scenario], data.validation[data.nominal_set].gains,
                              draw.at(0, data.scenario), options);
  return data;
}

std::string ecdf_csv(const std::vector<double>& costs) {
  std::vector<double> sorted = costs;
  std::sort(sorted.begin(), sorted.end());
  std::string out = "cost,probability\n";
  char line[64];
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    std::snprintf(line, sizeof line, "%.17g,%.17g\n", sorted[i],
                  static_cast<double>(i + 1) / static_cast<double>(sorted.size()));
    out += line;
  }
  return out;
}

}  // namespace fopid
