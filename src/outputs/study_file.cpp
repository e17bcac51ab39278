#include "fopid/outputs/study_file.hpp"

#include <array>

#include "fopid/outputs/study_json.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/model/siso_plant.hpp"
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

namespace {

// A point by the parameter names of the study's controller: the robot's (Kp, Ki, Kd, a, b), or
// a plant controller form's.
nlohmann::json point_json(const StudyJob& job, const ParameterVector& point) {
  if (!job.plant) return gains_to_json(Gains::from_vector(point));
  const auto& names = siso_parameter_names(job.plant->options.controller.form);
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < kParameterCount; ++i) j[std::string(names[i])] = point[i];
  return j;
}

// The study's plant block: the plant, each task's grid, the controller, the constraints.
nlohmann::json plant_study_json(const PlantStudy& plant) {
  nlohmann::json tasks = nlohmann::json::object();
  for (const SisoScenario& s : plant.scenarios) {
    tasks[std::string(to_string(s.task))] = {{"horizon_s", s.timing.horizon_s()},
                                             {"sample_time_s", s.timing.sample_time_s},
                                             {"steps", s.timing.steps},
                                             {"delay_steps", s.delay_steps()}};
  }
  const SisoControllerSpec& controller = plant.options.controller;
  const PlantConstraints& c = plant.constraints;
  return {{"plant", siso_plant_to_json(plant.scenarios.front().plant)},
          {"tasks", tasks},
          {"controller",
           {{"form", std::string(to_string(controller.form))},
            {"derivative_filter_s",
             controller.derivative_filter_s ? nlohmann::json(*controller.derivative_filter_s) : nlohmann::json()}}},
          {"error_cap", plant.options.error_cap},
          {"fix", plant.fixed},
          {"max_sensitivity", c.max_sensitivity ? nlohmann::json(*c.max_sensitivity) : nlohmann::json()},
          {"require_stable", c.require_stable},
          {"min_phase_margin_deg", c.min_phase_margin_deg ? nlohmann::json(*c.min_phase_margin_deg) : nlohmann::json()}};
}

}  // namespace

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
                    {"best_point", point_json(job, r.result.best_point)},
                    {"evaluations", r.result.evaluations},
                    {"budget", r.spec.run.budget},
                    {"stop_reason", std::string(to_string(r.result.stop_reason))},
                    {"history", history}});
  }
  nlohmann::json robust = nullptr;
  if (job.plant && job.plant->robust) {
    robust = job.plant->robust->to_json();
  } else if (!job.plant && job.robust) {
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
  if (job.plant) {
    // The robot's keys keep their meaning: the tasks as the scenarios, the plant's options as
    // the settings, the box in the form's names; the plant and its loop in "plant".
    nlohmann::json ids = nlohmann::json::array();
    for (const SisoScenario& s : job.plant->scenarios) ids.push_back(std::string(to_string(s.task)));
    j["scenarios"] = ids;
    j["criterion"] = std::string(to_string(job.plant->options.criterion));
    j["fractional"] = nullptr;
    j["settings"] = nullptr;
    j["scenario_definitions"] = nullptr;
    j["bounds"] = nlohmann::json::object();
    const auto& names = siso_parameter_names(job.plant->options.controller.form);
    for (std::size_t i = 0; i < kParameterCount; ++i) j["bounds"][std::string(names[i])] = {job.bounds.lower[i], job.bounds.upper[i]};
    if (job.run.initial) j["initial"] = point_json(job, *job.run.initial);
    j["plant"] = plant_study_json(*job.plant);
  }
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
  // A plant study's points are in its controller form's names.
  std::optional<std::array<std::string, kParameterCount>> names;
  if (j.contains("plant")) {
    const SisoControllerForm form = siso_controller_form_from_string(
        top.object("plant").object("controller").string("form"), source + ": plant.controller.form");
    names.emplace();
    for (std::size_t i = 0; i < kParameterCount; ++i) (*names)[i] = std::string(siso_parameter_names(form)[i]);
  }
  for (const ObjectReader& r : top.object_array("runs")) {
    StudyRun run;
    run.optimizer = r.string("group");
    run.seed = r.unsigned_integer("seed", UINT64_MAX);
    run.best_cost = r.number("best_cost", NumberRule::any());
    if (names) {
      const ObjectReader point = r.object("best_point");
      for (std::size_t i = 0; i < kParameterCount; ++i) run.best_point[i] = point.number(std::string((*names)[i]), NumberRule::any());
      point.finish();
    } else {
      run.best_point = gains_from_json(r.field("best_point"), r.where("best_point")).to_vector();
    }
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
