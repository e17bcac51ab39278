#include "fopid/tuning/checkpoint.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "fopid/model/siso_plant.hpp"
#include "fopid/support/atomic_file.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/support/version.hpp"
#include "fopid/tuning/optimizer_registry.hpp"
#include "fopid/tuning/schema_v1.hpp"
#include "support/json_reader.hpp"
#include "support/text.hpp"

namespace fopid {

namespace {

using nlohmann::json;

// ---- writing -----------------------------------------------------------------------------------

json history_to_json(const std::vector<HistoryEntry>& history) {
  json out = json::array();
  for (const HistoryEntry& h : history) {
    out.push_back({{"evaluation", h.evaluation}, {"best_cost", h.best_cost}, {"point", h.point}});
  }
  return out;
}

json generations_to_json(const std::vector<GenerationStats>& generations) {
  json out = json::array();
  for (const GenerationStats& g : generations) {
    out.push_back({{"generation", g.generation},
                   {"evaluations", g.evaluations},
                   {"best", g.best},
                   {"median", g.median},
                   {"worst", g.worst}});
  }
  return out;
}

// A cost is infinite only before the first evaluation; JSON has no infinity, null stands for it.
json cost_to_json(double cost) { return std::isfinite(cost) ? json(cost) : json(nullptr); }

json run_to_json(const RunResult& r) {
  return {{"optimizer", r.optimizer},
          {"best_point", r.best_point},
          {"best_cost", cost_to_json(r.best_cost)},
          {"evaluations", r.evaluations},
          {"population", r.population},
          {"wall_seconds", r.wall_seconds},
          {"stop_reason", std::string(to_string(r.stop_reason))},
          {"stop_message", r.stop_message},
          {"details", r.details},
          {"history", history_to_json(r.history)},
          {"generations", generations_to_json(r.generations)}};
}

json ea_to_json(const EaCheckpoint& c) {
  std::ostringstream engine;
  engine << c.state.engine;
  return {{"generation", c.state.generation},
          {"initial_population_size", c.state.initial_population_size},
          {"population", c.state.population},
          {"costs", c.state.costs},
          {"archive", c.state.archive},
          {"memory_F", c.state.memory_F},
          {"memory_CR", c.state.memory_CR},
          {"memory_position", c.state.memory_position},
          {"restart_evaluation", c.state.restart_evaluation},
          {"engine", engine.str()},
          {"problem",
           {{"budget", c.problem.budget},
            {"evaluations", c.problem.evaluations},
            {"best_cost", cost_to_json(c.problem.best_cost)},
            {"best_point", c.problem.best_point},
            {"history", history_to_json(c.problem.history)}}},
          {"generations", generations_to_json(c.generations)},
          {"wall_seconds", c.wall_seconds}};
}

// ---- reading -----------------------------------------------------------------------------------

constexpr long long kMaxCount = std::numeric_limits<std::int32_t>::max();

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

[[noreturn]] void fail_at(const std::string& file, const std::string& path, const json& value,
                          const std::string& rule) {
  throw InputError(file + ": " + path + " = " + json_excerpt(value) + ": " + rule);
}

double finite_element(const json& value, const std::string& file, const std::string& path) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    fail_at(file, path, value, "must be a finite number");
  }
  return value.get<double>();
}

const json& array_field(const ObjectReader& r, const std::string& key, const std::string& file,
                        const std::string& path) {
  const json& value = r.field(key);
  if (!value.is_array()) fail_at(file, child(path, key), value, "must be an array");
  return value;
}

