#include "fopid/outputs/deployability_report.hpp"

#include <algorithm>
#include <vector>

#include "fopid/outputs/result_status.hpp"
#include "outputs/wording.hpp"

namespace fopid {

namespace {

std::string value_text(const DeploymentCheck& c) {
  if (!c.value) return "none";
  return format_number("%.4g", *c.value) + (c.unit.empty() ? "" : " " + c.unit);
}

std::string rule_text(const DeploymentCheck& c) {
  return std::string(c.at_most ? "at most " : "at least ") + format_number("%.4g", c.limit) +
         (c.unit.empty() ? "" : " " + c.unit);
}

std::string headline(const Deployability& v, const std::string& subject) {
  const std::size_t failed = v.failed();
  const std::string total = std::to_string(v.checks.size());
  return "Deployability of " + subject + ": " +
         (v.deployable ? "DEPLOYABLE, every one of " + total + " checks passes"
                       : "NOT DEPLOYABLE, " + std::to_string(failed) + " of " + total + " checks fail");
}

// The failed checks first, then the passed ones, each in its own order.
std::vector<const DeploymentCheck*> failed_first(const Deployability& v) {
  std::vector<const DeploymentCheck*> out;
  for (const DeploymentCheck& c : v.checks) {
    if (!c.ok) out.push_back(&c);
  }
  for (const DeploymentCheck& c : v.checks) {
    if (c.ok) out.push_back(&c);
  }
  return out;
}

// "not deployable, 8 of 19 checks fail: inside the box, discrete phase margin, ..."
std::string brief(const Deployability& v) {
  if (v.deployable) return "deployable, every one of " + std::to_string(v.checks.size()) + " checks passes";
  std::string names;
  for (const DeploymentCheck& c : v.checks) {
    if (!c.ok) names += (names.empty() ? "" : ", ") + c.name;
  }
  return "not deployable, " + std::to_string(v.failed()) + " of " + std::to_string(v.checks.size()) +
         " checks fail: " + names;
}

std::string law_text(const ControllerSettings& law) {
  return law.structure == ControlStructure::offset_point ? "offset point" : "the paper's law";
}

// The lines of result_verdict_text / _markdown besides the optimum's verdict: one a gain set.
std::vector<std::string> other_verdicts(const ResultFile& r) {
  std::vector<std::string> out;
  for (const ResultRun& run : r.runs) {
    const bool optimum = run.optimizer == r.optimal_optimizer && run.best_cost == r.optimal_cost;
    if (optimum || !run.deployability) continue;
    out.push_back(run.optimizer + " optimum: " + brief(*run.deployability));
  }
  if (!r.robust) return out;
  for (const ResultGainSet& g : r.robust->gain_sets) {
    if (!g.deployability) continue;
    const bool a_run = std::any_of(r.runs.begin(), r.runs.end(),
                                   [&](const ResultRun& run) { return g.label == run.optimizer + " optimum"; });
    if (a_run) continue;
    out.push_back(g.label + " (" + law_text(g.controller) + ", held out): " + brief(*g.deployability));
  }
  return out;
}

// The verdict a result records, or for a complete result written before the verdict existed, the
// verdict with the default thresholds from what the file records (its optimum, box, settings and
// held-out score). None for an interrupted result.
std::optional<Deployability> verdict_of(const ResultFile& r) {
  if (r.deployability) return r.deployability;
  if (result_interrupted(r)) return std::nullopt;
  std::optional<HeldOutScore> held_out;
  std::optional<UncertaintySet> uncertainty;
  if (r.robust) {
    uncertainty = r.robust->uncertainty;
    for (const ResultGainSet& g : r.robust->gain_sets) {
      if (g.label == r.optimal_optimizer + " optimum") {
        held_out = HeldOutScore{r.robust->validation_draws, g.summary.worst, g.diverged_fraction};
      }
    }
  }
  return judge_deployability({r.scenarios, r.options, r.optimal, r.bounds, uncertainty, held_out}, {});
}

bool constrained_without_feasible_point(const ResultFile& r) {
  return !r.runs.empty() && std::all_of(r.runs.begin(), r.runs.end(),
                                        [](const ResultRun& run) { return run.constraints_met == false; });
}

}  // namespace

std::string result_verdict_text(const ResultFile& r, bool hint) {
  std::string out;
  if (constrained_without_feasible_point(r)) {
    out += "No feasible point found: no run met the constraints, so there is no optimum (Table 1's rows are the "
           "least infeasible points).\n";
  }
  const std::optional<Deployability> verdict = verdict_of(r);
  if (!verdict) {
    return out + "No deployability verdict: the job was interrupted (the best point of a search cut short is not "
                 "judged).\n";
  }
  out += deployability_text(*verdict, "the optimum (" + r.optimal_optimizer + ")");
  for (const std::string& line : other_verdicts(r)) out += "  " + line + "\n";
  if (hint && !verdict->deployable) out += deployable_hint();
  return out;
}

std::string result_verdict_markdown(const ResultFile& r, bool hint) {
  std::string out;
  if (constrained_without_feasible_point(r)) {
    out += "**No feasible point found**: no run met the constraints, so there is no optimum (Table 1's rows are "
           "the least infeasible points).\n\n";
  }
  const std::optional<Deployability> verdict = verdict_of(r);
  if (!verdict) {
    return out + "No deployability verdict: the job was interrupted (the best point of a search cut short is not "
                 "judged).\n";
  }
  out += deployability_markdown(*verdict, "the optimum (" + r.optimal_optimizer + ")");
  const std::vector<std::string> others = other_verdicts(r);
  if (!others.empty()) out += "\n";
  for (const std::string& line : others) out += "- " + line + "\n";
  if (hint && !verdict->deployable) out += "\n" + deployable_hint();
  return out;
}

std::string deployability_text(const Deployability& v, const std::string& subject) {
  std::string out = headline(v, subject) + " (docs/deploying.md)\n";
  for (const DeploymentCheck* c : failed_first(v)) {
    out += std::string(c->ok ? "  ok    " : "  FAIL  ") + c->name + ": " + value_text(*c) + " (" + rule_text(*c) +
           "): " + c->detail + "\n";
  }
  return out;
}

std::string deployability_markdown(const Deployability& v, const std::string& subject) {
  std::string out = "**" + headline(v, subject) + ".**\n\n| check | value | rule | result | finding |\n|---|---|---|---|---|\n";
  for (const DeploymentCheck* c : failed_first(v)) {
    out += "| " + c->name + " | " + value_text(*c) + " | " + rule_text(*c) + " | " + (c->ok ? "pass" : "**fail**") +
           " | " + c->detail + " |\n";
  }
  return out;
}

std::string deployable_hint() {
  return "To tune gains that pass every check: add --deployable (the offset-point law, the default uncertainty "
         "set, these checks as constraints; docs/deploying.md).\n";
}

std::string infeasible_text(const std::string& optimizer, double violation) {
  return "No feasible point found: every point " + optimizer +
         " evaluated breaks a constraint; its row is the least infeasible one (violation " +
         format_number("%.4g", violation) + "), not an optimum.";
}

}  // namespace fopid
