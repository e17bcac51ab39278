// What a real loop adds (docs/model.md §11) in the standalone controller: the latency delays the
// torques by exactly L samples, the rate limit bounds each step by R T0, the derivative filter is
// the backward-difference low-pass of its closed form; off, each changes no bit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "fopid/control/controller.hpp"
#include "fopid/control/loop_elements.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;

constexpr double kT0 = 0.1;
const Gains kGains{6.5, 0.8, 3.1, 0.6, 0.7};

// The paper-law torques of a fixed open-loop error sequence (no plant), sample by sample.
std::vector<WheelTorques> open_loop_torques(const LoopElements& loop, std::size_t samples,
                                            FractionalMethod method = FractionalMethod::gl,
                                            std::optional<double> tau_max = std::nullopt) {
  Robot robot;
  robot.tau_max_N_m = tau_max;
  FractionalSettings fractional;
  fractional.method = method;
  fractional.memory_length = 40;
  fractional.block_length = 7;
  fractional.oustaloup_order = 6;
  FopidController controller(robot, kGains, kT0, fractional, samples, loop);
  std::vector<WheelTorques> out;
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * kT0;
    const RobotState state{0.1 * t, 0.2, 0.3 + 0.02 * t, 0.1, 0.05 * std::sin(t)};
    out.push_back(controller.step({0.2 * std::cos(0.4 * t), 0.1 * std::sin(0.3 * t) - 0.05, 0.3 * std::exp(-0.2 * t)},
                                  state, std::cos(state.theta), std::sin(state.theta), {0.01, -0.02, 0.001}));
  }
  return out;
}

const FractionalMethod kMethods[] = {FractionalMethod::gl, FractionalMethod::gl_short, FractionalMethod::gl_blocked,
                                     FractionalMethod::gl_fft, FractionalMethod::oustaloup};

TEST(LoopElements, ALatencyDelaysTheTorquesByExactlyItsSamplesWithZerosBefore) {
  for (const FractionalMethod method : kMethods) {
    const std::vector<WheelTorques> plain = open_loop_torques({}, 200, method);
    for (const int latency : {1, 3, 17}) {
      LoopElements loop;
      loop.latency_samples = latency;
      const std::vector<WheelTorques> delayed = open_loop_torques(loop, 200, method);
      for (std::size_t k = 0; k < delayed.size(); ++k) {
        const auto L = static_cast<std::size_t>(latency);
        const WheelTorques expected = k >= L ? plain[k - L] : WheelTorques{};
        ASSERT_EQ(delayed[k].right, expected.right) << to_string(method) << " L " << latency << " k " << k;
        ASSERT_EQ(delayed[k].left, expected.left) << to_string(method) << " L " << latency << " k " << k;
      }
    }
  }
}

TEST(LoopElements, TheRateLimitBoundsEveryStepAndRampsAStepAtExactlyItsRate) {
  const std::vector<WheelTorques> plain = open_loop_torques({}, 300);
  LoopElements loop;
  loop.torque_rate_limit_N_m_s = 0.02;  // 0.002 N m a sample
  const std::vector<WheelTorques> limited = open_loop_torques(loop, 300);
  const double step = 0.02 * kT0;
  WheelTorques previous{};
  bool bound = false;
  for (std::size_t k = 0; k < limited.size(); ++k) {
    // Each wheel: the command clamped into [previous − R T0, previous + R T0].
    const double right = std::min(std::max(plain[k].right, previous.right - step), previous.right + step);
    const double left = std::min(std::max(plain[k].left, previous.left - step), previous.left + step);
    ASSERT_EQ(limited[k].right, right) << k;
    ASSERT_EQ(limited[k].left, left) << k;
    ASSERT_LE(std::abs(limited[k].right - previous.right), step * (1 + 1e-15)) << k;
    bound = bound || limited[k].right != plain[k].right;
    previous = limited[k];
  }
  EXPECT_TRUE(bound) << "the limit never acted: the test checks nothing";
  // From rest, a larger first command is reached one R T0 at a time: the first torque is R T0.
  ASSERT_GT(std::abs(plain[0].right), step);
  EXPECT_NEAR(std::abs(limited[0].right), step, 1e-15);

  // A limit no command reaches changes no bit.
  loop.torque_rate_limit_N_m_s = 1e6;
  const std::vector<WheelTorques> loose = open_loop_torques(loop, 300);
  for (std::size_t k = 0; k < loose.size(); ++k) ASSERT_EQ(loose[k].right, plain[k].right) << k;
}

TEST(LoopElements, TheFilteredDerivativeOfARampIsItsClosedForm) {
  // Kd D^1 of the ramp e_k = k T0 is the backward difference: d_0 = 0, d_k = 1 after; filtered,
  // D_k = p D_{k−1} + (1 − p) d_k = 1 − p^k (docs/model.md §11).
  for (const double tau_f : {0.05, 0.3, 2.0}) {
    LoopElements loop;
    loop.derivative_filter_s = tau_f;
    FopidController controller(Robot{}, Gains{0, 0, 1, 1, 1}, kT0, FractionalSettings{}, 100, loop);
    const double p = tau_f / (tau_f + kT0);
    for (std::size_t k = 0; k < 100; ++k) {
      const double e = static_cast<double>(k) * kT0;
      const double u = controller.update({e, 0.0, 0.0})[0];
      EXPECT_NEAR(u, 1.0 - std::pow(p, static_cast<double>(k)), 1e-12) << tau_f << " " << k;
    }
  }
}

