#pragma once
// The lock-step run of a transfer-function loop for W candidates (internal to src/sim/):
// simulate_siso and simulate_siso_batch (siso_simulate.cpp) are this class for W = 1, 4 or 8.
//
// Layout, as the robot's lanes (lane_matrix.hpp): every kernel and history is a LaneMatrix<W>,
// row = tap or sample, lane = candidate. A short kernel is stored last tap first, so that its sum
// against a history (lag_window_sum) streams both forward in the one summation order of
// control/summation.hpp, whatever W is; a long one (the full memory of a fractional term) is
// convolved by control/online_convolution (exact to ~1e-14 relative, O(N log² N) a run instead of
// O(N²)) unless SisoOptions::fast_convolution is off. Each lane performs the same IEEE operations,
// in the same order, as a run of its own (the build forbids fused multiply-add contraction, and
// the online convolution's lanes are independent), so a batch gives the single runs' bits.
//
// The plant is a cascade of sections (CompiledSisoScenario::sections): section i maps its input
// x_{i−1} to its output x_i by Σ_k out_k x_{i,n−k} = Σ_k in_k x_{i−1,n−k}, so at step n
//   x_{i,n} = a_i x_{i−1,n} + b_i,   a_i = in_0/out_0,   b_i = (Σ_{k≥1} in_k x_{i−1,n−k} − Σ_{k≥1} out_k x_{i,n−k})/out_0,
// x_0 the plant's input delayed by the dead time, x_0,n = v_{n−m}. The controller likewise:
// c_n = (A_0 e_n + Σ_{j≥1} A_j e_{n−j} − Σ_{j≥1} B_j c_{n−j}) / B_0 (siso_controller.hpp), and the
// plant gets u_n = sat(c_n): the clip is the actuator's, the controller's recursion runs on its own
// output (no anti-windup, as the robot's controller, whose memory is of the error alone). Every
// step, in this order:
//
//   past sums → plant output → error → control (clipped) → plant input → divergence
//
// With a dead time of m >= 1 steps x_0,n is known, and the output comes first. Without one the
// step is algebraic: y_n = α (u_n + d_n) + B with α = Π a_i and B the b_i composed through the
// cascade, so c_n = (A_0 (r_n − α d_n − B) + past) / (B_0 + A_0 α) if the clip is idle; if it is
// not, u_n is the limit (the unique solution when 1 + A_0 α / B_0 > 0: the loop's step map is
// monotone), y_n follows from it and c_n from the error it leaves.
//
// The plant's kernels and gains are stored per lane, as the controller's are, and its delayed
// input has a history of its own (x_0), although every lane of a run has the one plant: a lane of
// its own plant (a draw of plant uncertainty) changes only how they are filled.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "control/lag_window_sum.hpp"
#include "fopid/control/online_convolution.hpp"
#include "fopid/control/siso_controller.hpp"
#include "fopid/sim/siso_simulate.hpp"
#include "sim/lane_matrix.hpp"

namespace fopid::sim {

// A LaneMatrix<W> taken from, and given back to, a pool of the calling thread. A run's histories
// are some MB; glibc returns memory that size to the system as soon as it is freed (its trim
// threshold), so without the pool every run page-faults its buffers in again, which on this
// project's virtual machine cost four fifths of a lock-step run (bench/siso_simulate_bench.cpp,
// docs/plants.md). The matrix may have more rows than asked; its values are left as they were
// (every row is written before it is read).
template <std::size_t W>
class PooledLanes : public LaneMatrix<W> {
 public:
  explicit PooledLanes(std::size_t rows) : LaneMatrix<W>(take(rows)) {}
  PooledLanes(PooledLanes&&) noexcept = default;
  PooledLanes& operator=(PooledLanes&&) noexcept = default;
  ~PooledLanes() {
    // A moved-from matrix keeps its row count but no storage.
    const bool owns = this->rows() > 0 && this->row(0) != nullptr;
    if (owns && pool().size() < kKept) pool().push_back(std::move(static_cast<LaneMatrix<W>&>(*this)));
  }

