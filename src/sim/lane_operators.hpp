#pragma once
// The controller's outer loop u_k = Kp e_k + Ki I^a[e]_k + Kd D^b[e]_k for W candidates in
// lock-step, one type per fractional operator (internal to src/sim/).
//
// Every type has the same shape, which is what LaneSimulation (simulate.cpp) needs of it:
//
//   Operator(const LaneOperatorSetup<W>&);                      // all allocation happens here
//   void update(std::size_t k, const ChannelLanes<W>& error,    // e_k of every lane → u_k,
//               ChannelLanes<W>& u,                             // for k = 0, 1, … in order;
//               ChannelLanes<W>& derivative);                   // split: u the proportional-
//                                                               // integral part, `derivative`
//                                                               // the derivative term apart
//
// With `split` (a filtered derivative term, docs/model.md §11) the fused kernel is summed in its
// two parts (split_gl_kernel), as FopidController does then; without it `derivative` is not
// touched and u is the fused sum.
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
//                   short sums, nothing to gain from the interleaved layout); split, its
//                   update_parts.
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
  bool split = false;                 // the derivative term apart (it is filtered)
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
      : samples_(setup.samples), window_(window), split_(setup.split), kernel_(window) {
    assert(window >= 1 && window <= setup.samples);
    // Stored reversed (row window−1−j holds c_j), so the sum over the history runs forward in
    // memory: u_k = Σ_i kernel[window − terms + i] · e_{k+1−terms+i}, oldest sample first.
    if (split_) derivative_kernel_ = LaneMatrix<W>(window);
    for (std::size_t l = 0; l < W; ++l) {
      if (split_) {
        // FopidController's: the first `window` taps of the run's split kernel.
        const SplitKernel kernel = split_gl_kernel(setup.gains[l], setup.sample_time_s, setup.samples);
        for (std::size_t j = 0; j < window; ++j) {
          kernel_.at(window - 1 - j, l) = kernel.proportional_integral[j];
          derivative_kernel_.at(window - 1 - j, l) = kernel.derivative[j];
        }
      } else {
        const std::vector<double> kernel = fused_gl_kernel(setup.gains[l], setup.sample_time_s, window);
        for (std::size_t j = 0; j < window; ++j) kernel_.at(window - 1 - j, l) = kernel[j];
      }
    }
    for (LaneMatrix<W>& h : history_) h = LaneMatrix<W>(samples_);
  }

  void update(std::size_t k, const ChannelLanes<W>& error, ChannelLanes<W>& u, ChannelLanes<W>& derivative) {
    assert(k == next_sample_ && k < samples_);
#ifndef NDEBUG
    ++next_sample_;
#endif
    for (std::size_t c = 0; c < kChannels; ++c) {
      double* row = history_[c].row(k);
      for (std::size_t l = 0; l < W; ++l) row[l] = error[c][l];
    }
    sum(k, kernel_, u);
    if (split_) sum(k, derivative_kernel_, derivative);
  }

  std::size_t window() const { return window_; }
  // e_i of channel c for every lane, rows 0 … k after update(k).
  const LaneMatrix<W>& history(std::size_t c) const { return history_[c]; }

 private:
  void sum(std::size_t k, const LaneMatrix<W>& kernel, ChannelLanes<W>& out) const {
    const std::size_t terms = std::min(k + 1, window_);
    const std::size_t oldest = k + 1 - terms;
    interleaved_dot_products<W, kChannels>(
        kernel.rows_from(window_ - terms, terms),
        {history_[0].rows_from(oldest, terms), history_[1].rows_from(oldest, terms),
         history_[2].rows_from(oldest, terms)},
        terms, out);
  }

  std::size_t samples_;
  std::size_t window_;
  bool split_;
  LaneMatrix<W> kernel_;             // the fused kernel, or (split) its proportional-integral part
  LaneMatrix<W> derivative_kernel_;  // split: the derivative part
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
        split_(setup.split),
        zeros_{} {
    // Block b holds lags [window + b·B, window + (b+1)·B); its weight is the mean of the fused
    // kernel (split: of each part) over those lags (BlockedTail's, so that lane l equals the
    // scalar controller).
    for (std::size_t l = 0; l < W; ++l) {
      if (split_) {
        const SplitKernel kernel = split_gl_kernel(setup.gains[l], setup.sample_time_s, setup.samples);
        set_weights(l, kernel.proportional_integral, weights_);
        set_weights(l, kernel.derivative, derivative_weights_);
      } else {
        set_weights(l, fused_gl_kernel(setup.gains[l], setup.sample_time_s, setup.samples), weights_);
      }
    }
    for (LaneMatrix<W>& sums : sums_) sums = LaneMatrix<W>(weights_.rows(), 0.0);
  }

  void update(std::size_t k, const ChannelLanes<W>& error, ChannelLanes<W>& u, ChannelLanes<W>& derivative) {
    recent_.update(k, error, u, derivative);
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
    add_tail(weights_, begun, u);
    if (split_) add_tail(derivative_weights_, begun, derivative);
  }

 private:
  void set_weights(std::size_t lane, const std::vector<double>& kernel, LaneMatrix<W>& weights) const {
    const BlockedTail tail(kernel, recent_.window(), block_);
    const std::vector<double>& means = tail.block_weights();
    if (lane == 0) weights = LaneMatrix<W>(means.size());
    assert(means.size() == weights.rows());
    for (std::size_t b = 0; b < means.size(); ++b) weights.at(b, lane) = means[b];
  }

  // out += Σ_b weight_b · sum_b over the `begun` blocks.
  void add_tail(const LaneMatrix<W>& weights, std::size_t begun, ChannelLanes<W>& out) const {
    double tail[kChannels][W];
    interleaved_dot_products<W, kChannels>(
        weights.rows_from(0, begun),
        {sums_[0].rows_from(0, begun), sums_[1].rows_from(0, begun), sums_[2].rows_from(0, begun)}, begun, tail);
    for (std::size_t c = 0; c < kChannels; ++c) {
      for (std::size_t l = 0; l < W; ++l) out[c][l] += tail[c][l];
    }
  }

  GlWindowLanes<W> recent_;  // the last memory_length samples, exact
  std::size_t block_;
  bool split_;
  LaneMatrix<W> weights_;                      // row b: block b's mean weight (split: of the PI part)
  LaneMatrix<W> derivative_weights_;           // split: of the derivative part
  std::array<LaneMatrix<W>, kChannels> sums_;  // row b: sliding sum of block b's samples
  double zeros_[W];
};

