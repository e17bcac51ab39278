#pragma once
// Tuning a controller for a transfer-function plant (docs/plants.md, "Tuning"): the cost of a
// candidate is the criterion summed over its tasks' closed-loop runs (sim/siso_simulate), run in
// lock-step batches of kSimulationLanes on `threads` threads; every batch is the same IEEE
// operations whatever the thread count, so a run is bit for bit the same on any number of threads.
//
// With a largest sensitivity, a candidate is feasible when the continuous loop C(jω)G(jω) is
// Nyquist-stable with its stability decided and Ms <= max_sensitivity (analysis/plant_loop, on a
// base grid of 25 points a decade); an
// infeasible one is charged, as the robot's constraints are (stability_constraints.hpp),
//     ceiling + 1 + violation,   violation = max(0, Ms / max Ms − 1), 1000 if Ms is infinite or
//                                the loop not stable,
// `ceiling` the sum over the tasks of the largest cost a run can have (|e| = error cap at every
// sample), so every infeasible candidate ranks after every feasible one.
//
// The box (plant_default_bounds): with g = |G(j/τ)| (the plant's gain at its time scale τ,
// sim/siso_scenario.hpp) — fopid: Kp in [0, 10/g], Ki in [0, 10/(g τ)], Kd in [0, 10 τ/g], a and b
// in [0.5, 1.5]; fopid_series: Kp in [0, 10/g], Ti in [τ/100, 10 τ], Td in [0, 10 τ], nu in
// [0.5, 1.5], N in [1, 100]. The user's box replaces any of these, of any sign the form allows.
#include <optional>
#include <string>
#include <vector>

#include "fopid/control/siso_controller.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "fopid/tuning/problem.hpp"

namespace fopid {

Bounds plant_default_bounds(const TransferFunction& plant, SisoControllerForm form);

// `text` ("Kp=-0.01:0.1,a=0.5:1", the form's names) applied on top of `bounds`, and `fixed`
// ("Kd=0,b=1") collapsing those boxes to the values; then every bound checked: finite, lower <=
// upper, and the form's rule (siso_parameter_rule_error). Throws InputError naming the field
// (PlantTuning::bounds, PlantTuning::fixed) and the parameter.
Bounds plant_bounds(Bounds bounds, SisoControllerForm form, const std::string& text, const std::string& fixed);

class PlantTuningProblem : public Problem {
 public:
  // Throws InputError for bad scenarios, options, threads (>= 1) or a max_sensitivity outside
  // (1, 1000].
  PlantTuningProblem(const std::vector<SisoScenario>& scenarios, SisoOptions options, Bounds bounds,
                     std::int64_t budget, int threads, std::optional<double> max_sensitivity);

  // The tasks' runs of one candidate (metrics of the best point, for the result).
  std::vector<SisoResult> simulate(const ParameterVector& gains) const;
  double ceiling() const { return ceiling_; }

 protected:
  void evaluate_batch(std::span<const ParameterVector> points, std::span<double> costs) override;

 private:
  std::vector<CompiledSisoScenario> scenarios_;
  SisoOptions options_;
  int threads_;
  std::optional<double> max_sensitivity_;
  double ceiling_ = 0.0;
};

}  // namespace fopid