std::vector<double> finite_numbers(const ObjectReader& r, const std::string& key,
                                   const std::string& file, const std::string& path) {
  const json& value = array_field(r, key, file, path);
  std::vector<double> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.push_back(finite_element(value[i], file, child(path, key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

ParameterVector point_from(const json& value, const std::string& file, const std::string& path) {
  if (!value.is_array() || value.size() != kParameterCount) {
    fail_at(file, path, value, "must be an array of 5 numbers (Kp, Ki, Kd, a, b)");
  }
  ParameterVector p{};
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    p[i] = finite_element(value[i], file, path + "[" + std::to_string(i) + "]");
  }
  return p;
}

std::vector<ParameterVector> points_from(const ObjectReader& r, const std::string& key,
                                         const std::string& file, const std::string& path) {
  const json& value = array_field(r, key, file, path);
  std::vector<ParameterVector> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    out.push_back(point_from(value[i], file, child(path, key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

double cost_from(const ObjectReader& r, const std::string& key) {
  const auto cost = r.optional_number(key, NumberRule::any());
  return cost.value_or(std::numeric_limits<double>::infinity());
}

std::vector<HistoryEntry> history_from(const ObjectReader& r, const std::string& file,
                                       const std::string& path) {
  const json& value = array_field(r, "history", file, path);
  std::vector<HistoryEntry> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string at = child(path, "history") + "[" + std::to_string(i) + "]";
    const ObjectReader h(value[i], file, at);
    HistoryEntry entry;
    entry.evaluation = h.integer("evaluation", 1, kMaxCount);
    entry.best_cost = h.number("best_cost", NumberRule::any());
    entry.point = point_from(h.field("point"), file, child(at, "point"));
    h.finish();
    out.push_back(entry);
  }
  return out;
}

std::vector<GenerationStats> generations_from(const ObjectReader& r, const std::string& file,
                                              const std::string& path) {
  const json& value = array_field(r, "generations", file, path);
  std::vector<GenerationStats> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string at = child(path, "generations") + "[" + std::to_string(i) + "]";
    const ObjectReader g(value[i], file, at);
    GenerationStats stats;
    stats.generation = g.integer("generation", 0, kMaxCount);
    stats.evaluations = g.integer("evaluations", 0, kMaxCount);
    stats.best = g.number("best", NumberRule::any());
    stats.median = g.number("median", NumberRule::any());
    stats.worst = g.number("worst", NumberRule::any());
    g.finish();
    out.push_back(stats);
  }
  return out;
}

// A finished run of the checkpoint; `schema_v1` for a file of schema /1.
RunResult run_from(const ObjectReader& r, const std::string& file, const std::string& path,
                   bool schema_v1) {
  RunResult run;
  run.optimizer = r.string("optimizer");
  run.best_point = point_from(r.field("best_point"), file, child(path, "best_point"));
  run.best_cost = cost_from(r, "best_cost");
  run.evaluations = r.integer("evaluations", 0, kMaxCount);
  run.wall_seconds = r.number("wall_seconds", NumberRule::non_negative());
  const std::string reason = r.string("stop_reason");
  if (schema_v1) {
    // A finished run spent its budget (or ended on its own): its evaluations are the budget.
    const auto stop = stop_from_schema_v1(reason, run.evaluations, run.evaluations);
    if (!stop) fail_at(file, child(path, "stop_reason"), reason, "unknown stop reason");
    run.stop_reason = stop->reason;
    run.stop_message = stop->message;
    run.details =
        details_from_schema_v1(static_cast<int>(r.integer("nlopt_result_code", -1000, 1000)));
  } else {
    const auto stop = stop_reason_from_string(reason);
    if (!stop) {
      fail_at(file, child(path, "stop_reason"), reason, "must be one of: " + stop_reason_names());
    }
    run.stop_reason = *stop;
    run.stop_message = r.string("stop_message");
    run.population = r.integer("population", 1, kMaxCount);
    run.details = r.field("details");
    if (!run.details.is_object()) {
      fail_at(file, child(path, "details"), run.details, "must be a JSON object");
    }
  }
  run.history = history_from(r, file, path);
  run.generations = generations_from(r, file, path);
  r.finish();
  return run;
}

// The standard text form of std::mt19937_64: its 312 words and the position in them, in
// decimal. Read number by number so that nothing but that form is accepted.
std::mt19937_64 engine_from(const ObjectReader& r, const std::string& file,
                            const std::string& path) {
  const std::string text = r.string("engine");
  const std::string rule = "must be the text form of a std::mt19937_64 (" +
                           std::to_string(std::mt19937_64::state_size + 1) + " whole numbers)";
  std::vector<std::uint64_t> numbers;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  while (true) {
    while (p != end && *p == ' ') ++p;
    if (p == end) break;
    std::uint64_t value = 0;
    const auto result = std::from_chars(p, end, value);
    if (result.ec != std::errc() || (result.ptr != end && *result.ptr != ' ')) {
      fail_at(file, child(path, "engine"), text, rule);
    }
    numbers.push_back(value);
    p = result.ptr;
  }
  if (numbers.size() != std::mt19937_64::state_size + 1 ||
      numbers.back() > std::mt19937_64::state_size) {
    fail_at(file, child(path, "engine"), text, rule);
  }
  std::ostringstream normal;
  for (std::size_t i = 0; i < numbers.size(); ++i) normal << (i > 0 ? " " : "") << numbers[i];
  std::istringstream in(normal.str());
  std::mt19937_64 engine;
  in >> engine;
  if (in.fail()) fail_at(file, child(path, "engine"), text, rule);
  return engine;
}

EaCheckpoint ea_from(const ObjectReader& r, const std::string& file) {
  const std::string path = "current";
  EaCheckpoint c;
  c.state.generation = r.integer("generation", 1, kMaxCount);
  c.state.initial_population_size =
      static_cast<std::size_t>(r.integer("initial_population_size", 1, kMaxCount));
  c.state.population = points_from(r, "population", file, path);
  c.state.costs = finite_numbers(r, "costs", file, path);
  c.state.archive = points_from(r, "archive", file, path);
  c.state.memory_F = finite_numbers(r, "memory_F", file, path);
  c.state.memory_CR = finite_numbers(r, "memory_CR", file, path);
  c.state.memory_position = static_cast<std::size_t>(r.integer("memory_position", 0, kMaxCount));
  c.state.restart_evaluation = r.integer("restart_evaluation", 0, kMaxCount);
  c.state.engine = engine_from(r, file, path);
  {
    const std::string at = child(path, "problem");
    const ObjectReader p(r.field("problem"), file, at);
    c.problem.budget = p.integer("budget", 1, kMaxCount);
    c.problem.evaluations = p.integer("evaluations", 0, kMaxCount);
    c.problem.best_cost = cost_from(p, "best_cost");
    c.problem.best_point = point_from(p.field("best_point"), file, child(at, "best_point"));
    c.problem.history = history_from(p, file, at);
    p.finish();
    const std::string error = problem_state_error(c.problem);
    if (!error.empty()) throw InputError(file + ": " + at + ": " + error);
  }
  c.generations = generations_from(r, file, path);
  c.wall_seconds = r.number("wall_seconds", NumberRule::non_negative());
  r.finish();
  return c;
}

// The first place where two JSON values differ: its path and both values ("(absent)" for a key
// that only one has). Numbers compare by value, whatever their JSON type.
struct Difference {
  std::string path;
  std::string ours;
  std::string theirs;
};

std::optional<Difference> first_difference(const json& a, const json& b, const std::string& path) {
  const auto differ = [&] { return Difference{path, json_excerpt(a), json_excerpt(b)}; };
  if (a.is_number() && b.is_number()) {
    if (a == b) return std::nullopt;
    return differ();
  }
  if (a.type() != b.type()) return differ();
  if (a.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) return Difference{child(path, key), json_excerpt(value), "(absent)"};
      if (auto d = first_difference(value, b.at(key), child(path, key))) return d;
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) return Difference{child(path, key), "(absent)", json_excerpt(value)};
    }
    return std::nullopt;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return differ();
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (auto d = first_difference(a[i], b[i], path + "[" + std::to_string(i) + "]")) return d;
    }
    return std::nullopt;
  }
  if (a == b) return std::nullopt;
  return differ();
}

}  // namespace

