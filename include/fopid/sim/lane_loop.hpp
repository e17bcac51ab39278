#pragma once
// The seam between the engine's lock-step batches (engine/lane_batch.hpp) and the closed loop
// they run. A loop kind says what a compiled scenario, a candidate and a run's result are, how
// up to kSimulationLanes candidates run in lock-step on one scenario, and how a candidate and a
// result travel as numbers between processes (bit for bit). The engine's batch is written once
// over a loop kind and never knows which plant it runs:
//
//   RobotLoop  the paper's robot under computed-torque FOPID control (simulate.hpp): a candidate
//              is the five Gains, a result SimResult's metrics and cost (kMetricNumbers).
//   PlantLoop  a transfer-function plant under a SISO controller (siso_simulate.hpp): a
//              candidate is the form's five parameters, a result SisoResult's metrics and cost
//              (kSisoMetricNumbers).
//
// Neither result carries its trace across processes: batches never record one.
#include <cstddef>
#include <span>

#include "fopid/control/gains.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/sim/siso_simulate.hpp"

namespace fopid {

// The numbers of one SimResult without its trace: 6 channel triples, diverged, the sample it
// diverged at, the effort, the cost.
inline constexpr std::size_t kMetricNumbers = 6 * 3 + 4;
void write_metrics(const SimResult& result, std::span<double> out);  // kMetricNumbers numbers
SimResult read_metrics(std::span<const double> in);

// The numbers of one SisoResult without its trace: iae, ise, itae, itse, effort, overshoot and
// settling time (each as present flag, value), peak |e|, its time, final e, max |u|, diverged,
// the step it diverged at, the cost.
inline constexpr std::size_t kSisoMetricNumbers = 17;
void write_siso_metrics(const SisoResult& result, std::span<double> out);  // kSisoMetricNumbers numbers
SisoResult read_siso_metrics(std::span<const double> in);

struct RobotLoop {
  using Scenario = CompiledScenario;
  using Options = SimOptions;
  using Candidate = Gains;
  using Result = SimResult;
  static constexpr std::size_t kCandidateNumbers = kParameterCount;
  static constexpr std::size_t kResultNumbers = kMetricNumbers;

  static std::size_t samples(const Scenario& scenario) { return scenario.sample_count(); }
  static void run(const Scenario& scenario, std::span<const Candidate> candidates, const Options& options,
                  std::span<Result> results) {
    simulate_batch(scenario, candidates, options, results);
  }
  static void write_candidate(const Candidate& candidate, std::span<double> out);
  static Candidate read_candidate(std::span<const double> in);
  static void write_result(const Result& result, std::span<double> out) { write_metrics(result, out); }
  static Result read_result(std::span<const double> in) { return read_metrics(in); }
};

struct PlantLoop {
  using Scenario = CompiledSisoScenario;
  using Options = SisoOptions;
  using Candidate = ParameterVector;
  using Result = SisoResult;
  static constexpr std::size_t kCandidateNumbers = kParameterCount;
  static constexpr std::size_t kResultNumbers = kSisoMetricNumbers;

  static std::size_t samples(const Scenario& scenario) { return scenario.samples(); }
  static void run(const Scenario& scenario, std::span<const Candidate> candidates, const Options& options,
                  std::span<Result> results) {
    simulate_siso_batch(scenario, candidates, options, results);
  }
  static void write_candidate(const Candidate& candidate, std::span<double> out);
  static Candidate read_candidate(std::span<const double> in);
  static void write_result(const Result& result, std::span<double> out) { write_siso_metrics(result, out); }
  static Result read_result(std::span<const double> in) { return read_siso_metrics(in); }
};

}  // namespace fopid
