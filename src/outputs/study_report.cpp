#include "fopid/outputs/study_report.hpp"

#include "outputs/wording.hpp"

namespace fopid {

namespace {

std::string cost(double value) { return six_digits(value); }

// Whole evaluations from 100 on; a small ERT keeps its fraction (5.5).
std::string evaluations(double value) { return format_number(value >= 100.0 ? "%.0f" : "%.3g", value); }

// A table cell: a '|' in a name would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const std::string& c : cells) out += " " + c + " |";
  return out + "\n";
}

std::string rule(std::size_t columns) {
  std::string out = "|";
  for (std::size_t i = 0; i < columns; ++i) out += "---|";
  return out + "\n";
}

std::string ert_section(const StudyStatistics& s) {
  std::string out = "### Expected running time (ERT)\n\n";
  out +=
      "Evaluations to reach a cost ≤ best known × (1 + precision), as COCO counts them: the "
      "evaluations of every run until it reaches the target, or its whole run where it never "
      "does, divided by the runs that reach it. In brackets the 95 % percentile-bootstrap "
      "interval over runs (" +
      std::to_string(s.bootstrap_resamples) + " resamples, seed " + std::to_string(s.bootstrap_seed) +
      "; ∞: an unbounded end), then successes/runs; — without a success.\n\n";
  std::vector<std::string> head = {"optimiser"};
  for (double p : s.precisions) head.push_back("precision " + format_number("%g", p));
  out += row(head) + rule(head.size());
  for (const OptimizerStatistics& o : s.optimizers) {
    std::vector<std::string> cells = {cell(o.optimizer)};
    for (const ErtEntry& e : o.ert) {
      const std::string counts = std::to_string(e.successes) + "/" + std::to_string(e.runs);
      if (!e.ert) {
        cells.push_back("— " + counts);
        continue;
      }
      const std::string low = e.ci_low ? evaluations(*e.ci_low) : "∞";
      const std::string high = e.ci_high ? evaluations(*e.ci_high) : "∞";
      cells.push_back(evaluations(*e.ert) + " [" + low + ", " + high + "] " + counts);
    }
    out += row(cells);
  }
  return out;
}

std::string fixed_budget_section(const StudyStatistics& s) {
  std::string out = "### Best cost at fixed budgets\n\n";
  out +=
      "Median (first–third quartile, R type 7) over the runs of the best cost found within the "
      "first N evaluations.\n\n";
  std::vector<std::string> head = {"evaluations"};
  for (const OptimizerStatistics& o : s.optimizers) head.push_back(cell(o.optimizer));
  out += row(head) + rule(head.size());
  for (std::size_t k = 0; k < s.fixed_budgets.size(); ++k) {
    std::vector<std::string> cells = {std::to_string(s.fixed_budgets[k])};
    for (const OptimizerStatistics& o : s.optimizers) {
      const auto& q = o.fixed_budget[k].cost;
      cells.push_back(q ? cost(q->median) + " (" + cost(q->q1) + "–" + cost(q->q3) + ")" : "—");
    }
    out += row(cells);
  }
  return out;
}

std::string win_rate_section(const StudyStatistics& s) {
  std::string out = "### Win rate\n\n";
  out +=
      "W(row, column): the share of seed pairs (every run of the row's optimiser against every run "
      "of the column's) in which the row's final cost is lower; a tie counts half, so "
      "W(A, B) + W(B, A) = 1.\n\n";
  std::vector<std::string> head = {"row beats column"};
  for (const OptimizerStatistics& o : s.optimizers) head.push_back(cell(o.optimizer));
  out += row(head) + rule(head.size());
  for (std::size_t a = 0; a < s.optimizers.size(); ++a) {
    std::vector<std::string> cells = {"**" + cell(s.optimizers[a].optimizer) + "**"};
    for (std::size_t b = 0; b < s.optimizers.size(); ++b)
      cells.push_back(format_number("%.2f", s.win_rate[a][b]));
    out += row(cells);
  }
  return out;
}

std::string rank_sum_section(const StudyStatistics& s) {
  std::string out = "### Rank-sum test against " + cell(s.reference) + "\n\n";
  bool any = false;
  for (const OptimizerStatistics& o : s.optimizers) any = any || o.rank_sum.has_value();
  if (!any) {
    return out + "No test: the study has no run of " + cell(s.reference) + ", or only its runs.\n";
  }
  out += "Two-sided Wilcoxon rank-sum (Mann–Whitney U) test of the final costs against " + cell(s.reference) +
         "'s. U counts the pairs in which the optimiser's cost is higher (runs × " + cell(s.reference) +
         "'s runs / 2 when they cannot be told apart); exact without ties and with fewer than 50 runs "
         "each, otherwise the normal approximation with the tie and continuity corrections.\n\n";
  out += row({"optimiser", "runs", "U", "p", "method", "median final cost"}) + rule(6);
  for (const OptimizerStatistics& o : s.optimizers) {
    if (!o.rank_sum) continue;
    const auto& final_cost = o.fixed_budget.back().cost;
    out += row({cell(o.optimizer), std::to_string(o.runs) + " vs " + std::to_string(o.reference_runs),
                format_number("%g", o.rank_sum->u), format_number("%.3g", o.rank_sum->p_value),
                o.rank_sum->exact ? "exact" : "normal", final_cost ? cost(final_cost->median) : "—"});
  }
  return out;
}

}  // namespace

std::string study_report_markdown(const StudyStatistics& s) {
  std::string out = "## Optimiser study\n\n";
  out += "Best known cost " + cost(s.best_known) +
         (s.best_known_given ? " (given)" : " (the best final cost of the study)") + ", budget " +
         std::to_string(s.budget) + " evaluations; runs:";
  for (std::size_t i = 0; i < s.optimizers.size(); ++i) {
    out +=
        (i == 0 ? " " : ", ") + cell(s.optimizers[i].optimizer) + " " + std::to_string(s.optimizers[i].runs);
  }
  out += ".\n\n";
  out += ert_section(s) + "\n" + fixed_budget_section(s) + "\n" + win_rate_section(s) + "\n" +
         rank_sum_section(s);
  return out;
}

}  // namespace fopid