json job_identity_json(const TuneJob& job) {
  json scenarios = json::array();
  for (const Scenario& s : job.scenarios) scenarios.push_back(scenario_to_json(s));
  json bounds = json::object();
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    bounds[std::string(kParameterNames[i])] = {job.bounds.lower[i], job.bounds.upper[i]};
  }
  json identity = {{"version", std::string(version())},
                   {"scenarios", scenarios},
                   {"simulation", job.simulation.to_json()},
                   {"bounds", bounds},
                   {"budget", job.run.budget},
                   {"seed", job.run.seed},
                   {"initial", gains_to_json(Gains::from_vector(job.run.start_point(job.bounds)))},
                   {"population", job.run.population},
                   {"optimizers", job.optimizers}};
  // A robust job's objective (the set, M, the risk); the validation does not steer the search, so
  // it may differ on resume. A nominal job's identity is as before: its checkpoints still fit.
  if (job.robust) {
    identity["robust"] = job.robust->objective_json();
    // Draws of another seed than the run's are another objective; the default (the run's seed)
    // keeps the identity it had before the draw seed could be chosen, so those checkpoints fit.
    if (job.draw_seed() != job.run.seed) identity["robust"]["draw_seed"] = job.draw_seed();
  }
  // A job without constraints keeps the identity it had before they existed.
  if (job.constraints.any()) identity["constraints"] = job.constraints.to_json();
  return identity;
}

