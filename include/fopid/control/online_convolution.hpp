#pragma once
// An exact, online, fast convolution u_k = Σ_{j=0..k} c_j e_{k−j} (the full-memory
// Grünwald–Letnikov sum of the controller, docs/model.md §2, with the fused kernel of fused_gl_kernel):
// u_k is returned by the step() that receives e_k, and the whole run of N samples costs
// O(N log² N) instead of the direct sum's O(N²).
//
// How (a non-uniformly partitioned overlap-add convolution):
//   * the head c_0 … c_{H−1} is summed directly every sample (H = head_length), so the first H
//     outputs are the direct sum exactly, bit for bit (summed oldest sample first);
//   * a level of block S = H, 4H, 16H, … up to a largest block B applies the taps [S, 4S) by FFT
//     to each input block e[mS, (m+1)S) as soon as that block is complete (after e_{(m+1)S−1}):
//     one real FFT of size 2S of the zero-padded block, its products with the spectra of the
//     three segments [S, 2S), [2S, 3S), [3S, 4S) (computed once, in the constructor), each
//     segment meeting the block that is as many blocks old as the segment is far (a
//     frequency-domain delay line), one inverse FFT, and the 2S−1 results are added to the outputs
//     (m+1)S … (m+3)S−2, all still in the future;
//   * the level B takes the rest of the kernel, [B, N), in as many segments of B taps as needed.
// B is chosen per run (automatic_largest_block) by an estimate of the flops: one more level costs
// an FFT pair per sample, one more segment a complex multiply-add per bin. B grows with N (N/32 to
// N/4 up to a million samples), so the largest level keeps a few segments and the run costs
// O(N log² N): log4(N/H) levels of O(N log B) each.
// The FFT is FFTW's (double precision), planned once per size with FFTW_ESTIMATE (no timing, so
// the same inputs give the same bits on every run) and shared by every instance and thread; the
// per-sample loop never plans or allocates. The FFT part rounds differently from the direct sum:
// the difference stays below 1e-14 of Σ_j |c_j e_{k−j}| per output, and the closed-loop costs of
// a 36 000-sample run agree to ~1e-13 (tests/control/online_convolution_test.cpp). One instance
// belongs to one thread at a time; instances in different threads are independent.
//
// Lanes: one instance convolves `kernel_count × channels` signals in lock-step ("lanes"), every
// channel of kernel i with kernel i: three channels (x, y, θ) of the paper's law or two of the
// offset point, for one candidate or several candidates (one kernel each). Inputs and outputs of
// a sample are laid out channel-major, lane = channel × kernel_count + kernel, as the lock-step
// simulator keeps them. Each lane's arithmetic does not depend on the others: a candidate run
// among others gives the same bits as run alone.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace fopid {

class OnlineConvolution {
 public:
  // The default head length: the direct part's cost (H multiply-adds per lane and sample) against
  // one more FFT level (bench/online_convolution_bench.cpp).
  static constexpr std::size_t kDefaultHeadLength = 32;

  // `kernels`: one or more kernels; taps past a kernel's end are zero, taps from max_samples on
  // are never used. `channels` >= 1 signals per kernel, `max_samples` >= 1 step() calls per run,
  // `head_length` >= 1; `largest_block` 0 (automatic) or the largest block wanted (rounded down
  // to head_length × 4^k). Memory: about 2 × max_samples doubles per lane (the delay lines' input
  // spectra) plus 3 B for the rings, and as much per kernel for its spectra. Throws std::invalid_argument for an empty
  // kernel list, a zero count, a largest block below the head, or a tap that is not finite.
  OnlineConvolution(std::span<const std::vector<double>> kernels, std::size_t channels,
                    std::size_t max_samples, std::size_t head_length = kDefaultHeadLength,
                    std::size_t largest_block = 0);
  ~OnlineConvolution();
  OnlineConvolution(OnlineConvolution&&) noexcept;
  OnlineConvolution& operator=(OnlineConvolution&&) noexcept;
  OnlineConvolution(const OnlineConvolution&) = delete;
  OnlineConvolution& operator=(const OnlineConvolution&) = delete;

  // Feeds e_k of every lane (inputs[lane]) and writes u_k of every lane (outputs[lane]); both
  // spans hold lane_count() values. Throws std::invalid_argument for a wrong span size and
  // std::logic_error past max_samples.
  void step(std::span<const double> inputs, std::span<double> outputs);

  // Forgets the history: the next step() is sample 0 again.
  void reset();

  std::size_t lane_count() const;
  std::size_t samples() const;  // step() calls since construction or reset()
  std::size_t max_samples() const;
  std::size_t head_length() const;
  std::size_t level_count() const;    // FFT levels (block sizes H, 4H, …, B)
  std::size_t largest_block() const;  // B, or 0 without FFT levels

  // The B the constructor picks for taps reaching `reach` samples: head_length × 4^k below reach
  // minimising the estimated flops per sample.
  static std::size_t automatic_largest_block(std::size_t head_length, std::size_t reach);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace fopid
