// A program outside the fopid tree, built against the installed package: simulates the paper's
// circle with the paper's gains and checks the closed loop tracks it.
#include <cmath>
#include <cstdio>

#include <fopid/control/gains.hpp>
#include <fopid/model/scenario.hpp>
#include <fopid/sim/simulate.hpp>
#include <fopid/tuning/paper_problem.hpp>

int main() {
  const fopid::CompiledScenario circle(fopid::builtin_scenario("circle"));
  const fopid::SimResult result = fopid::simulate(circle, fopid::paper_optimal_gains(), fopid::SimOptions{});
  std::printf("circle, paper's gains: IAE cost %.6g, diverged %s\n", result.cost,
              result.metrics.diverged ? "yes" : "no");
  const bool ok = std::isfinite(result.cost) && result.cost > 0 && !result.metrics.diverged &&
                  result.metrics.final_error[0] < 0.05 && result.metrics.final_error[1] < 0.05;
  return ok ? 0 : 1;
}