void check_checkpointable(const std::vector<std::string>& optimizers, bool resuming) {
  std::string names;
  bool can_resume = false;
  for (const std::string& name : optimizers) {
    can_resume = make_optimizer(name)->can_resume() || can_resume;
    names += (names.empty() ? "" : ",") + name;
  }
  if (can_resume) return;
  throw InputError(std::string(resuming ? "TuneJob::resume_from" : "TuneJob::checkpoint_file") +
                   " with TuneJob::optimizers " + names +
                   ": none of these runs can be checkpointed or resumed (only the EA's state "
                   "can be saved: NLopt keeps its state inside the library, and pagmo's "
                   "adapted state is not in the checkpoint): TuneJob::optimizers must include "
                   "ea");
}

json checkpoint_to_json(const Checkpoint& checkpoint) {
  json completed = json::array();
  for (const RunResult& run : checkpoint.completed) completed.push_back(run_to_json(run));
  return {{"schema", kCheckpointSchema},
          {"job", checkpoint.job},
          {"completed", completed},
          {"current", checkpoint.current ? ea_to_json(*checkpoint.current) : json(nullptr)}};
}

Checkpoint checkpoint_from_json(const json& j, const std::string& file) {
  const ObjectReader r(j, file, "");
  const std::string schema = r.string("schema");
  if (schema != kCheckpointSchema && schema != kCheckpointSchemaV3 &&
      schema != kCheckpointSchemaV2 && schema != kCheckpointSchemaV1) {
    r.fail("schema", " = \"" + schema + "\": not a checkpoint of this program (expected \"" +
                         kCheckpointSchema + "\", \"" + kCheckpointSchemaV3 + "\", \"" +
                         kCheckpointSchemaV2 + "\" or \"" + kCheckpointSchemaV1 + "\")");
  }
  const bool schema_v1 = schema == kCheckpointSchemaV1;
  Checkpoint checkpoint;
  checkpoint.job = r.field("job");
  if (!checkpoint.job.is_object()) fail_at(file, "job", checkpoint.job, "must be a JSON object");
  const json& completed = array_field(r, "completed", file, "");
  for (std::size_t i = 0; i < completed.size(); ++i) {
    const std::string at = "completed[" + std::to_string(i) + "]";
    checkpoint.completed.push_back(
        run_from(ObjectReader(completed[i], file, at), file, at, schema_v1));
  }
  const json& current = r.field("current");
  if (!current.is_null() && schema != kCheckpointSchema) {
    r.fail("current", " (schema \"" + schema + "\"): an EA run in progress saved by an earlier " +
                          "version of the EA, which this EA cannot go on from; run the job again " +
                          "from its start");
  }
  if (!current.is_null()) {
    checkpoint.current = ea_from(ObjectReader(current, file, "current"), file);
  }
  r.finish();
  return checkpoint;
}

void save_checkpoint(const std::string& path, const Checkpoint& checkpoint) {
  write_file_atomically(path, checkpoint_to_json(checkpoint).dump() + "\n",
                        "TuneJob::checkpoint_file");
}

Checkpoint load_checkpoint(const std::string& path) {
  return checkpoint_from_json(read_json_file(path), path);
}

