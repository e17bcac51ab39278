// The exported controller in closed loop (issue 20, item 2): the C header, compiled by the C
// compiler CMake found and loaded into this test, drives the simulator's plant
// (simulate_controller) and reproduces the tool's cost to 1e-9 relative in double, for every
// operator and both laws, with and without the loop elements; in double and in float it computes
// the bits of ExportedController, which `export` measures the float loss with.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "fopid/control/exported_controller.hpp"
#include "fopid/outputs/controller_export.hpp"
#include "fopid/sim/controller_loop.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using testing_support::read_file;
using testing_support::TempDir;
using testing_support::write_file;

// Exposes the header's controller through two plain functions: the reference and the measured
// state in double (as a robot's software has them), the law's error formed in double and handed
// over in the header's type, as ExportedController::control does.
const char* kHarness = R"(#include "fopid_controller.h"

static fopid_controller controller;

void harness_reset(void) { fopid_reset(&controller); }

/* in: q_d[3], dq_d[3], ddq_d[3], x, y, theta, v, omega; out: tau_right, tau_left */
void harness_step(const double in[14], double out[2]) {
  fopid_real tau_right, tau_left;
#if FOPID_OFFSET_POINT
  fopid_real q[3], dq[3], ddq[3];
  int i;
  for (i = 0; i < 3; ++i) {
    q[i] = (fopid_real)in[i];
    dq[i] = (fopid_real)in[3 + i];
    ddq[i] = (fopid_real)in[6 + i];
  }
  fopid_offset_point_step(&controller, q, dq, ddq, (fopid_real)in[9], (fopid_real)in[10], (fopid_real)in[11],
                          (fopid_real)in[12], (fopid_real)in[13], &tau_right, &tau_left);
#else
  fopid_real e[3], acc[3];
  e[0] = (fopid_real)(in[0] - in[9]);
  e[1] = (fopid_real)(in[1] - in[10]);
  e[2] = fopid_wrap_angle((fopid_real)(in[2] - in[11]));
  acc[0] = (fopid_real)in[6];
  acc[1] = (fopid_real)in[7];
  acc[2] = (fopid_real)in[8];
  fopid_step(&controller, e, (fopid_real)in[11], (fopid_real)in[13], acc, &tau_right, &tau_left);
#endif
  out[0] = tau_right;
  out[1] = tau_left;
}
)";

// A compiled header, loaded.
class CompiledHeader {
 public:
  CompiledHeader(const std::string& header, const TempDir& dir) {
    write_file(dir.file("fopid_controller.h"), header);
    write_file(dir.file("harness.c"), kHarness);
    const std::string library = dir.file("libharness.so");
    const std::string command = std::string(FOPID_C_COMPILER) +
                                " -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Werror -O1 -shared -fPIC -o " + library +
                                " " + dir.file("harness.c") + " -lm 2>" + dir.file("cc.err");
    compiled_ = std::system(command.c_str()) == 0;
    errors_ = read_file(dir.file("cc.err"));
    if (!compiled_) return;
    handle_ = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ == nullptr) return;
    reset_ = reinterpret_cast<void (*)()>(dlsym(handle_, "harness_reset"));
    step_ = reinterpret_cast<void (*)(const double*, double*)>(dlsym(handle_, "harness_step"));
  }
  ~CompiledHeader() {
    if (handle_ != nullptr) dlclose(handle_);
  }
  CompiledHeader(const CompiledHeader&) = delete;
  CompiledHeader& operator=(const CompiledHeader&) = delete;

  bool loaded() const { return reset_ != nullptr && step_ != nullptr; }
  const std::string& errors() const { return errors_; }

  // The closed loop of the compiled controller on one scenario.
  SimResult run(const CompiledScenario& compiled, const SimOptions& options) const {
    reset_();
    return simulate_controller(
        compiled,
        [this](const ReferencePoint& ref, const RobotState& s) {
          const double in[14] = {ref.q[0], ref.q[1], ref.q[2], ref.dq[0], ref.dq[1], ref.dq[2], ref.ddq[0],
                                 ref.ddq[1], ref.ddq[2], s.x,      s.y,      s.theta,  s.v,       s.omega};
          double out[2];
          step_(in, out);
          return WheelTorques{out[0], out[1]};
        },
        options);
  }

 private:
  bool compiled_ = false;
  std::string errors_;
  void* handle_ = nullptr;
  void (*reset_)() = nullptr;
  void (*step_)(const double*, double*) = nullptr;
};

struct Case {
  FractionalMethod method;
  ControlStructure law;
  bool loop_elements;  // filter, latency, rate limit and a torque limit
};

std::string name_of(const Case& c) {
  return std::string(to_string(c.method)) + "_" + std::string(to_string(c.law)) + (c.loop_elements ? "_loop" : "");
}

