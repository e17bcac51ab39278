#include "fopid/outputs/result_file.hpp"

#include <algorithm>
#include <limits>

#include "fopid/outputs/results.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/schema_v1.hpp"
#include "fopid/tuning/tracking_effort_problem.hpp"
#include "support/json_reader.hpp"

namespace fopid {

namespace {

Gains read_gains(const ObjectReader& parent, const std::string& key) {
  const ObjectReader reader = parent.object(key);
  ParameterVector p{};
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    p[i] = reader.number(std::string(kParameterNames[i]), NumberRule::any());
  }
  reader.finish();
  return Gains::from_vector(p);
}

constexpr long long kLargestCount = std::numeric_limits<long long>::max() / 2;

ResultRobust read_robust(const ObjectReader& top, const std::string& source, std::uint64_t seed, bool has_draw_seed) {
  const ObjectReader robust = top.object("robust");
  ResultRobust out;
  // Before schema /5 the draws were always those of the run's seed.
  out.draw_seed = has_draw_seed ? robust.unsigned_integer("draw_seed", std::numeric_limits<std::uint64_t>::max()) : seed;
  out.uncertainty = uncertainty_from_json(robust.field("uncertainty"), source + ": robust.uncertainty");
  out.uncertainty.file = source;  // the set as the result file records it
  out.samples = robust.integer("samples", 1, kLargestCount);
  out.risk = parse_risk(robust.string("risk"), robust.where("risk"));
  const ObjectReader validation = robust.object("validation");
  out.validation_draws = validation.integer("draws", 0, kLargestCount);
  const nlohmann::json& sets = validation.field("gain_sets");
  if (!sets.is_array()) validation.fail("gain_sets", " = " + json_excerpt(sets) + ": must be an array");
  // Empty when nothing was validated (--validate 0, or an interrupted job).
  if (sets.empty()) return out;
  for (const ObjectReader& set : validation.object_array("gain_sets")) {
    ResultGainSet g;
    g.label = set.string("label");
    g.gains = read_gains(set, "gains");
    g.summary.mean = set.number("mean", NumberRule::any());
    g.summary.p50 = set.number("p50", NumberRule::any());
    g.summary.p90 = set.number("p90", NumberRule::any());
    g.summary.cvar90 = set.number("cvar90", NumberRule::any());
    g.summary.worst = set.number("worst", NumberRule::any());
    g.diverged_fraction = set.number("diverged_fraction", NumberRule::closed(0.0, 1.0));
    set.finish();
    out.gain_sets.push_back(std::move(g));
  }
  return out;
}

ResultObjectivePoint read_objective_point(const ObjectReader& reader, const std::array<std::string, 2>& names) {
  ResultObjectivePoint p;
  p.gains = read_gains(reader, "gains");
  const ObjectReader objectives = reader.object("objectives");
  for (std::size_t k = 0; k < 2; ++k) p.objectives[k] = objectives.number(names[k], NumberRule::non_negative());
  objectives.finish();
  return p;
}

// The objects of an array field that may be empty.
std::vector<ObjectReader> objects_of(const ObjectReader& parent, const std::string& key) {
  const nlohmann::json& array = parent.field(key);
  if (!array.is_array()) parent.fail(key, " = " + json_excerpt(array) + ": must be an array");
  if (array.empty()) return {};
  return parent.object_array(key);
}

ResultPareto read_pareto(const ObjectReader& top, Criterion criterion) {
  ResultPareto out;
  const ObjectReader multi = top.object("multi_objective");
  const nlohmann::json& names = multi.field("objectives");
  const nlohmann::json expected = {std::string(to_string(criterion)), kEffortObjective};
  if (names != expected) {
    multi.fail("objectives", " = " + json_excerpt(names) + ": must be " + expected.dump() +
                                 " (the file's criterion, then the effort)");
  }
  out.objectives = {std::string(to_string(criterion)), kEffortObjective};
  out.evaluated = multi.integer("evaluated", 0, kLargestCount);
  out.diverged = multi.integer("diverged", 0, out.evaluated);
  for (const ObjectReader& point : objects_of(top, "pareto")) {
    out.front.push_back(read_objective_point(point, out.objectives));
    point.finish();
    const std::size_t i = out.front.size() - 1;
    // Sorted by the first objective, each point beating the one before on the second: a
    // non-dominated front in order, as the tool writes it.
    if (i > 0 && !(out.front[i].objectives[0] > out.front[i - 1].objectives[0] &&
                   out.front[i].objectives[1] < out.front[i - 1].objectives[1])) {
      top.fail("pareto", "[" + std::to_string(i) + "]: not after pareto[" + std::to_string(i - 1) +
                             "] on a non-dominated front (" + out.objectives[0] + " must increase and " +
                             out.objectives[1] + " decrease along it)");
    }
  }
  const nlohmann::json& knee = multi.field("knee");
  if (out.front.empty() != knee.is_null()) {
    multi.fail("knee", " = " + json_excerpt(knee) + ": must be null exactly when the front is empty");
  }
  if (!knee.is_null()) {
    const ObjectReader k = multi.object("knee");
    out.knee = static_cast<std::size_t>(k.integer("index", 0, static_cast<long long>(out.front.size()) - 1));
    out.knee_distance = k.number("distance", NumberRule::non_negative());
    k.string("definition");
    const ResultObjectivePoint at = read_objective_point(k, out.objectives);
    if (!(at.gains == out.front[*out.knee].gains) || at.objectives != out.front[*out.knee].objectives) {
      k.fail("gains", ": not those of pareto[" + std::to_string(*out.knee) + "]");
    }
    k.finish();
  }
  for (const ObjectReader& reference : objects_of(multi, "references")) {
    ResultObjectivePoint p = read_objective_point(reference, out.objectives);
    p.label = reference.string("label");
    const nlohmann::json& diverged = reference.field("diverged");
    if (!diverged.is_boolean()) reference.fail("diverged", " = " + json_excerpt(diverged) + ": must be true or false");
    p.diverged = diverged.get<bool>();
    reference.finish();
    out.references.push_back(std::move(p));
  }
  multi.finish();
  return out;
}

}  // namespace

