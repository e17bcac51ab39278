// The online FFT convolution against the direct Grünwald–Letnikov sum it replaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fopid/control/controller.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/control/online_convolution.hpp"
#include "fopid/tuning/paper_problem.hpp"

namespace fopid {
namespace {

constexpr double kT0 = 0.1;

std::vector<double> paper_kernel(std::size_t n) { return fused_gl_kernel(paper_optimal_gains(), kT0, n); }

// u_k = Σ_i c_{k−i} e_i, summed oldest sample first (i = 0 … k), as the head of the fast
// convolution sums.
std::vector<double> direct_convolution(const std::vector<double>& c, const std::vector<double>& e) {
  std::vector<double> u(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    double sum = 0.0;
    for (std::size_t i = 0; i <= k; ++i) sum += (k - i < c.size() ? c[k - i] : 0.0) * e[i];
    u[k] = sum;
  }
  return u;
}

// Σ_i |c_{k−i} e_i|: the scale of the rounding error of u_k.
std::vector<double> absolute_sums(const std::vector<double>& c, const std::vector<double>& e) {
  std::vector<double> s(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    long double sum = 0.0L;
    for (std::size_t i = 0; i <= k; ++i) sum += std::fabs((k - i < c.size() ? c[k - i] : 0.0) * e[i]);
    s[k] = static_cast<double>(sum);
  }
  return s;
}

// A signal that is neither smooth nor periodic, with every lag mattering.
std::vector<double> test_signal(std::size_t n, double phase) {
  std::vector<double> e(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k);
    e[k] = std::sin(0.37 * t + phase) + 0.5 * std::cos(0.011 * t * (1.0 + 0.001 * t)) + 0.01 * static_cast<double>((k * 7919) % 13);
  }
  return e;
}

// Runs one kernel over single-channel lanes: signals[lane] → outputs[lane].
std::vector<std::vector<double>> run(const std::vector<double>& kernel, const std::vector<std::vector<double>>& signals,
                                     std::size_t head = OnlineConvolution::kDefaultHeadLength,
                                     std::size_t largest_block = 0) {
  const std::size_t n = signals[0].size();
  const std::vector<std::vector<double>> kernels{kernel};
  OnlineConvolution conv(kernels, signals.size(), n, head, largest_block);
  std::vector<std::vector<double>> out(signals.size(), std::vector<double>(n));
  std::vector<double> in(signals.size()), u(signals.size());
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 0; c < signals.size(); ++c) in[c] = signals[c][k];
    conv.step(in, u);
    for (std::size_t c = 0; c < signals.size(); ++c) out[c][k] = u[c];
  }
  return out;
}

TEST(OnlineConvolution, BelowTheFirstBlockItIsTheDirectSumBitForBit) {
  for (const std::size_t head : {1u, 7u, 32u, 100u}) {
    const std::vector<double> kernel = paper_kernel(5000);
    const std::vector<double> e = test_signal(head, 0.3);
    const std::vector<double> expected = direct_convolution(kernel, e);
    const auto got = run(kernel, {e}, head);
    for (std::size_t k = 0; k < head; ++k) EXPECT_EQ(got[0][k], expected[k]) << "head " << head << ", k " << k;
  }
}

