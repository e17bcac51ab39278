#include "fopid/outputs/table1.hpp"

#include <algorithm>
#include <vector>

#include "fopid/outputs/deployability_report.hpp"
#include "fopid/outputs/result_status.hpp"
#include "outputs/wording.hpp"

namespace fopid {

namespace {

// Per row, whether its gains diverge on some scenario: every row's gains in one lock-step batch
// per scenario.
std::vector<bool> rows_diverging(const ResultFile& r, const std::vector<Gains>& gains) {
  std::vector<bool> diverges(gains.size(), false);
  std::vector<SimResult> results(gains.size());
  for (const Scenario& s : r.scenarios) {
    simulate_batch(CompiledScenario(s), gains, r.options, results);
    for (std::size_t i = 0; i < gains.size(); ++i) diverges[i] = diverges[i] || results[i].metrics.diverged;
  }
  return diverges;
}

std::string row(const std::string& label, const Gains& g, const std::string& cost) {
  return "| " + label + " | " + six_digits(g.Kp) + " | " + six_digits(g.Ki) + " | " + six_digits(g.Kd) +
         " | " + six_digits(g.a) + " | " + six_digits(g.b) + " | " + cost + " |\n";
}

}  // namespace

std::string table1_markdown(const ResultFile& r) {
  std::vector<Gains> gains = {r.initial};
  for (const ResultRun& run : r.runs) gains.push_back(run.best_gains);
  gains.push_back(r.paper);
  const std::vector<bool> diverges = rows_diverging(r, gains);
  auto cost = [&](double value, std::size_t row_index, bool bold) {
    const std::string number = bold ? "**" + six_digits(value) + "**" : six_digits(value);
    return number + (diverges[row_index] ? " (diverges)" : "");
  };

  // A robust result's costs are its objective: the risk measure over the training draws.
  const std::string robust =
      r.robust ? "; " + r.robust->risk.to_string() + " over " + std::to_string(r.robust->samples) + " draws"
               : "";
  std::string out = "| Parameter | Kp | Ki | Kd | a | b | cost (" + upper(to_string(r.options.criterion)) + ", " +
                    count_of(r.scenarios.size(), "scenario") + robust + ") |\n|---|---|---|---|---|---|---|\n";
  out += row("Initial value", r.initial, cost(r.initial_cost, 0, false));
  std::string notes;
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const ResultRun& run = r.runs[i];
    const bool best = run.optimizer == r.optimal_optimizer && run.best_cost == r.optimal_cost;
    // A constrained run whose best point breaks a constraint found no feasible point: its row is
    // the least infeasible point, and its cost the penalised one (stability_constraints.hpp).
    const bool infeasible = run.constraints_met == false;
    const std::string label = run_interrupted(run)
                                  ? "Best so far (" + run.optimizer + "), " + run_stop_text(run, r.budget)
                              : infeasible ? "No feasible point found (" + run.optimizer + ")"
                                           : "Optimal value (" + run.optimizer + ")";
    out += row(label, run.best_gains, cost(run.best_cost, i + 1, best) + (infeasible ? " (infeasible)" : ""));
    if (infeasible) notes += infeasible_text(run.optimizer, run.constraints_violation) + "\n";
  }
  out += row("Paper's optimum", r.paper, cost(r.paper_cost, gains.size() - 1, false));
  const std::string note = interruption_text(r);
  if (!note.empty()) out += "\n" + note + "\n";
  if (!notes.empty()) out += "\n" + notes;
  return out;
}

}  // namespace fopid
