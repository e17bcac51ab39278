#pragma once
// The closed loop of a transfer-function plant (docs/plants.md): the controller (siso_controller)
// on e = r − y, its output clipped to the plant's actuator limits, plus the task's load d, delayed
// by the dead time, into the plant:
//
//   e = r − y,   u = sat(C e),   v = u + d,   y = G(s) v   (G with its e^{−Ls})
//
// from rest, with a unit step of r (setpoint task) or of d (load task) at t = 0. Every operator —
// the plant's fractional or whole powers of s, the controller's integral, derivative, filter and
// lead-lag — is the second-order convolution quadrature of convolution_quadrature.hpp on its full
// memory, the dead time an exact delay of L/h steps; with no dead time the loop is algebraic at
// each step (y_n depends on u_n), solved exactly (it is linear in u_n, and the limits' clip keeps
// the solution unique). No Oustaloup approximation. Second order in h (measured 1.9–2.3 against
// exact references: integer-order loops, 1/(s^1/2 + 1) under P control), falling towards 1 + γ as
// h → 0 where fractional terms make the response start like t^γ with γ < 1 (the fluid tank:
// 2.8, then 1.75); docs/plants.md §5, tests/sim/siso_simulate_test.cpp,
// tests/sim/siso_independent_test.cpp.
//
// simulate_siso_batch runs up to kSimulationLanes candidates in lock-step (one vector pass over
// the samples; the kernels and histories interleaved by lane as the robot's lanes are), each lane
// the same IEEE operations as a run of its own: the batch equals the single runs bit for bit. A
// lane that diverges is retired (its histories zeroed, so the others' registers see no NaN).
#include <cstddef>
#include <span>
#include <vector>

#include "fopid/control/gains.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/sim/cost.hpp"
#include "fopid/sim/siso_metrics.hpp"
#include "fopid/sim/siso_scenario.hpp"

namespace fopid {

struct SisoOptions {
  SisoControllerSpec controller;   // the form and the derivative filter; the gains are per run
  Criterion criterion = Criterion::iae;
  double error_cap = 1000.0;       // |e| cap and divergence threshold, in the plant output's units; > 0
  bool record_trace = false;       // keep one SisoTraceRow per sample
  // The full-memory sums (kernels longer than 64 taps) by the online FFT convolution
  // (control/online_convolution: O(N log² N) a run, equal to the direct sums to ~1e-14 relative);
  // false: the direct sums, in the order of the scalar DiscreteSisoController (its bits).
  bool fast_convolution = true;

  // Throws InputError naming the option.
  void validate() const;
};

// One sample of a run (right limits at t = 0⁺).
struct SisoTraceRow {
  double t, r, y, e, u, d;  // s; reference, output, error, plant input after the limits, load
};

struct SisoResult {
  SisoMetrics metrics;
  double cost = 0.0;  // metrics.value(options.criterion)
  std::vector<SisoTraceRow> trace;
};

// Throws InputError for bad options or gains (SisoController::validate).
SisoResult simulate_siso(const CompiledSisoScenario& scenario, const ParameterVector& gains, const SisoOptions& options);

// results[i] = simulate_siso(scenario, gains[i], options), bit for bit, for any number of gains.
void simulate_siso_batch(const CompiledSisoScenario& scenario, std::span<const ParameterVector> gains,
                         const SisoOptions& options, std::span<SisoResult> results);

}  // namespace fopid