TEST(OnlineConvolution, LevelsGrowFourfoldUpToTheLargestBlockWhichTakesTheRest) {
  const std::vector<std::vector<double>> kernel{paper_kernel(36000)};
  const OnlineConvolution automatic(kernel, 3, 36000, 32);
  EXPECT_EQ(automatic.largest_block(), OnlineConvolution::automatic_largest_block(32, 36000));
  EXPECT_EQ(automatic.largest_block(), 2048u);  // blocks 32, 128, 512, 2048
  EXPECT_EQ(automatic.level_count(), 4u);
  // The largest block grows with the run (O(N log² N)), and stays below it.
  std::size_t previous = 0;
  for (const std::size_t n : {100u, 1000u, 10000u, 100000u, 1000000u}) {
    const std::size_t largest = OnlineConvolution::automatic_largest_block(32, n);
    EXPECT_GE(largest, previous);
    EXPECT_LT(largest, n);
    EXPECT_GE(32 * largest, n) << n;
    previous = largest;
  }
  const OnlineConvolution capped(kernel, 3, 36000, 32, 5000);  // rounded down to 32 × 4^3
  EXPECT_EQ(capped.largest_block(), 2048u);
  const OnlineConvolution uncapped(kernel, 3, 36000, 32, 1u << 20);  // up to 32768 < 36000
  EXPECT_EQ(uncapped.largest_block(), 32768u);
  EXPECT_EQ(uncapped.level_count(), 6u);
  EXPECT_EQ(OnlineConvolution(kernel, 3, 36000, 32, 32).level_count(), 1u);  // one uniform level
  EXPECT_EQ(OnlineConvolution(kernel, 1, 20, 32).level_count(), 0u);  // the head is everything
  EXPECT_EQ(OnlineConvolution(kernel, 1, 20, 32).largest_block(), 0u);
  const std::vector<std::vector<double>> short_kernel{paper_kernel(100)};
  EXPECT_LT(OnlineConvolution(short_kernel, 1, 36000, 32).largest_block(), 100u);  // taps 32 … 99 only
}

TEST(OnlineConvolution, ImpulseResponsesAreTheKernel) {
  const std::size_t n = 5000;
  const std::vector<double> kernel = paper_kernel(n);
  // Impulses at the start, inside the head, at block boundaries and late in the run.
  const std::vector<std::size_t> delays{0, 1, 31, 32, 33, 63, 64, 1000, 4095, 4999};
  std::vector<std::vector<double>> signals(delays.size(), std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < delays.size(); ++i) signals[i][delays[i]] = 1.0;
  const auto out = run(kernel, signals);
  double scale = 0.0;  // the largest tap the FFT levels apply
  for (std::size_t j = 32; j < n; ++j) scale = std::max(scale, std::fabs(kernel[j]));
  for (std::size_t i = 0; i < delays.size(); ++i) {
    for (std::size_t k = 0; k < n; ++k) {
      const double expected = k < delays[i] ? 0.0 : kernel[k - delays[i]];
      ASSERT_NEAR(out[i][k], expected, 1e-14 * scale) << "impulse at " << delays[i] << ", k " << k;
    }
  }
}

TEST(OnlineConvolution, StepResponseIsTheCumulativeSum) {
  const std::size_t n = 20000;
  const std::vector<double> kernel = paper_kernel(n);
  const auto out = run(kernel, {std::vector<double>(n, 1.0)});
  long double cumulative = 0.0L, absolute = 0.0L;
  for (std::size_t k = 0; k < n; ++k) {
    cumulative += kernel[k];
    absolute += std::fabs(kernel[k]);
    ASSERT_NEAR(out[0][k], static_cast<double>(cumulative), 1e-14 * static_cast<double>(absolute)) << k;
  }
}

TEST(OnlineConvolution, AgreesWithTheDirectSumForAnySignalKernelHeadAndLayout) {
  const std::size_t n = 3000;
  const std::vector<Gains> gain_sets{paper_optimal_gains(), {20, 5, 9.50682, 0, 0.67235}, {6, 0.2, 3, 1, 1},
                                     {1, 2, 0.5, 1.7, 1.9}};
  for (const Gains& g : gain_sets) {
    const std::vector<double> kernel = fused_gl_kernel(g, kT0, n);
    const std::vector<double> e = test_signal(n, g.a);
    const std::vector<double> expected = direct_convolution(kernel, e);
    const std::vector<double> scale = absolute_sums(kernel, e);
    for (const std::size_t head : {1u, 5u, 32u, 64u}) {
      // Automatic; one level of many segments (uniformly partitioned); a few; doubling to the end.
      for (const std::size_t largest : {std::size_t{0}, head, 4 * head, n}) {
        const auto got = run(kernel, {e}, head, largest);
        for (std::size_t k = 0; k < n; ++k) {
          ASSERT_NEAR(got[0][k], expected[k], 1e-14 * scale[k])
              << to_string(g) << ", head " << head << ", largest block " << largest << ", k " << k;
        }
      }
    }
  }
}

