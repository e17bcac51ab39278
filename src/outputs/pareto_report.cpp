#include "outputs/pareto_report.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include "fopid/outputs/results.hpp"
#include "outputs/wording.hpp"

namespace fopid {

namespace {

// Points of the front in the table: both ends and this many in all, spread evenly over the
// indices (NSGA-II's crowding spreads the front evenly in its normalised objectives), and the knee.
constexpr std::size_t kTableRows = 7;

std::string g4(double v) { return format_number("%.4g", v); }

std::string gains_cell(const Gains& g) {
  return legend_number(g.Kp) + ", " + legend_number(g.Ki) + ", " + legend_number(g.Kd) + ", " +
         legend_number(g.a) + ", " + legend_number(g.b);
}

std::string percent(double fraction) { return format_number("%.3g", 100.0 * fraction) + " %"; }

std::vector<std::size_t> table_rows(std::size_t size, std::size_t knee) {
  std::vector<std::size_t> rows;
  const std::size_t count = std::min(size, kTableRows);
  for (std::size_t i = 0; i < count; ++i) rows.push_back(count == 1 ? 0 : i * (size - 1) / (count - 1));
  rows.push_back(knee);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

// Where a reference lies against the front: the front's best tracking for no more effort, and
// its least effort for no worse tracking.
std::string against_front(const ResultPareto& pareto, const ResultObjectivePoint& ref) {
  if (ref.diverged) return "diverges on some scenario: no working controller";
  const ResultObjectivePoint* same_effort = nullptr;  // best first objective with effort <= ref's
  const ResultObjectivePoint* same_tracking = nullptr;  // least effort with first objective <= ref's
  for (const ResultObjectivePoint& p : pareto.front) {
    if (p.objectives[1] <= ref.objectives[1] && same_effort == nullptr) same_effort = &p;
    if (p.objectives[0] <= ref.objectives[0]) same_tracking = &p;
  }
  const std::string crit = upper(pareto.objectives[0]);
  std::vector<std::string> parts;
  if (same_effort != nullptr && same_effort->objectives[0] < ref.objectives[0]) {
    parts.push_back(crit + " " + g4(same_effort->objectives[0]) + " (" +
                    percent(1.0 - same_effort->objectives[0] / ref.objectives[0]) + " less) for no more effort");
  }
  if (same_tracking != nullptr && same_tracking->objectives[1] < ref.objectives[1]) {
    parts.push_back("the same " + crit + " or less for effort " + g4(same_tracking->objectives[1]) + " (" +
                    percent(1.0 - same_tracking->objectives[1] / ref.objectives[1]) + " less)");
  }
  if (parts.empty()) return "not beaten by the front (no point of it is better on one objective without being worse on the other)";
  return "dominated: the front has " + list_text(parts);
}

}  // namespace

std::string front_search_text(const ResultFile& result) {
  if (result.runs.empty()) return result.optimal_optimizer;
  std::vector<std::string> seeds;
  for (std::size_t i = 0; i + 1 < result.runs.size(); ++i) seeds.push_back(result.runs[i].optimizer);
  const std::string& last = result.runs.back().optimizer;
  return seeds.empty() ? last : last + ", started from the best tracking of " + list_text(seeds);
}

std::string pareto_report_section(const ResultFile& result,
                                  const std::function<std::string(const std::string&, const std::string&)>& image) {
  if (!result.pareto) return "";
  const ResultPareto& pareto = *result.pareto;
  const std::string crit = upper(pareto.objectives[0]);
  std::string out = "### The tracking–effort trade-off: the Pareto front\n\n";
  out += "Tuned for two objectives at once by " + front_search_text(result) + ": the tracking cost (" + crit +
         " summed over x, y, θ and the scenarios, as in Table 1) and the control effort E = T0 Σ (τR² + τL²) "
         "summed over the scenarios (N²·m²·s, the applied wheel torques). Of the " +
         std::to_string(pareto.evaluated) + " candidates " + (result.runs.size() > 1 ? "the runs" : "the run") + " evaluated, " + std::to_string(pareto.diverged) +
         " diverged on some scenario and are left out; the front is the " +
         count_of(pareto.front.size(), "other candidate") +
         " that no evaluated candidate beats on one objective without losing on the other. Moving along it "
         "trades tracking error for torque: a controller off the front wastes one or the other. Table 1's "
         "optimum above is the front's best-" + crit + " end.\n\n";
  if (pareto.front.empty()) return out + "No candidate converged on every scenario: the front is empty.\n\n";

  const ResultObjectivePoint& best = pareto.front.front();
  const ResultObjectivePoint& cheapest = pareto.front.back();
  out += "The front runs from " + crit + " " + g4(best.objectives[0]) + " at effort " + g4(best.objectives[1]) +
         " down to effort " + g4(cheapest.objectives[1]) + " (" + percent(cheapest.objectives[1] / best.objectives[1]) +
         " of that) at " + crit + " " + g4(cheapest.objectives[0]) + ".";
  const ResultObjectivePoint* best_reference = nullptr;
  for (const ResultObjectivePoint& ref : pareto.references) {
    if (!ref.diverged && (best_reference == nullptr || ref.objectives[0] < best_reference->objectives[0])) {
      best_reference = &ref;
    }
  }
  if (best_reference != nullptr) {
    const double gap = best.objectives[0] / best_reference->objectives[0] - 1.0;
    out += " Its best " + crit + " is " + (gap >= 0 ? percent(gap) + " above" : percent(-gap) + " below") +
           " the lowest " + crit + " among the reference gains (" + best_reference->label + ", " +
           g4(best_reference->objectives[0]) + ").";
  }
  out += "\n\n";

  const std::size_t knee = pareto.knee.value_or(0);
  out += "| point | Kp, Ki, Kd, a, b | " + crit + " | effort E |\n|---|---|---|---|\n";
  for (const std::size_t i : table_rows(pareto.front.size(), knee)) {
    const ResultObjectivePoint& p = pareto.front[i];
    std::string name = std::to_string(i + 1) + " of " + std::to_string(pareto.front.size());
    if (i == 0) name += ", best " + crit;
    if (i + 1 == pareto.front.size()) name += ", least effort";
    if (i == knee) name = "**" + name + ", knee**";
    out += "| " + name + " | " + gains_cell(p.gains) + " | " + g4(p.objectives[0]) + " | " + g4(p.objectives[1]) + " |\n";
  }
  const ResultObjectivePoint& k = pareto.front[knee];
  out += "\nThe knee is " + std::string(kKneeDefinition) + " (distance " + g4(pareto.knee_distance) +
         " there): the controller where the trade-off turns, beyond which more torque buys little tracking and "
         "less torque costs much. It tracks with " + crit + " " + g4(k.objectives[0]) + " (" +
         percent(k.objectives[0] / best.objectives[0] - 1.0) + " above the front's best) for " +
         percent(k.objectives[1] / best.objectives[1]) + " of the best-" + crit + " end's effort.\n\n";

  if (!pareto.references.empty()) {
    out += "Other gains on the same problem, against the front:\n\n| gain set | Kp, Ki, Kd, a, b | " + crit +
           " | effort E | against the front |\n|---|---|---|---|---|\n";
    for (const ResultObjectivePoint& ref : pareto.references) {
      out += "| " + ref.label + " | " + gains_cell(ref.gains) + " | " + g4(ref.objectives[0]) + " | " +
             g4(ref.objectives[1]) + " | " + against_front(pareto, ref) + " |\n";
    }
    out += "\n";
  }
  if (!image) return out;  // a report without figures
  out += "The front (blue), its knee (circled) and the gains above as markers of their own:\n\n";
  out += image("pareto_front", "the tracking-effort Pareto front") + "\n\n";
  return out;
}

}  // namespace fopid