 private:
  static constexpr std::size_t kKept = 16;  // a run holds at most 5 + kMaxSections matrices
  static std::vector<LaneMatrix<W>>& pool() {
    thread_local std::vector<LaneMatrix<W>> free;
    return free;
  }
  static LaneMatrix<W> take(std::size_t rows) {
    std::vector<LaneMatrix<W>>& free = pool();
    for (std::size_t i = 0; i < free.size(); ++i) {
      if (free[i].rows() >= rows) {
        LaneMatrix<W> m = std::move(free[i]);
        free.erase(free.begin() + static_cast<std::ptrdiff_t>(i));
        return m;
      }
    }
    return LaneMatrix<W>(rows);
  }
};

template <std::size_t W>
class SisoLaneSimulation {
 public:
  // The longest cascade: a degree-10 plant has 5 sections, a fractional numerator adds one.
  static constexpr std::size_t kMaxSections = 8;
  // Kernels up to this many taps (whole-order stencils, filters) are summed directly.
  static constexpr std::size_t kDirectTaps = 64;

  // Lanes from `count` on repeat gains[0]. The gains must be valid (simulate_siso checks them).
  SisoLaneSimulation(const CompiledSisoScenario& compiled, const ParameterVector* gains, std::size_t count,
                     const SisoOptions& options)
      : compiled_(compiled),
        options_(options),
        samples_(compiled.samples()),
        count_(count),
        delay_(compiled.delay_steps()),
        errors_(samples_),
        outputs_(samples_),
        inputs_(samples_),
        plant_inputs_(samples_),
        delayed_(samples_) {
    std::array<std::vector<double>, W> error_taps, output_taps;
    for (std::size_t l = 0; l < W; ++l) {
      const SisoController controller{options.controller, gains[l < count ? l : 0]};
      DiscreteSisoKernels k = discrete_siso_kernels(controller, compiled.sample_time_s(), samples_);
      error_taps[l] = std::move(k.error);
      output_taps[l] = std::move(k.output);
    }
    const bool fast = options.fast_convolution;
    error_kernel_ = Kernel(error_taps, samples_, fast);
    output_kernel_ = Kernel(output_taps, samples_, fast);
    for (const PlantSection& s : compiled.sections()) {
      Section section{Kernel(every_lane(s.input), samples_, fast), Kernel(every_lane(s.output), samples_, fast),
                      PooledLanes<W>(samples_), {}};
      for (std::size_t l = 0; l < W; ++l) section.gain[l] = s.input[0] / s.output[0];
      sections_.push_back(std::move(section));
    }
    for (std::size_t l = 0; l < W; ++l) {
      active_[l] = l < count;
      diverged_at_[l] = samples_;
      cascade_gain_[l] = 1.0;
      for (const Section& s : sections_) cascade_gain_[l] *= s.gain[l];
    }
    const ActuatorLimits& limits = compiled.scenario().plant.limits;
    low_ = limits.min.value_or(-std::numeric_limits<double>::infinity());
    high_ = limits.max.value_or(std::numeric_limits<double>::infinity());
  }

  SisoLaneSimulation(const SisoLaneSimulation&) = delete;
  SisoLaneSimulation& operator=(const SisoLaneSimulation&) = delete;

  // results[0 … count−1]: each lane's metrics, cost and (if options.record_trace) trace.
  void run(SisoResult* results) {
    for (std::size_t n = 0; n < samples_; ++n) step(n);
    for (std::size_t l = 0; l < count_; ++l) {
      const bool diverged = diverged_at_[l] < samples_;
      // A retired lane's samples were saved before its histories were cleared.
      const double* errors = diverged ? saved_errors_[l].data() : errors_.row(0) + l;
      const double* inputs = diverged ? saved_inputs_[l].data() : inputs_.row(0) + l;
      results[l].metrics = siso_metrics(errors, inputs, diverged ? 1 : W, samples_, compiled_.sample_time_s(),
                                        compiled_.scenario().task, options_.error_cap,
                                        diverged ? std::optional<std::size_t>(diverged_at_[l]) : std::nullopt);
      results[l].cost = results[l].metrics.value(options_.criterion);
      if (options_.record_trace) record_trace(l, results[l]);
    }
  }

