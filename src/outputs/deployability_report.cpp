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

}  // namespace

std::optional<Deployability> result_verdict(const ResultFile& r) {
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

namespace {

// The value of the check named `name` ("—" for none or a missing check).
std::string value_of(const Deployability& v, const std::string& name) {
  for (const DeploymentCheck& c : v.checks) {
    if (c.name == name) return c.value ? format_number("%.4g", *c.value) : "—";
  }
  return "—";
}

// The largest steady error over the scenarios ("diverges" if a run with the limit does).
std::string worst_steady_error(const Deployability& v) {
  double worst = 0.0;
  bool any = false, missing = false;
  for (const DeploymentCheck& c : v.checks) {
    if (c.name.rfind("steady error: ", 0) != 0) continue;
    any = true;
    if (!c.value) missing = true;
    worst = std::max(worst, c.value.value_or(0.0));
  }
  if (!any) return "—";
  return missing ? "diverges" : format_number("%.4g", worst);
}

// "4 of 5": the stable probes.
std::string stable_probes(const Deployability& v) {
  std::size_t probes = 0, stable = 0;
  for (const DeploymentCheck& c : v.checks) {
    if (c.name.rfind("long-horizon probe: ", 0) != 0) continue;
    ++probes;
    stable += c.ok ? 1 : 0;
  }
  return std::to_string(stable) + " of " + std::to_string(probes);
}

// A robust result's validated gain sets side by side: what the held-out draws and the verdict say
// of each.
std::string comparison_markdown(const ResultFile& r) {
  if (!r.robust || r.robust->gain_sets.empty()) return "";
  const std::string crit = upper(to_string(r.options.criterion));
  std::string out = "The validated gain sets side by side (held-out: " + std::to_string(r.robust->validation_draws) +
                    " draws; nominal: the nominal robot with the verdict's torque limit):\n\n| gain set | law | nominal " +
                    crit + " | held-out mean | CVaR90 | worst | diverged | discrete PM (°) | Ms | stable probes | "
                    "peak torque after settling (N·m) | largest steady error (m) | verdict |\n"
                    "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ResultGainSet& g : r.robust->gain_sets) {
    out += "| " + g.label + " | " + law_text(g.controller) + " | " +
           (g.deployability ? six_digits(g.deployability->nominal_cost) : std::string("—")) + " | " +
           six_digits(g.summary.mean) + " | " + six_digits(g.summary.cvar90) + " | " + six_digits(g.summary.worst) +
           " | " + format_number("%.3g", 100 * g.diverged_fraction) + " % | ";
    if (!g.deployability) {
      out += "— | — | — | — | — | not judged |\n";
      continue;
    }
    const Deployability& v = *g.deployability;
    out += value_of(v, "discrete phase margin") + " | " + value_of(v, "discrete Ms") + " | " + stable_probes(v) +
           " | " + value_of(v, "peak torque after settling") + " | " + worst_steady_error(v) + " | " +
           (v.deployable ? std::string("**deployable**")
                         : "not deployable (" + std::to_string(v.failed()) + " of " + std::to_string(v.checks.size()) +
                               " fail)") +
           " |\n";
  }
  return out;
}

bool constrained_without_feasible_point(const ResultFile& r) {
  return !r.runs.empty() && std::all_of(r.runs.begin(), r.runs.end(),
                                        [](const ResultRun& run) { return run.constraints_met == false; });
}

}  // namespace

std::string result_verdict_text(const ResultFile& r) {
  std::string out;
  if (constrained_without_feasible_point(r)) {
    out += "No feasible point found: no run met the constraints, so there is no optimum (Table 1's rows are the "
           "least infeasible points).\n";
  }
  const std::optional<Deployability> verdict = result_verdict(r);
  if (!verdict) {
    return out + "No deployability verdict: the job was interrupted (the best point of a search cut short is not "
                 "judged).\n";
  }
  out += deployability_text(*verdict, "the optimum (" + r.optimal_optimizer + ")");
  for (const std::string& line : other_verdicts(r)) out += "  " + line + "\n";
  // The held-out scores side by side on the terminal too: it is where the user looks first.
  const std::string comparison = comparison_markdown(r);
  if (!comparison.empty()) out += "\n" + comparison;
  return out;
}

std::string result_verdict_markdown(const ResultFile& r) {
  std::string out;
  if (constrained_without_feasible_point(r)) {
    out += "**No feasible point found**: no run met the constraints, so there is no optimum (Table 1's rows are "
           "the least infeasible points).\n\n";
  }
  const std::optional<Deployability> verdict = result_verdict(r);
  if (!verdict) {
    return out + "No deployability verdict: the job was interrupted (the best point of a search cut short is not "
                 "judged).\n";
  }
  out += deployability_markdown(*verdict, "the optimum (" + r.optimal_optimizer + ")");
  const std::vector<std::string> others = other_verdicts(r);
  if (!others.empty()) out += "\n";
  for (const std::string& line : others) out += "- " + line + "\n";
  const std::string comparison = comparison_markdown(r);
  if (!comparison.empty()) out += "\n" + comparison;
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

std::string infeasible_text(const std::string& optimizer, double violation) {
  return "No feasible point found: every point " + optimizer +
         " evaluated breaks a constraint; its row is the least infeasible one (violation " +
         format_number("%.4g", violation) + "), not an optimum.";
}

}  // namespace fopid
