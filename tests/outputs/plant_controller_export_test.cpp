// A plant's exported controller (outputs/plant_controller_export): the C header, compiled by the C
// compiler CMake found and run on the error sequence of the simulator's loop, gives the plant input
// the simulator applied, sample for sample, and so does the library's own scalar controller
// (DiscreteSisoController, written apart from the export); both forms, with and without the
// derivative filter, with actuator limits that bind; the closed-loop check equal to the tool's cost
// to rounding, and unequal when the memory is cut short.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fopid/model/siso_plant.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/outputs/plant_controller_export.hpp"
#include "support/build_paths.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using testing_support::read_file;
using testing_support::TempDir;
using testing_support::write_file;

// Reads e_k from e.txt, one a line, and prints u_k = fopid_plant_step(e_k), one a line.
constexpr const char* kHarness = R"(#include <stdio.h>
#include "controller.h"
int main(void) {
  fopid_plant_state state;
  double e;
  FILE *in = fopen("e.txt", "r");
  if (in == NULL) return 3;
  fopid_plant_reset(&state);
  while (fscanf(in, "%lf", &e) == 1) printf("%.17g\n", fopid_plant_step(&state, e));
  fclose(in);
  return 0;
}
)";

struct Case {
  const char* name;
  const char* plant;
  SisoTask task;
  SisoControllerForm form;
  std::optional<double> filter_s;
  ParameterVector gains;
  double horizon_s;
  double sample_time_s;
};

PlantRecord record_of(const Case& c) {
  PlantRecord loop;
  loop.source = c.name;
  const SisoPlant plant = parse_siso_plant(c.plant, "plant");
  loop.scenarios = {make_siso_scenario(plant, c.task, c.horizon_s, c.sample_time_s)};
  loop.options.controller = {c.form, c.filter_s};
  loop.controller = {loop.options.controller, c.gains};
  return loop;
}

const Case kCases[] = {
    {"pi_on_a_lag", "1/(s+1)^3", SisoTask::setpoint, SisoControllerForm::fopid, std::nullopt, {1.14, 0.454, 0, 1, 1}, 30.0, 0.015},
    {"filtered_fractional_pid_saturating",
     "{\"expression\": \"exp(-0.5*s)/(2*s^0.7+1)\", \"u_min\": -0.5, \"u_max\": 1.6}",
     SisoTask::setpoint, SisoControllerForm::fopid, 0.05, {2.0, 1.2, 0.6, 0.9, 0.7}, 20.0, 0.01},
    {"series_fopid_load", "exp(-s)/(s+1)", SisoTask::load, SisoControllerForm::fopid_series, std::nullopt,
     {1.4, 1.0, 0.4, 1.1, 10}, 20.0, 0.01},
};

