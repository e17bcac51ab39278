#pragma once
// The controller's outer loop u_k = Kp e_k + Ki I^a[e]_k + Kd D^b[e]_k for W candidates in
// lock-step, one type per fractional operator (internal to src/sim/).
//
// Every type has the same shape, which is what LaneSimulation (simulate.cpp) needs of it:
//
//   Operator(const LaneOperatorSetup<W>&);                      // all allocation happens here
//   void update(std::size_t k, const ChannelLanes<W>& error,    // e_k of every lane → u_k,
//               ChannelLanes<W>& u);                            // for k = 0, 1, … in order
//
// and the simulator picks one once per run, so the per-sample loop has no switch and no virtual
// call. Lane l of the result equals the scalar FopidController of lane l's gains bit for bit:
// the long sums run in the one order of control/summation.hpp, whatever W is, which is also
// what makes simulate_batch (8 lanes) equal simulate (1 lane).
//
//  * GlWindowLanes  Grünwald–Letnikov over the latest `window` samples: the whole history for
//                   `gl` (window = samples), the last memory_length samples for `gl_short`. The
//                   two are one operator with two window lengths, so they are one type.
//  * GlBlockedLanes `gl_blocked`: GlWindowLanes over the last memory_length samples plus the
//                   older history in blocks (BlockedTail's arithmetic, interleaved by lane).
//  * GlFftLanes     `gl_fft`: the full-memory sum of `gl` by one OnlineConvolution of W kernels
//                   × 3 channels (its lane layout, channel-major, is ChannelLanes' own), exact
//                   to rounding, O(log² N) per sample.
//  * OustaloupLanes one scalar FopidController per lane (2N+1 recursive sections per operator:
//                   short sums, nothing to gain from the interleaved layout).
//
// Kernels, histories and block sums are LaneMatrix<W> tables (row = sample or lag, lane =
// candidate). Preconditions (samples fed in order, none past `samples`) are asserted in checked
// builds.
#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <span>
#include <vector>

#include "control/summation.hpp"
#include "fopid/control/controller.hpp"
#include "fopid/control/fractional.hpp"
#include "fopid/control/gains.hpp"
#include "fopid/control/online_convolution.hpp"
#include "fopid/model/robot.hpp"
#include "sim/lane_matrix.hpp"

namespace fopid::sim {

// The controller's channels x, y, θ.
inline constexpr std::size_t kChannels = 3;

// One value per channel and lane: values[c][l].
template <std::size_t W>
using ChannelLanes = double[kChannels][W];

// What every lane operator is built from.
template <std::size_t W>
struct LaneOperatorSetup {
  const std::array<Gains, W>& gains;  // one candidate per lane
  const Robot& robot;                 // the nominal robot (OustaloupLanes' scalar controllers)
  double sample_time_s;               // T0
  const FractionalSettings& fractional;
  std::size_t samples;                // how many update() calls the run makes; >= 1
};

// min(samples, memory_length): the exact window of gl_short and gl_blocked.
template <std::size_t W>
std::size_t memory_window(const LaneOperatorSetup<W>& setup) {
  return std::min<std::size_t>(setup.samples, static_cast<std::size_t>(setup.fractional.memory_length));
}

template <std::size_t W>
class GlWindowLanes {
 public:
  // The window is the whole run for `gl`, min(samples, memory_length) otherwise.
  explicit GlWindowLanes(const LaneOperatorSetup<W>& setup)
      : GlWindowLanes(setup, setup.fractional.method == FractionalMethod::gl ? setup.samples
                                                                             : memory_window(setup)) {}

  GlWindowLanes(const LaneOperatorSetup<W>& setup, std::size_t window)
      : samples_(setup.samples), window_(window), kernel_(window) {
    assert(window >= 1 && window <= setup.samples);
    // Stored reversed (row window−1−j holds c_j), so the sum over the history runs forward in
    // memory: u_k = Σ_i kernel[window − terms + i] · e_{k+1−terms+i}, oldest sample first.
    for (std::size_t l = 0; l < W; ++l) {
      const std::vector<double> kernel = fused_gl_kernel(setup.gains[l], setup.sample_time_s, window);
      for (std::size_t j = 0; j < window; ++j) kernel_.at(window - 1 - j, l) = kernel[j];
    }
    for (LaneMatrix<W>& h : history_) h = LaneMatrix<W>(samples_);
  }

  void update(std::size_t k, const ChannelLanes<W>& error, ChannelLanes<W>& u) {
    assert(k == next_sample_ && k < samples_);
#ifndef NDEBUG
    ++next_sample_;
#endif
    for (std::size_t c = 0; c < kChannels; ++c) {
      double* row = history_[c].row(k);
      for (std::size_t l = 0; l < W; ++l) row[l] = error[c][l];
    }
    const std::size_t terms = std::min(k + 1, window_);
    const std::size_t oldest = k + 1 - terms;
    interleaved_dot_products<W, kChannels>(
        kernel_.rows_from(window_ - terms, terms),
        {history_[0].rows_from(oldest, terms), history_[1].rows_from(oldest, terms),
         history_[2].rows_from(oldest, terms)},
        terms, u);
  }