TEST(LoopElements, AFilterOfAlmostNoTimeIsTheUnfilteredControllerToRounding) {
  for (const FractionalMethod method : kMethods) {
    LoopElements loop;
    loop.derivative_filter_s = 1e-12;
    const std::vector<WheelTorques> plain = open_loop_torques({}, 150, method);
    const std::vector<WheelTorques> filtered = open_loop_torques(loop, 150, method);
    for (std::size_t k = 0; k < plain.size(); ++k) {
      ASSERT_NEAR(filtered[k].right, plain[k].right, 1e-9 * (1 + std::abs(plain[k].right))) << to_string(method) << k;
    }
  }
}

TEST(LoopElements, TheFilterSmoothsTheDerivativeOnlyAndTheSplitKernelSumsToTheFusedOne) {
  const SplitKernel split = split_gl_kernel(kGains, kT0, 64);
  const std::vector<double> fused = fused_gl_kernel(kGains, kT0, 64);
  for (std::size_t j = 0; j < 64; ++j) {
    EXPECT_NEAR(split.proportional_integral[j] + split.derivative[j], fused[j], 1e-13 * (1 + std::abs(fused[j]))) << j;
  }
  // Kd = 0: the filter has nothing to smooth, and the controller is the unfiltered one.
  LoopElements loop;
  loop.derivative_filter_s = 0.5;
  const Gains no_derivative{5, 1, 0, 0.5, 0.5};
  FopidController filtered(Robot{}, no_derivative, kT0, FractionalSettings{}, 50, loop);
  FopidController plain(Robot{}, no_derivative, kT0, FractionalSettings{}, 50);
  for (int k = 0; k < 50; ++k) {
    const std::array<double, 3> e = {std::sin(0.1 * k), 0.2, -0.1};
    const double a = filtered.update(e)[0], b = plain.update(e)[0];
    EXPECT_NEAR(a, b, 1e-13 * (1 + std::abs(b))) << k;
  }
}

TEST(LoopElements, AllOffChangesNoBitOfAnyOperator) {
  for (const FractionalMethod method : kMethods) {
    const std::vector<WheelTorques> a = open_loop_torques({}, 120, method, 0.05);
    LoopElements off;
    off.latency_samples = 0;
    off.derivative_filter_s = 0.0;
    const std::vector<WheelTorques> b = open_loop_torques(off, 120, method, 0.05);
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].right, b[k].right) << to_string(method) << k;
  }
}

TEST(LoopElements, ResetForgetsTheFilterAndTheTorquesInFlight) {
  LoopElements loop;
  loop.derivative_filter_s = 0.2;
  loop.latency_samples = 2;
  loop.torque_rate_limit_N_m_s = 0.3;
  FopidController controller(Robot{}, kGains, kT0, FractionalSettings{}, 20, loop);
  std::vector<WheelTorques> first, again;
  for (int k = 0; k < 10; ++k) first.push_back(controller.step({0.1, 0.2, 0.3}, RobotState{}, 1.0, 0.0, {0, 0, 0}));
  controller.reset();
  for (int k = 0; k < 10; ++k) again.push_back(controller.step({0.1, 0.2, 0.3}, RobotState{}, 1.0, 0.0, {0, 0, 0}));
  for (int k = 0; k < 10; ++k) EXPECT_EQ(first[k].right, again[k].right) << k;
}

TEST(LoopElements, BadElementsAreRefusedNamingTheField) {
  const auto refused = [](LoopElements loop, const std::string& message) {
    EXPECT_THAT([&] { loop.validate(); }, ::testing::ThrowsMessage<InputError>(HasSubstr(message)));
  };
  LoopElements loop;
  loop.derivative_filter_s = -0.1;
  refused(loop, "LoopElements::derivative_filter_s = -0.1: must be a finite number >= 0");
  loop = {};
  loop.derivative_filter_s = std::nan("");
  refused(loop, "LoopElements::derivative_filter_s = nan");
  loop = {};
  loop.latency_samples = -1;
  refused(loop, "LoopElements::latency_samples = -1: must be in [0, 1000] (whole samples)");
  loop.latency_samples = 1001;
  refused(loop, "LoopElements::latency_samples = 1001");
  loop = {};
  loop.torque_rate_limit_N_m_s = 0.0;
  refused(loop, "LoopElements::torque_rate_limit_N_m_s = 0: must be a finite number > 0");
  EXPECT_THROW(FopidController(Robot{}, kGains, kT0, FractionalSettings{}, 5, loop), InputError);
}

}  // namespace
}  // namespace fopid
