#pragma once
// The study file of `fopid_tune study` (schema "fopid-tune/study/2"; /1, which had no `robust`,
// is still read) and its reading back for `plot` and `report`.
//
// Fields: schema, version, command, threads, parallel_runs, threads_per_run, wall_seconds (the
// only fields that depend on how the study was executed), scenarios, criterion, fractional,
// settings, scenario_definitions (every scenario as run), bounds (before any fix), fixed (--fix:
// {name: value}), variants ([{name, fixed}]; empty without --variants), optimizers, budget,
// seed_base, seeds, population (null: each optimiser's default), initial, robust (null for a
// nominal study; else {uncertainty (the set as run), samples, risk, draw_seed}: the objective of
// every run, robust_settings.hpp), interrupted,
// planned_runs, runs [{optimizer, variant (null without variants), group (the name the
// statistics use), seed, best_cost, best_point {Kp, Ki, Kd, a, b}, evaluations, budget,
// stop_reason, history [{evaluation, best_cost}]}] (the finished runs, in the order optimiser,
// variant, seed), then the statistics of study_json.hpp at the top level: best_known,
// best_known_given, bootstrap, ert, fixed_budget, win_rate, rank_sum.
//
// A study on a plant (StudyJob::plant) also has "plant": {plant, tasks {id: {horizon_s,
// sample_time_s, steps, delay_steps}}, controller {form, derivative_filter_s}, error_cap, fix (the
// --fix text), max_sensitivity, require_stable, min_phase_margin_deg}; its scenarios are the task
// ids, bounds, initial and every best_point in the controller form's names (read back so),
// settings, fractional and scenario_definitions null, robust the plant's PlantRobustSettings::to_json.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/tuning/study.hpp"
#include "fopid/tuning/study_statistics.hpp"

namespace fopid {

inline constexpr const char* kStudySchema = "fopid-tune/study/2";
inline constexpr const char* kStudySchemaV1 = "fopid-tune/study/1";  // still read (nominal studies)

// The statistics options of a job: best_known as given (none: the study's best), the bootstrap
// seeded by seed_base, the rank-sum reference study_reference(job).
StudyOptions study_options(const StudyJob& job, std::optional<double> best_known);

nlohmann::json study_file_json(const StudyJob& job, const StudyOutcome& outcome,
                               const StudyStatistics& statistics, const std::string& command,
                               double wall_seconds);

// Whether `j` is an object whose schema is a study file's.
bool is_study_json(const nlohmann::json& j);

// A robust study's objective as its file records it.
struct StudyFileRobust {
  std::int64_t samples = 0;
  std::string risk;  // mean, cvar:Q or worst
  std::uint64_t draw_seed = 0;
};

struct StudyFile {
  std::string source;
  std::string command;
  bool interrupted = false;
  std::optional<StudyFileRobust> robust;  // none: a nominal study
  std::vector<StudyRun> runs;  // StudyRun::optimizer = the run's group
  StudyOptions options;        // as the study computed its statistics with
};

// Reads the runs and the statistics options (not the statistics: statistics_of recomputes them,
// the same numbers). Throws InputError naming `source` and the field.
StudyFile study_file_from_json(const nlohmann::json& j, const std::string& source);
StudyStatistics statistics_of(const StudyFile& file);

}  // namespace fopid
