#pragma once
// Reading a result file of `fopid_tune tune` (schema "fopid-tune/result/6", or /5, /4, /3, /2 and /1 as
// earlier versions wrote it: see results.hpp) back into the library's types, so that figures and
// reports can re-simulate what it describes.
//
// The file carries everything needed: every scenario as it was run (`scenario_definitions`,
// robot and torque limit included), the simulation settings (`settings`), the Table-1 optimum,
// the paper's gains and each optimiser run with its history. Only the fields listed below are
// read; each is checked, and a bad one is an InputError naming the file and the field, e.g.
// "r.json: table1.optimal.Kd: missing (a required field)".
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fopid/control/gains.hpp"
#include "fopid/model/scenario.hpp"
#include "fopid/model/uncertainty.hpp"
#include "fopid/sim/controller_spec.hpp"
#include "fopid/sim/risk.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/problem.hpp"
#include "fopid/tuning/run_result.hpp"

namespace fopid {

struct ResultRun {
  std::string optimizer;
  Gains best_gains;
  double best_cost = 0.0;
  std::int64_t evaluations = 0;
  StopReason stop_reason = StopReason::budget_spent;
  std::string stop_message;           // as /2 writes it, also for a file of schema /1
  std::vector<HistoryEntry> history;  // every improvement, plus the last evaluation
};

// The held-out score of one gain set (results.hpp's robust.validation.gain_sets[i]).
struct ResultGainSet {
  std::string label;
  Gains gains;
  CostSummary summary;
  double diverged_fraction = 0.0;
};

// The `robust` object of a robust result.
struct ResultRobust {
  UncertaintySet uncertainty;  // its `file` is the result file's path: the set as recorded there
  std::int64_t samples = 0;
  RiskMeasure risk;
  std::int64_t validation_draws = 0;
  std::uint64_t draw_seed = 0;  // the draws' seed: robust.draw_seed (schema /5 on), the file's seed before
  std::vector<ResultGainSet> gain_sets;
};

// A point with both objectives of a multi-objective result: on its front, or a reference.
struct ResultObjectivePoint {
  std::string label;            // a reference's label; empty on the front
  Gains gains;
  std::array<double, 2> objectives{};  // the tracking criterion, the effort
  bool diverged = false;        // a reference's; never true on the front
};

// The `pareto` and `multi_objective` fields of a multi-objective result (results.hpp).
struct ResultPareto {
  std::array<std::string, 2> objectives;  // {"iae", "effort"}
  std::vector<ResultObjectivePoint> front;  // non-dominated, by increasing first objective
  std::optional<std::size_t> knee;          // index into front; none for an empty front
  double knee_distance = 0.0;
  std::int64_t evaluated = 0;
  std::int64_t diverged = 0;
  std::vector<ResultObjectivePoint> references;  // the paper's gains first
};

struct ResultFile {
  std::string source;               // the path (or name) used in messages
  std::string command;              // the command line that made the file
  std::vector<Scenario> scenarios;  // in the order they were run (`scenarios`)
  SimOptions options;               // from `settings`; record_trace false
  Bounds bounds;                    // the search box
  std::int64_t budget = 0;
  std::uint64_t seed = 0;
  Gains initial;
  double initial_cost = 0.0;
  Gains optimal;               // table1.optimal: the best run's best gains
  double optimal_cost = 0.0;
  std::string optimal_optimizer;
  Gains paper;                 // paper.gains
  double paper_cost = 0.0;
  std::vector<std::string> optimizers;  // as asked (`optimizers`): more than runs if interrupted
  std::vector<ResultRun> runs;  // in the order they were run
  std::optional<ResultRobust> robust;  // a robust job's (schema /3 to /5); none for /1, /2 and nominal jobs
  std::optional<ResultPareto> pareto;  // a multi-objective job's (schema /4, /5)
};

// Throws InputError naming `source` and the field: a wrong schema, a missing or bad field, a
// result of an interrupted run without any optimum, a front that is not non-dominated in order
// or whose objectives are not the file's criterion and effort.
ResultFile result_file_from_json(const nlohmann::json& j, const std::string& source);
// Reads and parses the file first (InputError if missing or not JSON).
ResultFile read_result_file(const std::string& path);

// The controller spec the file records (controller_spec.hpp): its settings, its scenarios' T0,
// robot and longest run, and a robust job's objective.
ControllerSpec result_spec(const ResultFile& result);

}  // namespace fopid