TEST(OnlineConvolution, AShortKernelIsAShortMemory) {
  const std::size_t n = 2000;
  const std::vector<double> kernel = paper_kernel(200);  // the gl_short operator's kernel
  const std::vector<double> e = test_signal(n, 1.0);
  const std::vector<double> expected = direct_convolution(kernel, e);
  const std::vector<double> scale = absolute_sums(kernel, e);
  const auto got = run(kernel, {e});
  for (std::size_t k = 0; k < n; ++k) ASSERT_NEAR(got[0][k], expected[k], 1e-14 * scale[k]) << k;
}

// Each lane does the same arithmetic whatever the other lanes hold: several candidates in one
// instance give the bits of one instance per candidate (as simulate_batch must equal simulate).
TEST(OnlineConvolution, LockStepCandidatesEqualSeparateRunsBitForBit) {
  const std::size_t n = 1500;
  const std::vector<std::vector<double>> kernels{paper_kernel(n), fused_gl_kernel({20, 5, 9.5, 0, 0.67}, kT0, n),
                                                 fused_gl_kernel({6, 0.2, 3, 1, 1}, kT0, n)};
  const std::size_t channels = 3;
  OnlineConvolution together(kernels, channels, n);
  ASSERT_EQ(together.lane_count(), 9u);
  std::vector<std::vector<double>> signals;  // lane = channel × 3 + kernel
  for (std::size_t lane = 0; lane < 9; ++lane) signals.push_back(test_signal(n, 0.1 * static_cast<double>(lane)));
  std::vector<std::vector<double>> joint(9, std::vector<double>(n));
  std::vector<double> in(9), u(9);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t lane = 0; lane < 9; ++lane) in[lane] = signals[lane][k];
    together.step(in, u);
    for (std::size_t lane = 0; lane < 9; ++lane) joint[lane][k] = u[lane];
  }
  for (std::size_t kernel = 0; kernel < 3; ++kernel) {
    std::vector<std::vector<double>> own;
    for (std::size_t c = 0; c < channels; ++c) own.push_back(signals[c * 3 + kernel]);
    const auto alone = run(kernels[kernel], own);
    for (std::size_t c = 0; c < channels; ++c) EXPECT_EQ(joint[c * 3 + kernel], alone[c]) << kernel << ", " << c;
  }
}

TEST(OnlineConvolution, ResetAndRerunAndThreadsGiveTheSameBits) {
  const std::size_t n = 4000;
  const std::vector<std::vector<double>> kernels{paper_kernel(n)};
  const std::vector<double> e = test_signal(n, 0.5);
  const auto once = run(kernels[0], {e});
  OnlineConvolution conv(kernels, 1, n);
  std::vector<double> again(n);
  for (int pass = 0; pass < 2; ++pass) {
    conv.reset();
    EXPECT_EQ(conv.samples(), 0u);
    for (std::size_t k = 0; k < n; ++k) conv.step(std::span(&e[k], 1), std::span(&again[k], 1));
    EXPECT_EQ(again, once[0]) << "pass " << pass;
  }
  // Instances planning and running in several threads at once (FFTW's planner is locked).
  std::vector<std::vector<double>> threaded(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < threaded.size(); ++t) {
    threads.emplace_back([&, t] { threaded[t] = run(kernels[0], {e}, 8 + t)[0]; });
  }
  for (auto& thread : threads) thread.join();
  for (std::size_t t = 0; t < threaded.size(); ++t) EXPECT_EQ(threaded[t], run(kernels[0], {e}, 8 + t)[0]);
}

// The idealised closed loop of docs/model.md §10 on three channels (a double integrator each, the
// acceleration held over the sample), driven by a moving reference and an input disturbance so
// that every lag of the 36 000-sample kernel matters. The error at each sample depends on every
// earlier output: only an online convolution can run it.
struct LoopCosts {
  std::array<double, 3> iae{}, ise{};
};

