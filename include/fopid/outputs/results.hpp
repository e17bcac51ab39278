#pragma once
// The result file of a tuning job (schema "fopid-tune/result/6") and the paper's Table 1.
//
// Fields: schema, version, command, scenarios, criterion, fractional, settings, budget, seed,
// population (as asked; null: each optimiser's default), optimizers (as asked: the runs list is
// shorter if interrupted), threads, bounds, table1 {initial, initial_cost, optimal,
// optimal_cost, optimizer}, paper {gains, cost, scenarios}, runs [{optimizer, best_gains,
// best_cost, evaluations, population (the one used), wall_seconds, stop_reason, stop_message,
// details (only if the optimiser has any: NLopt's nlopt_result and nlopt_result_code), history,
// generations, scenarios}], metric_units (the units of the scenarios' metrics, whose channels
// are named x, y and theta), and scenario_definitions (every scenario as it was run, so the
// file alone says how it was made). stop_reason is one of budget, interrupted, converged,
// roundoff_limited, out_of_memory, failure (run_result.hpp). Only command, threads and
// wall_seconds depend on how the run was executed; everything else is the same bit for bit for
// the same inputs and seed.
//
// robust (null for a nominal job; issue 10): {uncertainty (the set as run, its file's format),
// samples (M), risk ("mean", "cvar:Q" or "worst"), draw_seed (D, the seed of the training and
// validation draws: --draw-seed, by default --seed; robust_settings.hpp), validation {draws (N; 0 if not validated),
// gain_sets [{label, gains {Kp, Ki, Kd, a, b}, mean, p50, p90, cvar90, worst,
// diverged_fraction}]}}. In a robust file table1.optimal is the robust optimum, and
// table1.initial_cost, table1.optimal_cost, paper.cost and every run's best_cost and history are
// the robust objective on the training draws; the per-scenario metrics are of the nominal plant.
// The paper's gain set is labelled "paper (Table 1)", the initial point "initial", each run's
// optimum "<optimizer> optimum", and each --validate-gains file by its name.
//
// pareto and multi_objective (both null for a single-objective job; issue 13, item 5): pareto
// is the front [{gains {Kp, Ki, Kd, a, b}, objectives {<criterion>, effort}}] by increasing first
// objective: the non-dominated set of every converged candidate the run evaluated (never a
// diverged one; the units are metric_units' cost and effort); multi_objective is {objectives
// [<criterion>, "effort"], evaluated, diverged (the candidates left out), knee {index (into pareto), definition,
// distance, gains, objectives} (null for an empty front), references [{label, gains, objectives,
// diverged}] (the paper's gains "paper (Table 1)", then each --reference-gains file by its
// name)}. table1.optimal is then the run's best first objective, as for any run.
//
// The controller spec (sim/controller_spec.hpp) is what settings, scenario_definitions and robust
// say together: the law, the operator, the loop elements of docs/model.md §11 (settings'
// derivative_filter_s, latency_samples, torque_rate_limit_N_m_s, channel_weights, written where
// they differ from their defaults), T0, the robot and its torque limit, and the robust objective.
// Schema /5 could not hold the loop elements and the weights (a file of /5 or before has none:
// no filter, no latency, no rate limit, weights 1, 1, 1).
// Schema /4 had no robust.draw_seed (its draws were always of `seed`); /3 no pareto and multi_objective fields; /2 no `robust` field either. Schema /1 differed in: unnamed metric channels ([x, y, theta] arrays), population 0 for the
// defaults and none per run, NLopt's own names as stop reasons and nlopt_result_code on every
// run. result_file.hpp reads both.
#include <string>

#include <nlohmann/json.hpp>

#include "fopid/tuning/tuning.hpp"

namespace fopid {

inline constexpr const char* kResultSchema = "fopid-tune/result/6";
inline constexpr const char* kResultSchemaV5 = "fopid-tune/result/5";  // still read
inline constexpr const char* kResultSchemaV4 = "fopid-tune/result/4";  // still read
inline constexpr const char* kResultSchemaV3 = "fopid-tune/result/3";  // still read
inline constexpr const char* kResultSchemaV2 = "fopid-tune/result/2";  // still read
inline constexpr const char* kResultSchemaV1 = "fopid-tune/result/1";  // still read

// The knee's definition, as multi_objective.knee.definition states it.
inline constexpr const char* kKneeDefinition =
    "the point of the front farthest from the line through its two ends, towards the ideal point, "
    "with each objective normalised to [0, 1] between the front's extremes";

nlohmann::json tune_result_json(const TuneJob& job, const TuneOutcome& outcome,
                                const std::string& command);

// What `tune` prints after a run and writes to --markdown, from the result file it makes (so it
// says what the file says, interruption and divergence included): the Table 1 of table1.hpp,
// then for a robust job its held-out validation (every validated gain set's held-out mean, p50,
// p90, CVaR90, worst and diverged share), or a line saying that it was not validated. Needs at
// least one run.
std::string tune_markdown(const TuneJob& job, const TuneOutcome& outcome);

}  // namespace fopid
