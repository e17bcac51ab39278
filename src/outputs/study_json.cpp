#include "fopid/outputs/study_json.hpp"

namespace fopid {

namespace {

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json ert_json(const std::vector<ErtEntry>& entries) {
  nlohmann::json out = nlohmann::json::array();
  for (const ErtEntry& e : entries) {
    out.push_back({{"precision", e.precision},
                   {"cost", e.target},
                   {"ert", optional_number(e.ert)},
                   {"ci95", {optional_number(e.ci_low), optional_number(e.ci_high)}},
                   {"successes", e.successes},
                   {"runs", e.runs}});
  }
  return out;
}

nlohmann::json fixed_budget_json(const std::vector<BudgetQuartiles>& entries) {
  nlohmann::json out = nlohmann::json::array();
  for (const BudgetQuartiles& q : entries) {
    out.push_back({{"budget", q.budget},
                   {"runs", q.runs},
                   {"q1", q.cost ? nlohmann::json(q.cost->q1) : nlohmann::json(nullptr)},
                   {"median", q.cost ? nlohmann::json(q.cost->median) : nlohmann::json(nullptr)},
                   {"q3", q.cost ? nlohmann::json(q.cost->q3) : nlohmann::json(nullptr)}});
  }
  return out;
}

}  // namespace

nlohmann::json study_run_json(const StudyRun& run) {
  nlohmann::json history = nlohmann::json::array();
  for (const StudyImprovement& h : run.history) {
    history.push_back({{"evaluation", h.evaluation}, {"best_cost", h.best_cost}});
  }
  return {{"optimizer", run.optimizer},
          {"seed", run.seed},
          {"best_cost", run.best_cost},
          {"best_point", gains_to_json(Gains::from_vector(run.best_point))},
          {"evaluations", run.evaluations},
          {"budget", run.budget},
          {"history", history}};
}

nlohmann::json study_statistics_json(const StudyStatistics& s) {
  nlohmann::json ert = nlohmann::json::object();
  nlohmann::json fixed_budget = nlohmann::json::object();
  nlohmann::json win_rate = nlohmann::json::object();
  nlohmann::json tests = nlohmann::json::object();
  for (std::size_t a = 0; a < s.optimizers.size(); ++a) {
    const OptimizerStatistics& o = s.optimizers[a];
    ert[o.optimizer] = ert_json(o.ert);
    fixed_budget[o.optimizer] = fixed_budget_json(o.fixed_budget);
    nlohmann::json row = nlohmann::json::object();
    for (std::size_t b = 0; b < s.optimizers.size(); ++b) row[s.optimizers[b].optimizer] = s.win_rate[a][b];
    win_rate[o.optimizer] = row;
    if (o.rank_sum) {
      tests[o.optimizer] = {{"u", o.rank_sum->u},
                            {"p", o.rank_sum->p_value},
                            {"method", o.rank_sum->exact ? "exact" : "normal"},
                            {"runs", o.runs},
                            {"reference_runs", o.reference_runs}};
    }
  }
  return {{"best_known", s.best_known},
          {"best_known_given", s.best_known_given},
          {"budget", s.budget},
          {"bootstrap",
           {{"resamples", s.bootstrap_resamples},
            {"seed", s.bootstrap_seed},
            {"generator", "counter_random"},
            {"interval", "percentile 2.5 %, 97.5 %"}}},
          {"ert", ert},
          {"fixed_budget", fixed_budget},
          {"win_rate", win_rate},
          {"rank_sum", {{"reference", s.reference}, {"tests", tests}}}};
}

}  // namespace fopid