template <class Convolve>
LoopCosts closed_loop(std::size_t n, Convolve&& convolve) {
  std::array<double, 3> position{0.3, -0.2, 0.5}, velocity{};
  LoopCosts costs;
  std::array<double, 3> e{}, u{};
  for (std::size_t k = 0; k < n; ++k) {
    const double t = kT0 * static_cast<double>(k);
    const std::array<double, 3> reference{0.1 * t, std::sin(0.1 * t), 0.2 * std::sin(0.013 * t)};
    const std::array<double, 3> disturbance{0.05 * std::sin(2.0 * t), 0.02 * std::cos(0.7 * t), 0.01};
    for (std::size_t c = 0; c < 3; ++c) e[c] = reference[c] - position[c];
    convolve(e, u);
    for (std::size_t c = 0; c < 3; ++c) {
      costs.iae[c] += kT0 * std::fabs(e[c]);
      costs.ise[c] += kT0 * e[c] * e[c];
      const double acceleration = u[c] + disturbance[c];
      position[c] += kT0 * velocity[c] + 0.5 * kT0 * kT0 * acceleration;
      velocity[c] += kT0 * acceleration;
    }
  }
  return costs;
}

TEST(OnlineConvolution, ClosedLoopCostsOfThePaperKernelOver36000SamplesMatchTheDirectSum) {
  const std::size_t n = 36000;
  const std::vector<double> kernel = paper_kernel(n);
  std::array<std::vector<double>, 3> history;
  for (auto& h : history) h.reserve(n);
  const LoopCosts direct = closed_loop(n, [&](const std::array<double, 3>& e, std::array<double, 3>& u) {
    for (std::size_t c = 0; c < 3; ++c) {
      history[c].push_back(e[c]);
      const std::size_t k = history[c].size() - 1;
      double sum = 0.0;
      for (std::size_t i = 0; i <= k; ++i) sum += kernel[k - i] * history[c][i];
      u[c] = sum;
    }
  });
  const std::vector<std::vector<double>> kernels{kernel};
  OnlineConvolution conv(kernels, 3, n);
  const LoopCosts fast = closed_loop(n, [&](const std::array<double, 3>& e, std::array<double, 3>& u) { conv.step(e, u); });
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_GT(direct.iae[c], 0.01);
    EXPECT_NEAR(fast.iae[c], direct.iae[c], 1e-12 * direct.iae[c]) << "channel " << c;
    EXPECT_NEAR(fast.ise[c], direct.ise[c], 1e-12 * direct.ise[c]) << "channel " << c;
  }
}

TEST(OnlineConvolution, RefusesBadArguments) {
  const std::vector<std::vector<double>> none;
  const std::vector<std::vector<double>> one{{1.0, 2.0}};
  const std::vector<std::vector<double>> bad{{1.0, std::nan("")}};
  EXPECT_THROW(OnlineConvolution(none, 1, 10), std::invalid_argument);
  EXPECT_THROW(OnlineConvolution(one, 0, 10), std::invalid_argument);
  EXPECT_THROW(OnlineConvolution(one, 1, 0), std::invalid_argument);
  EXPECT_THROW(OnlineConvolution(one, 1, 10, 0), std::invalid_argument);
  EXPECT_THROW(OnlineConvolution(one, 1, 10, 8, 4), std::invalid_argument);
  EXPECT_THROW(OnlineConvolution(bad, 1, 10), std::invalid_argument);
  OnlineConvolution conv(one, 2, 3);
  std::array<double, 2> in{1.0, 1.0}, out{};
  std::array<double, 1> wrong{};
  EXPECT_THROW(conv.step(wrong, out), std::invalid_argument);
  for (int k = 0; k < 3; ++k) conv.step(in, out);
  EXPECT_EQ(out[0], 3.0);  // c_0 + c_1 (+ c_2 = 0, past the kernel's end)
  EXPECT_THROW(conv.step(in, out), std::logic_error);
}

}  // namespace
}  // namespace fopid