ResultFile result_file_from_json(const nlohmann::json& j, const std::string& source) {
  const ObjectReader top(j, source, "");
  const std::string schema = top.string("schema");
  const std::vector<std::string> schemas = {kResultSchema, kResultSchemaV5, kResultSchemaV4, kResultSchemaV3,
                                            kResultSchemaV2, kResultSchemaV1};
  if (std::find(schemas.begin(), schemas.end(), schema) == schemas.end()) {
    top.fail("schema", " = \"" + schema + "\": not a result file of fopid_tune tune (expected \"" + schemas[0] +
                           "\", \"" + schemas[1] + "\", \"" + schemas[2] + "\", \"" + schemas[3] + "\", \"" + schemas[4] +
                           "\" or \"" + schemas[5] + "\")");
  }
  // Settings that schema /5 and earlier could not hold: a file of theirs that has them was
  // edited by hand, and an older reader would have refused it.
  const bool has_loop_elements = schema == kResultSchema;
  const bool schema_v1 = schema == kResultSchemaV1;
  ResultFile r;
  r.source = source;
  r.command = top.string("command");
  r.options = SimOptions::from_json(top.field("settings"), source, "settings");
  if (!has_loop_elements && !(r.options.loop == LoopElements{} && r.options.channel_weights == SimOptions{}.channel_weights)) {
    top.fail("settings", ": a loop element or channel weight in a file of schema \"" + schema +
                             "\", which had none (only \"" + kResultSchema + "\" records them)");
  }
  const ObjectReader bounds = top.object("bounds");
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    const std::string name(kParameterNames[i]);
    const std::vector<double> pair = bounds.numbers(name, 2, NumberRule::any());
    r.bounds.lower[i] = pair[0];
    r.bounds.upper[i] = pair[1];
  }
  bounds.finish();
  r.bounds.validate(source + ": bounds");
  r.budget = top.integer("budget", 0, kLargestCount);
  r.seed = top.unsigned_integer("seed", std::numeric_limits<std::uint64_t>::max());  // any --seed

  const nlohmann::json& ids = top.field("scenarios");
  if (!ids.is_array() || ids.empty()) {
    top.fail("scenarios", " = " + json_excerpt(ids) + ": must be a non-empty array of ids");
  }
  const ObjectReader definitions = top.object("scenario_definitions");
  for (const nlohmann::json& id : ids) {
    if (!id.is_string()) top.fail("scenarios", " = " + json_excerpt(ids) + ": ids must be strings");
    const std::string name = id.get<std::string>();
    if (!definitions.has(name)) {
      definitions.fail(name, ": missing (listed in \"scenarios\")");
    }
    r.scenarios.push_back(
        scenario_from_json(definitions.field(name), source + ": scenario_definitions." + name));
    r.options.validate(r.scenarios.back().sample_time_s);
  }

  const ObjectReader table1 = top.object("table1");
  r.initial = read_gains(table1, "initial");
  r.initial_cost = table1.number("initial_cost", NumberRule::any());
  if (table1.field("optimal").is_null()) {
    table1.fail("optimal", " = null: the run was interrupted before any evaluation");
  }
  r.optimal = read_gains(table1, "optimal");
  r.optimal_cost = table1.number("optimal_cost", NumberRule::any());
  r.optimal_optimizer = table1.string("optimizer");

  const ObjectReader paper = top.object("paper");
  r.paper = read_gains(paper, "gains");
  r.paper_cost = paper.number("cost", NumberRule::any());

  const nlohmann::json& optimizers = top.field("optimizers");
  if (!optimizers.is_array() || optimizers.empty()) {
    top.fail("optimizers", " = " + json_excerpt(optimizers) + ": must be a non-empty array of names");
  }
  for (const nlohmann::json& name : optimizers) {
    if (!name.is_string()) top.fail("optimizers", " = " + json_excerpt(optimizers) + ": names must be strings");
    r.optimizers.push_back(name.get<std::string>());
  }

  const nlohmann::json& runs = top.field("runs");
  if (!runs.is_array()) top.fail("runs", " = " + json_excerpt(runs) + ": must be an array");
  for (const ObjectReader& run : top.object_array("runs")) {
    ResultRun out;
    out.optimizer = run.string("optimizer");
    out.best_gains = read_gains(run, "best_gains");
    out.best_cost = run.number("best_cost", NumberRule::any());
    out.evaluations = run.integer("evaluations", 0, kLargestCount);
    const std::string reason = run.string("stop_reason");
    if (schema_v1) {
      const auto stop = stop_from_schema_v1(reason, out.evaluations, r.budget);
      if (!stop) run.fail("stop_reason", " = \"" + reason + "\": unknown stop reason");
      out.stop_reason = stop->reason;
      out.stop_message = stop->message;
    } else {
      const auto stop = stop_reason_from_string(reason);
      if (!stop) {
        run.fail("stop_reason", " = \"" + reason + "\": must be one of: " + stop_reason_names());
      }
      out.stop_reason = *stop;
      out.stop_message = run.string("stop_message");
    }
    const nlohmann::json& history = run.field("history");
    if (!history.is_array()) run.fail("history", " = " + json_excerpt(history) + ": must be an array");
    for (const ObjectReader& entry : run.object_array("history")) {
      HistoryEntry h;
      h.evaluation = entry.integer("evaluation", 1, kLargestCount);
      h.best_cost = entry.number("best_cost", NumberRule::any());
      h.point = read_gains(entry, "gains").to_vector();
      out.history.push_back(h);
    }
    r.runs.push_back(std::move(out));
  }
  const bool has_draw_seed = schema == kResultSchema || schema == kResultSchemaV5;
  const bool has_pareto = has_draw_seed || schema == kResultSchemaV4;
  const bool has_robust = has_pareto || schema == kResultSchemaV3;
  if (has_robust && !top.field("robust").is_null()) {
    r.robust = read_robust(top, source, r.seed, has_draw_seed);
  }
  if (has_pareto && !(top.field("pareto").is_null() && top.field("multi_objective").is_null())) {
    r.pareto = read_pareto(top, r.options.criterion);
  }
  return r;
}

ControllerSpec result_spec(const ResultFile& result) {
  std::optional<RobustObjective> robust;
  if (result.robust) {
    robust = RobustObjective{result.robust->uncertainty, result.robust->samples, result.robust->risk,
                             result.robust->draw_seed};
  }
  return controller_spec_of(result.scenarios, result.options, std::move(robust));
}

ResultFile read_result_file(const std::string& path) {
  return result_file_from_json(read_json_file(path), path);
}

}  // namespace fopid