 private:
  // A kernel of every lane (one length for all), and the sum of its taps k >= 1 against the past
  // of a signal: a direct sum (the kernel stored last tap first) for a short kernel or without
  // options.fast_convolution, else the online FFT convolution of the kernels shifted by one tap,
  // fed each step the signal's previous sample.
  class Kernel {
   public:
    Kernel() = default;
    Kernel(const std::array<std::vector<double>, W>& taps, std::size_t samples, bool fast) : length_(taps[0].size()) {
      for (std::size_t l = 0; l < W; ++l) first_[l] = taps[l][0];
      if (fast && length_ > kDirectTaps) {
        std::vector<std::vector<double>> shifted;
        for (const std::vector<double>& t : taps) shifted.emplace_back(t.begin() + 1, t.end());
        fft_.emplace(shifted, 1, samples);
      } else {
        reversed_ = LaneMatrix<W>(length_);
        for (std::size_t l = 0; l < W; ++l) {
          for (std::size_t k = 0; k < length_; ++k) reversed_.at(length_ - 1 - k, l) = taps[l][k];
        }
      }
    }
    double first(std::size_t lane) const { return first_[lane]; }
    // Σ_{k≥1} kernel_k x_{n−k} of every lane, the history holding rows 0 … n − 1; called for
    // n = 0, 1, … in order.
    void past(const LaneMatrix<W>& history, std::size_t n, double (&sum)[1][W]) {
      if (fft_) {
        double previous[W];
        for (std::size_t l = 0; l < W; ++l) previous[l] = n == 0 ? 0.0 : history.row(n - 1)[l];
        fft_->step(std::span<const double>(previous, W), std::span<double>(sum[0], W));
        return;
      }
      lag_window_sum<W>(reversed_.row(0), length_, 1, history.row(0), n, sum);
    }

   private:
    std::size_t length_ = 0;
    double first_[W] = {};
    LaneMatrix<W> reversed_;
    std::optional<OnlineConvolution> fft_;
  };

  // Every lane's copy of one kernel.
  static std::array<std::vector<double>, W> every_lane(const std::vector<double>& taps) {
    std::array<std::vector<double>, W> out;
    out.fill(taps);
    return out;
  }

  struct Section {
    Kernel input, output;
    PooledLanes<W> history;  // x_i
    double gain[W];         // a_i = in_0 / out_0
  };

  void step(std::size_t n) {
    const double r = compiled_.reference(n), d = compiled_.load(n);
    // At n = 0 every sample is the mean of a jump from 0: the limits apply to twice the sample.
    const double low = n == 0 ? 0.5 * low_ : low_, high = n == 0 ? 0.5 * high_ : high_;
    // b_i of every section: its past against its input's and its own history.
    double offsets[kMaxSections][W];
    for (std::size_t i = 0; i < sections_.size(); ++i) {
      Section& s = sections_[i];
      double past_in[1][W], past_out[1][W];
      s.input.past(i == 0 ? delayed_ : sections_[i - 1].history, n, past_in);
      s.output.past(s.history, n, past_out);
      for (std::size_t l = 0; l < W; ++l) offsets[i][l] = (past_in[0][l] - past_out[0][l]) / s.output.first(l);
    }
    double past_errors[1][W], past_outputs[1][W];
    error_kernel_.past(errors_, n, past_errors);
    output_kernel_.past(outputs_, n, past_outputs);
    double x[W], y[W], e[W], c[W], u[W];
    if (delay_ > 0) {
      for (std::size_t l = 0; l < W; ++l) x[l] = n >= delay_ ? plant_inputs_.row(n - delay_)[l] : 0.0;
      cascade(n, offsets, x, y);
      for (std::size_t l = 0; l < W; ++l) {
        e[l] = r - y[l];
        c[l] = (error_kernel_.first(l) * e[l] + past_errors[0][l] - past_outputs[0][l]) / output_kernel_.first(l);
        u[l] = std::min(std::max(c[l], low), high);
      }
    } else {
      for (std::size_t l = 0; l < W; ++l) {
        double composed = 0.0;  // B: the b_i through the cascade
        for (std::size_t i = 0; i < sections_.size(); ++i) composed = sections_[i].gain[l] * composed + offsets[i][l];
        const double a0 = error_kernel_.first(l);
        const double beta = cascade_gain_[l] * d + composed;
        c[l] = (a0 * (r - beta) + past_errors[0][l] - past_outputs[0][l]) / (output_kernel_.first(l) + a0 * cascade_gain_[l]);
        u[l] = std::min(std::max(c[l], low), high);
        x[l] = u[l] + d;
      }
      cascade(n, offsets, x, y);
      for (std::size_t l = 0; l < W; ++l) {
        e[l] = r - y[l];
        // Clipped, the plant's output is that of u_n, and the controller's of the error it makes.
        if (u[l] != c[l]) {
          c[l] = (error_kernel_.first(l) * e[l] + past_errors[0][l] - past_outputs[0][l]) / output_kernel_.first(l);
        }
      }
    }
    for (std::size_t l = 0; l < W; ++l) {
      if (!active_[l]) continue;
      if (!(std::fabs(e[l]) <= options_.error_cap) || !std::isfinite(u[l]) || !std::isfinite(y[l])) retire(l, n);
    }
    for (std::size_t l = 0; l < W; ++l) {
      const bool on = active_[l];
      errors_.at(n, l) = on ? e[l] : 0.0;
      outputs_.at(n, l) = on ? c[l] : 0.0;
      inputs_.at(n, l) = on ? u[l] : 0.0;
      plant_inputs_.at(n, l) = on ? u[l] + d : 0.0;
      delayed_.at(n, l) = on ? x[l] : 0.0;
      for (Section& s : sections_) {
        if (!on) s.history.at(n, l) = 0.0;
      }
    }
  }

