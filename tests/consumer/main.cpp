// A program outside the fopid tree, built against the installed package: simulates the paper's
// circle with the paper's gains and checks the closed loop tracks it; runs the fast convolution
// (FFTW inside the static library: the package must find it for the link) and the loop margins.
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include <fopid/analysis/loop_margins.hpp>
#include <fopid/control/controller.hpp>
#include <fopid/control/gains.hpp>
#include <fopid/control/online_convolution.hpp>
#include <fopid/model/scenario.hpp>
#include <fopid/sim/simulate.hpp>
#include <fopid/tuning/paper_problem.hpp>

int main() {
  const fopid::CompiledScenario circle(fopid::builtin_scenario("circle"));
  const fopid::SimResult result = fopid::simulate(circle, fopid::paper_optimal_gains(), fopid::SimOptions{});
  std::printf("circle, paper's gains: IAE cost %.6g, diverged %s\n", result.cost,
              result.metrics.diverged ? "yes" : "no");
  // A step through the fast convolution sums the kernel.
  const std::vector<std::vector<double>> kernel{fopid::fused_gl_kernel(fopid::paper_optimal_gains(), 0.1, 200)};
  fopid::OnlineConvolution convolution(kernel, 1, 200);
  double u = 0.0, sum = 0.0;
  for (std::size_t k = 0; k < 200; ++k) {
    const double e = 1.0;
    convolution.step(std::span(&e, 1), std::span(&u, 1));
    sum += kernel[0][k];
  }
  const fopid::LoopMargins margins = fopid::loop_margins(
      fopid::OpenLoop(fopid::paper_optimal_gains(), fopid::LoopDomain::discrete, 0.1));
  std::printf("step response after 200 samples %.6g (kernel sum %.6g); discrete phase margin %.3g deg\n", u, sum,
              margins.phase_margin_deg.value_or(0.0));
  const bool ok = std::isfinite(result.cost) && result.cost > 0 && !result.metrics.diverged &&
                  result.metrics.final_error[0] < 0.05 && result.metrics.final_error[1] < 0.05 &&
                  std::fabs(u - sum) < 1e-12 * std::fabs(sum) + 1e-12 && margins.nyquist.stable;
  return ok ? 0 : 1;
}
