// The 16 Padula–Visioli rule controllers of the benchmark (scripts/reproduce-benchmarks.sh):
// K = T = 1, τ ∈ {0.1, 0.3, 0.5, 0.7}, set point and load, Ms targets 1.4 and 2.0, printed as
// JSON on stdout from the library's rules (control/padula_visioli_rules.hpp). The dead time is
// L = τ/(1 − τ); the program stops if L/(L + 1) does not round back to τ, since the rule's ν
// thresholds (τ < 0.1, τ < 0.4) would then be read at another τ.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "fopid/control/padula_visioli_rules.hpp"

int main() {
  using fopid::PadulaVisioliTask;
  nlohmann::json cells = nlohmann::json::array();
  for (const PadulaVisioliTask task : {PadulaVisioliTask::setpoint, PadulaVisioliTask::load}) {
    for (const double ms_target : {1.4, 2.0}) {
      for (const double tau : {0.1, 0.3, 0.5, 0.7}) {
        const double K = 1, T = 1, L = tau / (1 - tau);
        if (L / (L + T) != tau) {
          std::fprintf(stderr, "padula_visioli_cells: L/(L+T) does not round back to tau = %g\n", tau);
          return 1;
        }
        const fopid::SeriesFopidGains g = fopid::padula_visioli_gains(task, ms_target, K, T, L, "padula_visioli_cells");
        cells.push_back({{"tau", tau},
                         {"task", task == PadulaVisioliTask::setpoint ? "setpoint" : "load"},
                         {"ms_target", ms_target},
                         {"plant", {{"K", K}, {"T", T}, {"L", L}}},
                         {"gains", {{"Kp", g.Kp}, {"Ti", g.Ti}, {"Td", g.Td}, {"nu", g.nu}, {"N", g.N}}}});
      }
    }
  }
  std::cout << nlohmann::json{{"cells", cells}}.dump(1) << "\n";
  return 0;
}