SimOptions options_of(const Case& c) {
  SimOptions options;
  options.fractional.method = c.method;
  // gl_blocked: (N − 100) is a multiple of 10 for every paper scenario, so the export's whole
  // last block is the simulator's (export.hpp).
  options.fractional.memory_length = 100;
  options.fractional.block_length = 10;
  options.fractional.oustaloup_order = 12;
  options.fractional.band_high_rad_s = 20;
  options.controller.structure = c.law;
  if (c.loop_elements) {
    options.loop.derivative_filter_s = 0.05;
    options.loop.latency_samples = 1;
    options.loop.torque_rate_limit_N_m_s = 5.0;
    // A latency costs the offset point's nonlinear cancellation more: a longer look-ahead.
    if (c.law == ControlStructure::offset_point) options.controller.lookahead_m = 0.3;
  }
  return options;
}

std::vector<Scenario> scenarios_of(const Case& c) {
  std::vector<Scenario> scenarios;
  for (const std::string& id : paper_scenario_ids()) {
    scenarios.push_back(builtin_scenario(id));
    if (c.loop_elements) scenarios.back().robot.tau_max_N_m = 1.0;
  }
  return scenarios;
}

// Gains whose runs converge on every scenario (a diverging run amplifies rounding exponentially).
Gains gains_of(const Case& c) {
  if (c.law == ControlStructure::offset_point) return c.loop_elements ? Gains{3, 0.3, 3, 0.9, 0.8} : Gains{4, 0.5, 4, 0.9, 0.8};
  return c.loop_elements ? Gains{4, 0.5, 4, 0.9, 0.8} : paper_optimal_gains();
}

class ExportedInClosedLoop : public ::testing::TestWithParam<Case> {};

TEST_P(ExportedInClosedLoop, TheCompiledHeaderReproducesTheToolsCostInDoubleAndTheEmulationsBitsInBoth) {
  if (std::string(FOPID_C_COMPILER).empty()) FOPID_SKIP_FOR_MISSING("a C compiler at configure time (gcc or cc; Debian: gcc)");
  const Case c = GetParam();
  const SimOptions options = options_of(c);
  const std::vector<Scenario> scenarios = scenarios_of(c);
  const Gains gains = gains_of(c);
  std::size_t longest = 0;
  for (const Scenario& s : scenarios) longest = std::max(longest, s.sample_count());
  for (const Precision precision : {Precision::double_precision, Precision::single_precision}) {
    SCOPED_TRACE(std::string(to_string(precision)));
    const ControllerImplementation im = implementation_for(gains, scenarios, options, longest, precision, "test");
    TempDir dir;
    const CompiledHeader header(controller_c_header(im), dir);
    ASSERT_TRUE(header.loaded()) << header.errors();
    double tool = 0, compiled = 0;
    for (const Scenario& s : scenarios) {
      const CompiledScenario scenario(s);
      const SimResult by_tool = simulate(scenario, gains, options);
      ASSERT_FALSE(by_tool.metrics.diverged) << s.id;
      const SimResult by_c = header.run(scenario, options);
      // The emulation is the C code in C++: the same operations, the same bits.
      const double emulated = precision == Precision::single_precision
                                  ? simulate_controller(scenario,
                                                        [e = std::make_shared<ExportedController<float>>(im)](
                                                            const ReferencePoint& r, const RobotState& st) {
                                                          const auto t = e->control(r, st);
                                                          return WheelTorques{t[0], t[1]};
                                                        },
                                                        options)
                                        .cost
                                  : simulate_controller(scenario,
                                                        [e = std::make_shared<ExportedController<double>>(im)](
                                                            const ReferencePoint& r, const RobotState& st) {
                                                          const auto t = e->control(r, st);
                                                          return WheelTorques{t[0], t[1]};
                                                        },
                                                        options)
                                        .cost;
      EXPECT_EQ(by_c.cost, emulated) << s.id;
      if (precision == Precision::double_precision) {
        EXPECT_NEAR(by_c.cost, by_tool.cost, 1e-9 * by_tool.cost) << s.id;
      }
      tool += by_tool.cost;
      compiled += by_c.cost;
    }
    // What `export` prints and records: the same closed loop.
    const ClosedLoopCheck check = closed_loop_check(gains, im, scenarios, options);
    EXPECT_EQ(check.tool_cost, tool);
    EXPECT_EQ(check.exported_cost, compiled);
    EXPECT_EQ(check.relative_difference, std::abs(compiled - tool) / tool);
    if (precision == Precision::double_precision) EXPECT_LT(check.relative_difference, 1e-9);
  }
}

std::vector<Case> every_case() {
  std::vector<Case> out;
  for (const FractionalMethod m : {FractionalMethod::gl, FractionalMethod::gl_fft, FractionalMethod::gl_short,
                                   FractionalMethod::gl_blocked, FractionalMethod::oustaloup}) {
    for (const ControlStructure law : {ControlStructure::paper, ControlStructure::offset_point}) {
      out.push_back({m, law, false});
      out.push_back({m, law, true});
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryOperatorAndLaw, ExportedInClosedLoop, ::testing::ValuesIn(every_case()),
                         [](const ::testing::TestParamInfo<Case>& info) { return name_of(info.param); });

}  // namespace
}  // namespace fopid