template <std::size_t W>
class GlFftLanes {
 public:
  explicit GlFftLanes(const LaneOperatorSetup<W>& setup)
      : split_(setup.split), convolution_(kernels(setup), kChannels, setup.samples) {}

  void update(std::size_t /*k*/, const ChannelLanes<W>& error, ChannelLanes<W>& u, ChannelLanes<W>& derivative) {
    if (!split_) {
      // ChannelLanes<W> is double[3][W]: lane c·W + l, the convolution's channel-major layout.
      convolution_.step(std::span<const double>(&error[0][0], kChannels * W),
                        std::span<double>(&u[0][0], kChannels * W));
      return;
    }
    // 2W kernels: lane l's proportional-integral part is kernel l, its derivative part kernel
    // W + l; both meet lane l's error.
    double in[kChannels][2 * W], out[kChannels][2 * W];
    for (std::size_t c = 0; c < kChannels; ++c) {
      for (std::size_t l = 0; l < W; ++l) in[c][l] = in[c][W + l] = error[c][l];
    }
    convolution_.step(std::span<const double>(&in[0][0], 2 * kChannels * W), std::span<double>(&out[0][0], 2 * kChannels * W));
    for (std::size_t c = 0; c < kChannels; ++c) {
      for (std::size_t l = 0; l < W; ++l) {
        u[c][l] = out[c][l];
        derivative[c][l] = out[c][W + l];
      }
    }
  }

 private:
  static std::vector<std::vector<double>> kernels(const LaneOperatorSetup<W>& setup) {
    std::vector<std::vector<double>> out;
    if (!setup.split) {
      out.reserve(W);
      for (std::size_t l = 0; l < W; ++l) out.push_back(fused_gl_kernel(setup.gains[l], setup.sample_time_s, setup.samples));
      return out;
    }
    out.resize(2 * W);
    for (std::size_t l = 0; l < W; ++l) {
      SplitKernel kernel = split_gl_kernel(setup.gains[l], setup.sample_time_s, setup.samples);
      out[l] = std::move(kernel.proportional_integral);
      out[W + l] = std::move(kernel.derivative);
    }
    return out;
  }

  bool split_;
  OnlineConvolution convolution_;
};

template <std::size_t W>
class OustaloupLanes {
 public:
  explicit OustaloupLanes(const LaneOperatorSetup<W>& setup) : split_(setup.split) {
    controllers_.reserve(W);
    for (std::size_t l = 0; l < W; ++l) {
      controllers_.emplace_back(setup.robot, setup.gains[l], setup.sample_time_s, setup.fractional,
                                setup.samples);
    }
  }

  void update(std::size_t /*k*/, const ChannelLanes<W>& error, ChannelLanes<W>& u, ChannelLanes<W>& derivative) {
    for (std::size_t l = 0; l < W; ++l) {
      const std::array<double, 3> e = {error[0][l], error[1][l], error[2][l]};
      if (split_) {
        std::array<double, 3> pi{}, d{};
        controllers_[l].update_parts(e, pi, d);
        for (std::size_t c = 0; c < kChannels; ++c) {
          u[c][l] = pi[c];
          derivative[c][l] = d[c];
        }
      } else {
        const std::array<double, 3>& ul = controllers_[l].update(e);
        for (std::size_t c = 0; c < kChannels; ++c) u[c][l] = ul[c];
      }
    }
  }

 private:
  bool split_;
  std::vector<FopidController> controllers_;
};

}  // namespace fopid::sim
