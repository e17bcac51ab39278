// The fractional sums of one long run: the online FFT convolution (OnlineConvolution) against the
// direct full-memory sum the controller does today (FopidController::update), on the three
// channels of the paper's law with the paper's gains. Each iteration is a whole run: the kernel,
// the instance (its spectra) and N samples. Run: build/online_convolution_bench (bench/README.md).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "fopid/control/controller.hpp"
#include "fopid/control/online_convolution.hpp"
#include "fopid/model/plant.hpp"
#include "fopid/support/angles.hpp"

#include "bench_support.hpp"

namespace {

constexpr double kT0 = 0.1;

// A closed-loop-like error on three channels: a decaying transient and a persistent wobble.
std::array<double, 3> error_at(std::size_t k, std::size_t lane) {
  const double t = kT0 * static_cast<double>(k);
  const double phase = 0.7 * static_cast<double>(lane);
  return {std::exp(-0.2 * t) * std::sin(3.2 * t + phase) + 0.01 * std::sin(0.05 * t),
          0.5 * std::exp(-0.1 * t) * std::cos(2.0 * t + phase) + 0.002 * std::cos(2.0 * t),
          0.1 * std::sin(0.3 * t + phase)};
}

std::vector<std::array<double, 3>> errors(std::size_t n, std::size_t lane) {
  std::vector<std::array<double, 3>> e(n);
  for (std::size_t k = 0; k < n; ++k) e[k] = error_at(k, lane);
  return e;
}

fopid::Gains candidate(std::size_t i) {
  fopid::Gains g = fopid::paper_optimal_gains();
  g.Kp += 0.1 * static_cast<double>(i);
  return g;
}

// `candidates` kernels × 3 channels in one instance, N = range(0) samples, head = range(1),
// largest block range(2) (0: automatic).
void BM_Online(benchmark::State& state, std::size_t candidates) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto head = static_cast<std::size_t>(state.range(1));
  const auto largest = static_cast<std::size_t>(state.range(2));
  std::vector<std::vector<std::array<double, 3>>> e;
  for (std::size_t i = 0; i < candidates; ++i) e.push_back(errors(n, i));
  std::vector<double> in(3 * candidates), out(3 * candidates);
  double total = 0.0;
  for (auto _ : state) {
    std::vector<std::vector<double>> kernels;
    for (std::size_t i = 0; i < candidates; ++i) kernels.push_back(fopid::fused_gl_kernel(candidate(i), kT0, n));
    fopid::OnlineConvolution conv(kernels, 3, n, head, largest);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t c = 0; c < 3; ++c) {
        for (std::size_t i = 0; i < candidates; ++i) in[c * candidates + i] = e[i][k][c];
      }
      conv.step(in, out);
      total += out[0];
    }
  }
  benchmark::DoNotOptimize(total);
  state.counters["ms_per_candidate"] = benchmark::Counter(
      static_cast<double>(state.iterations() * candidates) * 1e-3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The direct sum as the controller runs it: FopidController::update, full-memory GL, N samples.
void BM_Direct(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<std::array<double, 3>> e = errors(n, 0);
  double total = 0.0;
  for (auto _ : state) {
    fopid::FopidController controller(fopid::Robot{}, candidate(0), kT0, fopid::FractionalSettings{}, n);
    for (std::size_t k = 0; k < n; ++k) total += controller.update(e[k])[0];
  }
  benchmark::DoNotOptimize(total);
}

// What the long-horizon probe will cost per gain set, until the simulator uses the fast sum: the
// line scenario (start (2, 1, π/6), reference from (1.9, 0.9, 0) at 0.1 m/s) continued for
// range(0) samples, the paper's law and gains, the real plant (RK4, 10 sub-steps), with the GL
// sums done by the fast convolution (Fast) or by FopidController::update (the direct sum).
template <bool Fast>
void BM_LineProbe(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const fopid::Robot robot;
  const fopid::Plant plant(robot);
  const fopid::Gains gains = fopid::paper_optimal_gains();
  double lateral = 0.0;
  for (auto _ : state) {
    std::optional<fopid::OnlineConvolution> convolution;
    std::optional<fopid::FopidController> controller;
    if constexpr (Fast) {
      const std::vector<std::vector<double>> kernel{fopid::fused_gl_kernel(gains, kT0, n)};
      convolution.emplace(kernel, 3, n);
    } else {
      controller.emplace(robot, gains, kT0, fopid::FractionalSettings{}, n);
    }
    fopid::RobotState s{2.0, 1.0, 0.5235987755982988, 0.0, 0.0};
    std::array<double, 3> u{};
    for (std::size_t k = 0; k < n; ++k) {
      const double t = kT0 * static_cast<double>(k);
      const std::array<double, 3> e{1.9 + 0.1 * t - s.x, 0.9 - s.y, fopid::wrap_angle(-s.theta)};
      if constexpr (Fast) {
        convolution->step(e, u);
      } else {
        u = controller->update(e);
      }
      const double c = std::cos(s.theta), sn = std::sin(s.theta);
      const fopid::WheelTorques tau = fopid::computed_torque(robot, u[0], u[1], u[2], c, sn, s.omega);
      plant.advance(s, tau, nullptr, kT0 / 10, 10);
    }
    lateral = s.y - 0.9;
  }
  state.counters["final_lateral_error_m"] = lateral;
}

void register_all() {
  const auto head = static_cast<std::int64_t>(fopid::OnlineConvolution::kDefaultHeadLength);
  auto* one = benchmark::RegisterBenchmark("online/1_candidate_3_channels", BM_Online, std::size_t{1});
  for (const std::int64_t n : {1130, 2260, 4500, 9000, 18000, 36000, 72000, 144000}) one->Args({n, head, 0});
  for (const std::int64_t h : {8, 16, 64, 128}) one->Args({36000, h, 0});
  for (const std::int64_t n : {36000, 72000}) {
    for (const std::int64_t b : {512, 2048, 8192, 32768}) one->Args({n, head, b});
  }
  one->Unit(benchmark::kMillisecond);
  auto* eight = benchmark::RegisterBenchmark("online/8_candidates_3_channels", BM_Online, std::size_t{8});
  for (const std::int64_t n : {36000, 72000}) {
    for (const std::int64_t b : {0, 2048, 8192, 32768}) eight->Args({n, head, b});
  }
  eight->Unit(benchmark::kMillisecond);
  auto* direct = benchmark::RegisterBenchmark("direct/1_candidate_3_channels", BM_Direct);
  for (const std::int64_t n : {1130, 2260, 4500, 9000, 18000, 36000}) direct->Arg(n);
  direct->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("line_probe/fast", BM_LineProbe<true>)->Arg(36000)->Arg(72000)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("line_probe/direct", BM_LineProbe<false>)->Arg(36000)->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) { return fopid::bench::run_benchmarks(argc, argv, register_all); }