  std::size_t window() const { return window_; }
  // e_i of channel c for every lane, rows 0 … k after update(k).
  const LaneMatrix<W>& history(std::size_t c) const { return history_[c]; }

 private:
  std::size_t samples_;
  std::size_t window_;
  LaneMatrix<W> kernel_;
  std::array<LaneMatrix<W>, kChannels> history_;
#ifndef NDEBUG
  std::size_t next_sample_ = 0;
#endif
};

template <std::size_t W>
class GlBlockedLanes {
 public:
  explicit GlBlockedLanes(const LaneOperatorSetup<W>& setup)
      : recent_(setup, memory_window(setup)),
        block_(static_cast<std::size_t>(setup.fractional.block_length)),
        zeros_{} {
    // Block b holds lags [window + b·B, window + (b+1)·B); its weight is the mean of the fused
    // kernel over those lags (BlockedTail's, so that lane l equals the scalar controller).
    for (std::size_t l = 0; l < W; ++l) {
      const BlockedTail tail(fused_gl_kernel(setup.gains[l], setup.sample_time_s, setup.samples),
                             recent_.window(), block_);
      const std::vector<double>& weights = tail.block_weights();
      if (l == 0) weights_ = LaneMatrix<W>(weights.size());
      assert(weights.size() == weights_.rows());
      for (std::size_t b = 0; b < weights.size(); ++b) weights_.at(b, l) = weights[b];
    }
    for (LaneMatrix<W>& sums : sums_) sums = LaneMatrix<W>(weights_.rows(), 0.0);
  }

  void update(std::size_t k, const ChannelLanes<W>& error, ChannelLanes<W>& u) {
    recent_.update(k, error, u);
    // BlockedTail::step's arithmetic: the blocks that have begun (first lag <= k) slide,
    // sum = (sum + entering) − leaving, a row of zeros standing for "nothing leaves yet"; then
    // Σ_b weight_b · sum_b in the one summation order.
    std::size_t begun = 0;
    for (std::size_t first = recent_.window(); begun < weights_.rows() && first <= k; ++begun, first += block_) {
      for (std::size_t c = 0; c < kChannels; ++c) {
        double* sums = sums_[c].row(begun);
        const double* entering = recent_.history(c).row(k - first);
        const double* leaving = k >= first + block_ ? recent_.history(c).row(k - first - block_) : zeros_;
#pragma omp simd
        for (std::size_t l = 0; l < W; ++l) sums[l] = (sums[l] + entering[l]) - leaving[l];
      }
    }
    double tail[kChannels][W];
    interleaved_dot_products<W, kChannels>(
        weights_.rows_from(0, begun),
        {sums_[0].rows_from(0, begun), sums_[1].rows_from(0, begun), sums_[2].rows_from(0, begun)}, begun, tail);
    for (std::size_t c = 0; c < kChannels; ++c) {
      for (std::size_t l = 0; l < W; ++l) u[c][l] += tail[c][l];
    }
  }

 private:
  GlWindowLanes<W> recent_;  // the last memory_length samples, exact
  std::size_t block_;
  LaneMatrix<W> weights_;                      // row b: block b's mean weight
  std::array<LaneMatrix<W>, kChannels> sums_;  // row b: sliding sum of block b's samples
  double zeros_[W];
};

template <std::size_t W>
class GlFftLanes {
 public:
  explicit GlFftLanes(const LaneOperatorSetup<W>& setup) : convolution_(kernels(setup), kChannels, setup.samples) {}

  void update(std::size_t /*k*/, const ChannelLanes<W>& error, ChannelLanes<W>& u) {
    // ChannelLanes<W> is double[3][W]: lane c·W + l, the convolution's channel-major layout.
    convolution_.step(std::span<const double>(&error[0][0], kChannels * W), std::span<double>(&u[0][0], kChannels * W));
  }

 private:
  static std::vector<std::vector<double>> kernels(const LaneOperatorSetup<W>& setup) {
    std::vector<std::vector<double>> out;
    out.reserve(W);
    for (std::size_t l = 0; l < W; ++l) out.push_back(fused_gl_kernel(setup.gains[l], setup.sample_time_s, setup.samples));
    return out;
  }

  OnlineConvolution convolution_;
};

template <std::size_t W>
class OustaloupLanes {
 public:
  explicit OustaloupLanes(const LaneOperatorSetup<W>& setup) {
    controllers_.reserve(W);
    for (std::size_t l = 0; l < W; ++l) {
      controllers_.emplace_back(setup.robot, setup.gains[l], setup.sample_time_s, setup.fractional,
                                setup.samples);
    }
  }

  void update(std::size_t /*k*/, const ChannelLanes<W>& error, ChannelLanes<W>& u) {
    for (std::size_t l = 0; l < W; ++l) {
      const std::array<double, 3>& ul = controllers_[l].update({error[0][l], error[1][l], error[2][l]});
      for (std::size_t c = 0; c < kChannels; ++c) u[c][l] = ul[c];
    }
  }

 private:
  std::vector<FopidController> controllers_;
};

}  // namespace fopid::sim
