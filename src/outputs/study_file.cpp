#include "fopid/outputs/study_file.hpp"

#include "fopid/outputs/study_json.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#include "outputs/problem_json.hpp"
#include "support/json_reader.hpp"

namespace fopid {

StudyOptions study_options(const StudyJob& job, std::optional<double> best_known) {
  StudyOptions options;
  options.best_known = best_known;
  options.bootstrap_seed = job.seed_base;
  options.reference = study_reference(job);
  return options;
}

nlohmann::json study_file_json(const StudyJob& job, const StudyOutcome& outcome,
                               const StudyStatistics& statistics, const std::string& command,
                               double wall_seconds) {
  nlohmann::json variants = nlohmann::json::array();
  for (const StudyVariant& v : job.variants) variants.push_back({{"name", v.name}, {"fixed", v.fixed.to_json()}});
  nlohmann::json runs = nlohmann::json::array();
  for (const StudyRunOutcome& r : outcome.runs) {
    nlohmann::json history = nlohmann::json::array();
    for (const HistoryEntry& h : r.result.history) {
      history.push_back({{"evaluation", h.evaluation}, {"best_cost", h.best_cost}});
    }
    runs.push_back({{"optimizer", r.spec.optimizer},
                    {"variant", r.spec.variant.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.spec.variant)},
                    {"group", r.spec.group},
                    {"seed", r.spec.seed},
                    {"best_cost", r.result.best_cost},
                    {"best_point", gains_to_json(Gains::from_vector(r.result.best_point))},
                    {"evaluations", r.result.evaluations},
                    {"budget", r.spec.run.budget},
                    {"stop_reason", std::string(to_string(r.result.stop_reason))},
                    {"history", history}});
  }
  nlohmann::json robust = nullptr;
  if (job.robust) {
    robust = job.robust->objective_json();
    robust["draw_seed"] = job.draw_seed();
  }
  nlohmann::json j = {
      {"schema", kStudySchema},
      {"version", std::string(version())},
      {"command", command},
      {"threads", outcome.threads},
      {"ranks", outcome.ranks},
      {"parallel_runs", outcome.parallel_runs},
      {"threads_per_run", outcome.threads_per_run},
      {"wall_seconds", wall_seconds},
      {"scenarios", scenario_ids_json(job.scenarios)},
      {"criterion", std::string(to_string(job.simulation.criterion))},
      {"fractional", std::string(to_string(job.simulation.fractional.method))},
      {"settings", job.simulation.to_json()},
      {"bounds", bounds_json(job.bounds)},
      {"fixed", job.fixed.to_json()},
      {"variants", variants},
      {"optimizers", job.optimizers},
      {"budget", job.run.budget},
      {"seed_base", job.seed_base},
      {"seeds", job.seeds},
      {"population", job.run.population > 0 ? nlohmann::json(job.run.population) : nullptr},
      {"initial", job.run.initial ? gains_to_json(Gains::from_vector(*job.run.initial)) : nlohmann::json(nullptr)},
      {"robust", robust},
      {"interrupted", outcome.interrupted},
      {"planned_runs", outcome.planned_runs},
      {"runs", runs},
      {"scenario_definitions", scenario_definitions_json(job.scenarios)}};
  const nlohmann::json statistics_json = study_statistics_json(statistics);
  for (const auto& [key, value] : statistics_json.items()) j[key] = value;
  return j;
}

bool is_study_json(const nlohmann::json& j) {
  return j.is_object() && j.contains("schema") && j["schema"].is_string() &&
         j["schema"].get<std::string>().rfind("fopid-tune/study/", 0) == 0;
}

StudyFile study_file_from_json(const nlohmann::json& j, const std::string& source) {
  const ObjectReader top(j, source, "");
  const std::string schema = top.string("schema");
  if (schema != kStudySchema && schema != kStudySchemaV1) {
    top.fail("schema", "= \"" + schema + "\": expected \"" + std::string(kStudySchema) + "\" or \"" +
                           kStudySchemaV1 + "\"");
  }
  StudyFile file;
  file.source = source;
  file.command = top.string("command");
  if (schema == kStudySchema && !top.field("robust").is_null()) {
    const ObjectReader robust = top.object("robust");
    file.robust = StudyFileRobust{robust.integer("samples", 1, INT64_MAX), robust.string("risk"),
                                  robust.unsigned_integer("draw_seed", UINT64_MAX)};
  }
  const nlohmann::json& interrupted = top.field("interrupted");
  if (!interrupted.is_boolean()) top.fail("interrupted", "must be true or false");
  file.interrupted = interrupted.get<bool>();
  const nlohmann::json& given = top.field("best_known_given");
  if (!given.is_boolean()) top.fail("best_known_given", "must be true or false");
  if (given.get<bool>()) file.options.best_known = top.number("best_known", NumberRule::any());
  const ObjectReader bootstrap = top.object("bootstrap");
  file.options.bootstrap_resamples = static_cast<int>(bootstrap.integer("resamples", 1, 1'000'000));
  file.options.bootstrap_seed = bootstrap.unsigned_integer("seed", UINT64_MAX);
  file.options.reference = top.object("rank_sum").string("reference");
  for (const ObjectReader& r : top.object_array("runs")) {
    StudyRun run;
    run.optimizer = r.string("group");
    run.seed = r.unsigned_integer("seed", UINT64_MAX);
    run.best_cost = r.number("best_cost", NumberRule::any());
    run.best_point = gains_from_json(r.field("best_point"), r.where("best_point")).to_vector();
    run.evaluations = r.integer("evaluations", 1, INT64_MAX);
    run.budget = r.integer("budget", 1, INT64_MAX);
    for (const ObjectReader& h : r.object_array("history")) {
      run.history.push_back({h.integer("evaluation", 1, INT64_MAX), h.number("best_cost", NumberRule::any())});
    }
    file.runs.push_back(std::move(run));
  }
  validate_study_runs(file.runs, source);
  return file;
}

StudyStatistics statistics_of(const StudyFile& file) {
  return compute_study_statistics(file.runs, file.options, file.source);
}

}  // namespace fopid
