// The accuracy side of the fractional operators' trade-off: for each setting, the largest
// relative cost difference against full-memory GL over the five scenarios, for the paper's gains
// and for our two optima (deterministic; the speed side is build/tuning_bench). Prints a
// Markdown table. Run: build/fractional_tradeoff_bench
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fopid/model/scenario.hpp"
#include "fopid/sim/simulate.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace {

struct Setting {
  std::string name;
  fopid::FractionalSettings fractional;
};

std::vector<Setting> settings() {
  std::vector<Setting> out;
  out.push_back({"gl (full memory)", {}});
  for (int length : {25, 50, 100, 200, 400, 800}) {
    fopid::FractionalSettings f;
    f.method = fopid::FractionalMethod::gl_short;
    f.memory_length = length;
    out.push_back({"gl_short, " + std::to_string(length) + " samples", f});
  }
  for (const auto& [length, block] : {std::pair{50, 5}, std::pair{100, 10}, std::pair{100, 25}, std::pair{200, 25}}) {
    fopid::FractionalSettings f;
    f.method = fopid::FractionalMethod::gl_blocked;
    f.memory_length = length;
    f.block_length = block;
    out.push_back({"gl_blocked, " + std::to_string(length) + " exact + blocks of " + std::to_string(block), f});
  }
  // Oustaloup approximates s^α, not GL's discrete operator: the match depends on the band's
  // high end relative to the Nyquist frequency (31.4 rad/s here), as the rows show.
  for (const double high : {10.0, 20.0}) {
    for (int order : {4, 8, 12}) {
      fopid::FractionalSettings f;
      f.method = fopid::FractionalMethod::oustaloup;
      f.oustaloup_order = order;
      f.band_low_rad_s = 1e-3;
      f.band_high_rad_s = high;
      char name[80];
      std::snprintf(name, sizeof name, "oustaloup, N = %d, [0.001, %g] rad/s", order, high);
      out.push_back({name, f});
    }
  }
  return out;
}

struct GainsCase {
  const char* name;
  fopid::Gains gains;
  bool torque_limited;
};

const GainsCase kCases[] = {
    {"paper", fopid::paper_optimal_gains(), false},
    // The optima as pinned in tests/sim/regression_test.cpp.
    {"ea optimum", {20, 5, 9.5068304510184056, 3.0943804479733745e-14, 0.67235029850521533}, false},
    {"ea optimum, tau_max 0.5",
     {1.8408417196936167, 0.59892012866589139, 9.9954797440901526, 0.3358506451081264, 0.28606808092064229},
     true},
};

std::vector<double> scenario_costs(const fopid::Gains& g, const fopid::FractionalSettings& f, bool limited) {
  fopid::SimOptions options;
  options.fractional = f;
  std::vector<double> costs;
  for (fopid::Scenario s : fopid::resolve_scenarios("all")) {
    if (limited) s.robot.tau_max_N_m = 0.5;
    costs.push_back(fopid::simulate(fopid::CompiledScenario(s), g, options).cost);
  }
  return costs;
}

}  // namespace

int main() {
  std::vector<std::vector<double>> reference;
  for (const GainsCase& c : kCases) reference.push_back(scenario_costs(c.gains, {}, c.torque_limited));
  std::printf("| operator setting | max rel. cost error: paper gains | ea optimum | ea optimum, tau_max 0.5 |\n");
  std::printf("|---|---|---|---|\n");
  for (const Setting& s : settings()) {
    std::printf("| %s", s.name.c_str());
    for (std::size_t i = 0; i < std::size(kCases); ++i) {
      const std::vector<double> costs = scenario_costs(kCases[i].gains, s.fractional, kCases[i].torque_limited);
      double worst = 0.0;
      for (std::size_t k = 0; k < costs.size(); ++k) {
        worst = std::max(worst, std::abs(costs[k] - reference[i][k]) / reference[i][k]);
      }
      std::printf(" | %.2e", worst);
    }
    std::printf(" |\n");
  }
  return 0;
}