json plant_job_identity_json(const std::vector<SisoScenario>& scenarios, const SisoOptions& options,
                             const Bounds& bounds, const RunOptions& run, const std::vector<std::string>& optimizers,
                             const PlantConstraints& constraints, const std::optional<PlantRobustSettings>& robust,
                             const json& frequency_specs) {
  const auto& names = siso_parameter_names(options.controller.form);
  json box = json::object(), initial = json::object();
  const ParameterVector start = run.start_point(bounds);
  for (std::size_t i = 0; i < kParameterCount; ++i) {
    box[std::string(names[i])] = {bounds.lower[i], bounds.upper[i]};
    initial[std::string(names[i])] = start[i];
  }
  json tasks = json::array();
  for (const SisoScenario& s : scenarios) {
    tasks.push_back({{"task", std::string(to_string(s.task))},
                     {"horizon_s", s.timing.horizon_s()},
                     {"sample_time_s", s.timing.sample_time_s},
                     {"steps", s.timing.steps}});
  }
  const auto optional = [](const std::optional<double>& x) { return x ? json(*x) : json(nullptr); };
  return {{"kind", "plant"},
          {"version", std::string(version())},
          {"plant", scenarios.empty() ? json(nullptr) : siso_plant_to_json(scenarios.front().plant)},
          {"tasks", tasks},
          {"controller",
           {{"form", std::string(to_string(options.controller.form))},
            {"derivative_filter_s", optional(options.controller.derivative_filter_s)}}},
          {"criterion", std::string(to_string(options.criterion))},
          {"error_cap", options.error_cap},
          {"bounds", box},
          {"budget", run.budget},
          {"seed", run.seed},
          {"initial", initial},
          {"population", run.population},
          {"optimizers", optimizers},
          {"constraints",
           {{"max_sensitivity", optional(constraints.max_sensitivity)},
            {"require_stable", constraints.require_stable},
            {"min_phase_margin_deg", optional(constraints.min_phase_margin_deg)}}},
          {"robust", robust ? robust->to_json() : json(nullptr)},
          {"frequency_specs", frequency_specs}};
}

void check_checkpoint_fits(const Checkpoint& checkpoint, const TuneJob& job,
                           const std::string& file) {
  check_checkpoint_fits(checkpoint, job_identity_json(job), job.optimizers, job.run, job.bounds, file);
}

void check_checkpoint_fits(const Checkpoint& checkpoint, const json& identity, const std::vector<std::string>& optimizers,
                           const RunOptions& run, const Bounds& bounds, const std::string& file) {
  const auto is_plant = [](const json& job) { return job.contains("kind") && job["kind"] == "plant"; };
  if (is_plant(checkpoint.job) && !is_plant(identity)) {
    throw InputError(file + ": checkpoint of a plant's job, not of the robot's: resume it on the plant, with the "
                     "settings that made it");
  }
  if (!is_plant(checkpoint.job) && is_plant(identity)) {
    throw InputError(file + ": checkpoint of the robot's job, not of a plant's: resume it on the robot");
  }
  // A plant job's plant, tasks and controller first: a box of another form differs too, but
  // what the user changed is the controller.
  std::optional<Difference> d;
  for (const char* key : {"plant", "tasks", "controller"}) {
    if (!d && is_plant(identity) && checkpoint.job.contains(key)) d = first_difference(checkpoint.job[key], identity[key], key);
  }
  if (!d) d = first_difference(checkpoint.job, identity, "");
  if (d) {
    throw InputError(file + ": checkpoint of another job: " + d->path + " = " + d->ours +
                     " there, " + d->theirs + " in this run");
  }
  // The job is the same; what follows can only be wrong in a file edited by hand.
  const auto fail = [&](const std::string& what) {
    throw InputError(file + ": " + what + ": the checkpoint does not fit its job");
  };
  if (checkpoint.completed.size() > optimizers.size()) fail("completed has too many runs");
  for (std::size_t i = 0; i < checkpoint.completed.size(); ++i) {
    const RunResult& finished = checkpoint.completed[i];
    const std::string at = "completed[" + std::to_string(i) + "]";
    if (finished.optimizer != optimizers[i]) fail(at + ".optimizer = \"" + finished.optimizer + "\"");
    if (finished.evaluations > run.budget) fail(at + ".evaluations exceeds the budget");
  }
  if (!checkpoint.current) return;
  const EaCheckpoint& c = *checkpoint.current;
  const std::size_t index = checkpoint.completed.size();
  if (index == optimizers.size() || optimizers[index] != "ea") {
    fail("current: the next run is not the EA's");
  }
  if (c.problem.budget != run.budget) fail("current.problem.budget differs from the budget");
  const std::string state_error =
      ea_state_problem(c.state, bounds, c.problem.evaluations, c.problem.budget, EaSettings{});
  if (!state_error.empty()) fail("current: " + state_error);
  if (c.generations.size() != static_cast<std::size_t>(c.state.generation) ||
      c.generations.back().evaluations != c.problem.evaluations) {
    fail("current.generations does not match current.generation and the evaluations");
  }
}

nlohmann::json run_result_to_json(const RunResult& run) { return run_to_json(run); }

RunResult run_result_from_json(const nlohmann::json& j, const std::string& source) {
  return run_from(ObjectReader(j, source, ""), source, "", /*schema_v1=*/false);
}

}  // namespace fopid