  // x_i = a_i x_{i−1} + b_i through the sections, from x_0 = `input`; every x_i is stored at row n.
  void cascade(std::size_t n, const double (&offsets)[kMaxSections][W], const double* input, double* output) {
    double x[W];
    for (std::size_t l = 0; l < W; ++l) x[l] = input[l];
    for (std::size_t i = 0; i < sections_.size(); ++i) {
      double* row = sections_[i].history.row(n);
      for (std::size_t l = 0; l < W; ++l) {
        x[l] = sections_[i].gain[l] * x[l] + offsets[i][l];
        row[l] = x[l];
      }
    }
    for (std::size_t l = 0; l < W; ++l) output[l] = x[l];
  }

  // Lane l stops at step n: it is charged the cap from there (siso_metrics) and goes on as zeros,
  // its histories cleared, so that no NaN or overflow stays in the vector arithmetic.
  void retire(std::size_t l, std::size_t n) {
    active_[l] = false;
    diverged_at_[l] = n;
    saved_errors_[l].assign(samples_, 0.0);
    saved_inputs_[l].assign(samples_, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      saved_errors_[l][k] = errors_.row(k)[l];
      saved_inputs_[l][k] = inputs_.row(k)[l];
    }
    for (std::size_t k = 0; k <= n; ++k) {
      errors_.at(k, l) = outputs_.at(k, l) = inputs_.at(k, l) = plant_inputs_.at(k, l) = delayed_.at(k, l) = 0.0;
      for (Section& s : sections_) s.history.at(k, l) = 0.0;
    }
  }

  void record_trace(std::size_t l, SisoResult& result) const {
    const std::size_t ran = std::min(diverged_at_[l], samples_);
    result.trace.reserve(ran);
    const bool diverged = diverged_at_[l] < samples_;
    for (std::size_t n = 0; n < ran; ++n) {
      const double jump = n == 0 ? 2.0 : 1.0;  // right limits at 0⁺
      const double r = jump * compiled_.reference(n);
      const double e = jump * (diverged ? saved_errors_[l][n] : errors_.row(n)[l]);
      const double u = jump * (diverged ? saved_inputs_[l][n] : inputs_.row(n)[l]);
      result.trace.push_back({static_cast<double>(n) * compiled_.sample_time_s(), r, r - e, e, u, jump * compiled_.load(n)});
    }
  }

 private:
  const CompiledSisoScenario& compiled_;
  const SisoOptions& options_;
  const std::size_t samples_;
  const std::size_t count_;
  const std::size_t delay_;  // m
  Kernel error_kernel_, output_kernel_;  // A, B
  std::vector<Section> sections_;
  // e; the controller's output c before the clip (its own recursion runs on c, so that the limits
  // change what reaches the plant, not the controller's dynamics); u = sat(c); v = u + d; x_0.
  PooledLanes<W> errors_, outputs_, inputs_, plant_inputs_, delayed_;
  double cascade_gain_[W];                                   // α = Π a_i
  double low_, high_;                                        // the actuator limits (±∞: none)
  bool active_[W];
  std::size_t diverged_at_[W];                 // samples_: never
  std::array<std::vector<double>, W> saved_errors_, saved_inputs_;  // a retired lane's e and u before it
};

}  // namespace fopid::sim
