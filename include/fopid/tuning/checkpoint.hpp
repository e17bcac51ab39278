#pragma once
// Checkpoints of a tuning job (schema "fopid-tune/checkpoint/4"): what a job with a
// checkpoint file (the program's --checkpoint) writes after every generation of the EA and
// after every finished optimiser run (CheckpointWriter, checkpoint_writer.hpp), and what a
// job resumes from (--resume).
//
// A checkpoint holds
//   job        what the job is (job_identity_json): every scenario as it is run, the simulation
//              settings, bounds, budget, seed, initial point, population and the optimiser list;
//              a job resumes only from a checkpoint whose job is the same, field for field
//              (the thread count may differ: it changes no result);
//   completed  the finished optimiser runs, in the order of the job's optimisers, each as the
//              result file writes it (stop reason by name, stop message, population, and the
//              optimiser's details, e.g. NLopt's result code) but with its best point as an array;
//   current    the EA run in progress, if any: its EaState (the engine in its standard text
//              form), the Problem's state (counters, best point, history), the statistics of the
//              generations so far and the wall time spent on it.
// nlohmann::json writes every double in its shortest form that reads back the same, so a
// resumed run goes on bit for bit. An NLopt run is never "current": NLopt's state is not
// accessible. An NLopt run cut short is run again from its start on resume, which repeats it
// bit for bit (every NLopt run seeds NLopt's generator afresh).
//
// Schemas /1 to /3 are still read for their finished runs: /1's completed runs had NLopt's
// "nlopt_result_code" on every run and a free-text stop reason (schema_v1.hpp), and no
// population (run_tune_job fills it in from the job's options); /2 and /3 are /4's format. But
// their EA state in progress ("current") was made by an earlier version of the EA (/3: the
// second, without restarts; /2 and /1: the first; optimizers/ea.hpp), which this EA cannot go
// on from bit for bit: such a file is refused, naming its schema. /4's state adds the
// evaluation at which the population was last drawn ("restart_evaluation").
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/tuning/optimizer.hpp"
#include "fopid/tuning/optimizers/ea.hpp"
#include "fopid/tuning/plant_problem.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/tuning.hpp"

namespace fopid {

inline constexpr const char* kCheckpointSchema = "fopid-tune/checkpoint/4";
inline constexpr const char* kCheckpointSchemaV3 = "fopid-tune/checkpoint/3";  // finished runs read
inline constexpr const char* kCheckpointSchemaV2 = "fopid-tune/checkpoint/2";  // finished runs read
inline constexpr const char* kCheckpointSchemaV1 = "fopid-tune/checkpoint/1";  // finished runs read

// An EA run between two generations: what Optimizer::resume needs (the state, and the rest as
// a RunSnapshot).
struct EaCheckpoint {
  EaState state;
  ProblemState problem;
  std::vector<GenerationStats> generations;
  double wall_seconds = 0.0;  // spent on this run so far
};

struct Checkpoint {
  nlohmann::json job;                   // job_identity_json of the job it was made for
  std::vector<RunResult> completed;     // finished runs, in the order of the job's optimisers
  std::optional<EaCheckpoint> current;  // the EA run in progress
};

// What identifies a job's results: {scenarios, simulation, bounds, budget, seed, initial,
// population, optimizers}.
nlohmann::json job_identity_json(const TuneJob& job);

// What identifies a tune --plant job's results (docs/plants.md, "Checkpoints"): {kind: "plant",
// version, plant, tasks [{task, horizon_s, sample_time_s, steps}], controller {form,
// derivative_filter_s}, criterion, error_cap, bounds {name: [low, high]} (the form's names),
// budget, seed, initial (the start point), population, optimizers, constraints, robust (the
// objective: uncertainty, samples, risk, draw seed, grid; the held-out count does not steer the
// search), frequency_specs (`frequency_specs`, null without)}.
nlohmann::json plant_job_identity_json(const std::vector<SisoScenario>& scenarios, const SisoOptions& options,
                                       const Bounds& bounds, const RunOptions& run,
                                       const std::vector<std::string>& optimizers, const PlantConstraints& constraints,
                                       const std::optional<PlantRobustSettings>& robust,
                                       const nlohmann::json& frequency_specs);

// Throws InputError "TuneJob::checkpoint_file with TuneJob::optimizers crs2: none of these runs can
// be checkpointed or resumed (...)" (TuneJob::resume_from when `resuming`) unless one of the
// optimisers can resume (the EA).
void check_checkpointable(const std::vector<std::string>& optimizers, bool resuming);

nlohmann::json checkpoint_to_json(const Checkpoint& checkpoint);
// Every field is checked (type, size, range, the consistency of the EA and problem states);
// throws InputError naming `file` and the field, e.g. "ck.json: current.costs[3] = "x": ...".
Checkpoint checkpoint_from_json(const nlohmann::json& j, const std::string& file);

// A finished run as the checkpoint's `completed` list holds it, and back, every field bit for
// bit (numbers are written shortest round-trip). The study sends its runs between MPI ranks so.
// run_result_from_json throws InputError naming `source` and the field.
nlohmann::json run_result_to_json(const RunResult& run);
RunResult run_result_from_json(const nlohmann::json& j, const std::string& source);

// Writes atomically (atomic_file.hpp). Throws InputError
// "TuneJob::checkpoint_file = PATH: cannot write: ...".
void save_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// Throws InputError (missing file, bad JSON, bad field).
Checkpoint load_checkpoint(const std::string& path);

// Throws InputError unless `checkpoint` was made for `job` and can continue it, naming the first
// difference, e.g. "ck.json: checkpoint of another job: budget = 4000 there, 300 in this run".
void check_checkpoint_fits(const Checkpoint& checkpoint, const TuneJob& job,
                           const std::string& file);
// The same for a job of `identity` (job_identity_json or plant_job_identity_json), its optimisers,
// run options and box. A robot job's checkpoint for a plant job, or the reverse, is refused in one
// line saying which it is.
void check_checkpoint_fits(const Checkpoint& checkpoint, const nlohmann::json& identity,
                           const std::vector<std::string>& optimizers, const RunOptions& run, const Bounds& bounds,
                           const std::string& file);

}  // namespace fopid