TEST(PlantControllerExport, TheCompiledHeaderRunsTheSimulatorsController) {
  if (std::string(FOPID_C_COMPILER).empty()) FOPID_SKIP_FOR_MISSING("a C compiler at configure time (gcc or cc; Debian: gcc)");
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    // A plant file's text is read from a file.
    TempDir dir;
    Case fixed = c;
    std::string plant_text = c.plant;
    if (plant_text.front() == '{') {
      write_file(dir.file("plant.json"), plant_text);
      plant_text = dir.file("plant.json");
      fixed.plant = plant_text.c_str();
    }
    const PlantRecord loop = record_of(fixed);
    const SisoScenario& scenario = loop.scenarios.front();
    const std::size_t samples = scenario.timing.steps + 1;
    const PlantControllerImplementation implementation = implement_plant_controller(
        loop.controller, scenario.timing.sample_time_s, samples, scenario.plant.limits, "a test");
    write_file(dir.file("controller.h"), plant_controller_c_header(loop, implementation, {"a note */ kept"}));
    write_file(dir.file("harness.c"), kHarness);
    const std::string compile = std::string(FOPID_C_COMPILER) +
                                " -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Werror -O1 -o " + dir.file("harness") +
                                " " + dir.file("harness.c") + " 2>" + dir.file("cc.err");
    ASSERT_EQ(std::system(compile.c_str()), 0) << read_file(dir.file("cc.err"));

    // The simulator's loop, direct sums (the scalar controller's order), its trace.
    SisoOptions options = loop.options;
    options.record_trace = true;
    options.fast_convolution = false;
    const SisoResult run = simulate_siso(CompiledSisoScenario(scenario), loop.controller.gains, options);
    ASSERT_FALSE(run.metrics.diverged);
    ASSERT_EQ(run.trace.size(), samples);
    std::string errors;
    for (std::size_t n = 0; n < samples; ++n) {
      char line[40];
      std::snprintf(line, sizeof line, "%.17g\n", (n == 0 ? 0.5 : 1.0) * run.trace[n].e);  // the samples
      errors += line;
    }
    write_file(dir.file("e.txt"), errors);
    const std::string execute = "cd " + dir.path().string() + " && ./harness > u.txt";
    ASSERT_EQ(std::system(execute.c_str()), 0);
    std::istringstream in(read_file(dir.file("u.txt")));
    std::vector<double> by_c;
    for (double u; in >> u;) by_c.push_back(u);
    ASSERT_EQ(by_c.size(), samples);

    DiscreteSisoController scalar(loop.controller, scenario.timing.sample_time_s, samples);
    const double low = scenario.plant.limits.min.value_or(-INFINITY), high = scenario.plant.limits.max.value_or(INFINITY);
    double largest = 0.0;
    std::size_t clipped = 0;
    for (const SisoTraceRow& row : run.trace) largest = std::max(largest, std::abs(row.u));
    // Rounding only: the sums run in other orders (and the C header under another compiler).
    const double tolerance = 1e-10 * std::max(1.0, largest);
    for (std::size_t n = 0; n < samples; ++n) {
      const double jump = n == 0 ? 0.5 : 1.0;
      const double c_n = scalar.step(jump * run.trace[n].e);
      // The header clips at the limits; the simulated start (a sample of half the jump) at half of them.
      EXPECT_NEAR(by_c[n], std::min(std::max(c_n, low), high), tolerance) << n;
      EXPECT_NEAR(jump * run.trace[n].u, std::min(std::max(c_n, jump * low), jump * high), tolerance) << n;
      if (n > 0) {
        EXPECT_NEAR(by_c[n], run.trace[n].u, tolerance) << n;
      }
      clipped += (c_n < low || c_n > high) ? 1 : 0;
    }
    if (scenario.plant.limits.max) {
      EXPECT_GT(clipped, 10u);  // the limits are exercised
    }

    // The closed loop of the export against the tool's run (FFT sums): equal to rounding.
    const PlantExportCheck check = plant_closed_loop_check(loop, implementation);
    ASSERT_EQ(check.tasks.size(), 1u);
    EXPECT_NEAR(check.tasks[0].tool_cost, simulate_siso(CompiledSisoScenario(scenario), loop.controller.gains, loop.options).cost, 0.0);
    EXPECT_LT(check.relative_difference, 1e-10) << check.summary();
    // Cut short, the controller forgets: the check shows it.
    const PlantControllerImplementation forgetful = implement_plant_controller(
        loop.controller, scenario.timing.sample_time_s, 50, scenario.plant.limits);
    EXPECT_GT(plant_closed_loop_check(loop, forgetful).relative_difference, 1e-4) << c.name;
  }
}

TEST(PlantControllerExport, WholeOrderStencilsLoseTheirTrailingZeros) {
  // A PD with a = b = 1 and Ki = 0: A = Kp + Kd (3/2, −2, 1/2)/h, three taps.
  const SisoController pd{{SisoControllerForm::fopid, std::nullopt}, {2.0, 0.0, 0.5, 1.0, 1.0}};
  const PlantControllerImplementation im = implement_plant_controller(pd, 0.1, 1000, {});
  ASSERT_EQ(im.error_kernel.size(), 3u);
  EXPECT_NEAR(im.error_kernel[0], 2.0 + 0.5 * 1.5 / 0.1, 1e-13);
  EXPECT_NEAR(im.error_kernel[1], 0.5 * -2.0 / 0.1, 1e-13);
  EXPECT_NEAR(im.error_kernel[2], 0.5 * 0.5 / 0.1, 1e-13);
  EXPECT_EQ(im.output_kernel, std::vector<double>{1.0});
}

TEST(PlantControllerExport, BadMemoryIsRefused) {
  const SisoController pi{{SisoControllerForm::fopid, std::nullopt}, {1.0, 1.0, 0.0, 1.0, 1.0}};
  try {
    implement_plant_controller(pi, 0.1, 0, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ControllerExport::memory = 0: must be in [1, 1000000]");
  }
}

}  // namespace
}  // namespace fopid
