#include "fopid/control/online_convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace fopid {
namespace {

// Buffers handed to FFTW come from fftw_malloc: its alignment is the one the plans were made
// for, which FFTW's new-array execute functions require.
struct FftwFree {
  void operator()(double* p) const { fftw_free(p); }
};
using FftwBuffer = std::unique_ptr<double[], FftwFree>;

FftwBuffer fftw_buffer(std::size_t doubles) {
  auto* p = static_cast<double*>(fftw_malloc(sizeof(double) * doubles));
  if (p == nullptr) throw std::bad_alloc();
  return FftwBuffer(p);
}

fftw_complex* as_complex(double* p) { return reinterpret_cast<fftw_complex*>(p); }

struct FftPlans {
  fftw_plan forward;  // real, size n → n/2 + 1 complex bins
  fftw_plan inverse;  // n/2 + 1 complex bins → real, size n (unscaled)
};

// One pair of plans per FFT size for the whole process, made on first use. FFTW's planner is not
// thread-safe, hence the lock; executing a plan on new arrays is, so instances in different
// threads share the plans. FFTW_ESTIMATE picks the algorithm without timing it: the same
// inputs then round the same way on every run. The plans live until the process ends: the cache
// is never destroyed (so no instance can outlive it during static destruction, and the leak
// checker sees the plans as still reachable).
FftPlans plans_for_size(std::size_t n) {
  static std::mutex mutex;
  static auto* const cache = new std::map<std::size_t, FftPlans>;
  const std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache->find(n); it != cache->end()) return it->second;
  FftwBuffer real = fftw_buffer(n);
  FftwBuffer spectrum = fftw_buffer(2 * (n / 2 + 1));
  const int size = static_cast<int>(n);
  const FftPlans plans{
      fftw_plan_dft_r2c_1d(size, real.get(), as_complex(spectrum.get()), FFTW_ESTIMATE),
      fftw_plan_dft_c2r_1d(size, as_complex(spectrum.get()), real.get(), FFTW_ESTIMATE)};
  if (plans.forward == nullptr || plans.inverse == nullptr) {
    throw std::runtime_error("OnlineConvolution: FFTW could not plan a transform of size " + std::to_string(n));
  }
  cache->emplace(n, plans);
  return plans;
}

}  // namespace

// One FFT level: input blocks of `block` samples, kernel taps [block, (1 + partitions) block) in
// `partitions` consecutive segments of `block` taps. Block m's spectrum meets segment p when
// block m + p completes, so every segment's product lands on the same outputs and one inverse
// FFT serves them all (a frequency-domain delay line of the last `partitions` input spectra).
struct FftLevel {
  std::size_t block;
  std::size_t partitions;
  FftPlans plans;  // size 2 block
  // Per kernel and segment, the block + 1 complex bins of the zero-padded segment, divided by
  // the FFT size (FFTW's inverse is unscaled): kernel i, segment p at 2 (block + 1)(i P + p).
  std::vector<double> spectra;
  // Per lane, the spectra of its last `partitions` input blocks (block m in slot m mod P), FFTW's
  // output arrays: fftw_malloc'd, each slot `stride` doubles from the last (a multiple of 64
  // bytes, so that every slot has the alignment the plans were made for).
  std::size_t stride;
  FftwBuffer inputs;
  // FFTW's input: the block in [0, block), zeros in [block, 2 block) (written once).
  FftwBuffer padded;
};

namespace {

// Block sizes grow by this factor from level to level; a level of block S holds kGrowth − 1
// segments, taps [S, kGrowth S) (bench/README.md compares 2 and 4).
constexpr std::size_t kGrowth = 4;

// The head is summed for groups of this many lanes at once (one AVX-512 register); the lane
// count is padded to a multiple of it.
constexpr std::size_t kHeadGroup = 8;

std::size_t segments_of(std::size_t block, std::size_t largest, std::size_t reach) {
  return block < largest ? kGrowth - 1 : (reach - block + block - 1) / block;
}

}  // namespace

struct OnlineConvolution::State {
  std::size_t kernel_count, channels, lanes, max_samples, head;
  std::size_t padded_lanes;  // lanes rounded up to a multiple of kHeadGroup
  std::size_t k = 0;         // samples fed so far
  // head_kernel[i × padded_lanes + lane] = c_{head−1−i} of the lane's kernel: the head's weights
  // in the order of the window below (oldest sample first); zero for the padding lanes.
  std::vector<double> head_kernel;
  // The last `head` inputs of every lane, each written twice (rows p and p + head, p = k mod
  // head), so that rows p+1 … p+head always hold them in order, oldest first, contiguous.
  std::vector<double> head_window;
  std::vector<FftLevel> levels;
  // Rings per lane (largest block B): the last B inputs, e_i at history[lane B + i mod B] (every
  // block starts at a multiple of its size, which divides B, so no block wraps); and the FFT
  // contributions to u_k … u_{k+2B−1}, u_i's at future[lane 2B + i mod 2B], cleared once read.
  std::size_t ring = 0;  // B
  std::vector<double> history;
  std::vector<double> future;
  // Per channel, B + 1 complex bins: the sum of the segments' products, FFTW's inputs (each
  // `product_stride` doubles from the last, a multiple of 64 bytes).
  std::size_t product_stride = 0;
  FftwBuffer products;
  FftwBuffer output;  // 2 B: the inverse FFT

  void apply_level(FftLevel& level, std::size_t first_output);
};

namespace {

// Estimated flops per lane and sample of the levels head … largest, the largest one covering
// every tap up to `reach`: a level of block S costs a real FFT pair of size 2S (5 log2(2S)), a
// product per bin and segment (8 flops; 6 for the first), and the largest level's extra segments
// are used for half of the run on average.
double layout_cost(std::size_t head, std::size_t largest, std::size_t reach) {
  double cost = 0.0;
  for (std::size_t block = head; block <= largest; block *= kGrowth) {
    const auto segments = static_cast<double>(segments_of(block, largest, reach));
    const double used = block < largest ? segments : 1.0 + (segments - 1.0) / 2.0;
    cost += 5.0 * std::log2(2.0 * static_cast<double>(block)) + 8.0 * used - 2.0;
  }
  return cost;
}

}  // namespace

std::size_t OnlineConvolution::automatic_largest_block(std::size_t head_length, std::size_t reach) {
  std::size_t best = 0;
  double best_cost = 0.0;
  for (std::size_t block = head_length; block < reach; block *= kGrowth) {
    const double cost = layout_cost(head_length, block, reach);
    if (best == 0 || cost < best_cost) best = block, best_cost = cost;
  }
  return best;
}

OnlineConvolution::OnlineConvolution(std::span<const std::vector<double>> kernels, std::size_t channels,
                                     std::size_t max_samples, std::size_t head_length, std::size_t largest_block)
    : state_(std::make_unique<State>()) {
  if (kernels.empty()) throw std::invalid_argument("OnlineConvolution: no kernel");
  if (channels == 0 || max_samples == 0 || head_length == 0) {
    throw std::invalid_argument("OnlineConvolution: channels, max_samples and head_length must be >= 1");
  }
  if (largest_block != 0 && largest_block < head_length) {
    throw std::invalid_argument("OnlineConvolution: largest_block must be 0 (automatic) or >= head_length");
  }
  std::size_t longest = 0;
  for (const auto& kernel : kernels) {
    if (!std::all_of(kernel.begin(), kernel.end(), [](double c) { return std::isfinite(c); })) {
      throw std::invalid_argument("OnlineConvolution: a kernel tap is not finite");
    }
    longest = std::max(longest, kernel.size());
  }
  State& s = *state_;
  s.kernel_count = kernels.size();
  s.channels = channels;
  s.lanes = kernels.size() * channels;
  s.max_samples = max_samples;
  s.head = head_length;
  const auto tap = [&](std::size_t kernel, std::size_t j) {
    const auto& c = kernels[kernel];
    return j < c.size() && j < max_samples ? c[j] : 0.0;
  };

  s.padded_lanes = (s.lanes + kHeadGroup - 1) / kHeadGroup * kHeadGroup;
  s.head_kernel.assign(s.head * s.padded_lanes, 0.0);
  for (std::size_t i = 0; i < s.head; ++i) {
    for (std::size_t lane = 0; lane < s.lanes; ++lane) {
      s.head_kernel[i * s.padded_lanes + lane] = tap(lane % s.kernel_count, s.head - 1 - i);
    }
  }
  s.head_window.assign(2 * s.head * s.padded_lanes, 0.0);

  // Taps from `reach` on never meet an output. Blocks grow from the head up to the largest,
  // which takes every remaining tap in segments of its size.
  const std::size_t reach = std::min(longest, max_samples);
  if (reach <= s.head) return;
  std::size_t largest = largest_block == 0 ? automatic_largest_block(s.head, reach) : s.head;
  if (largest_block != 0) {
    while (kGrowth * largest <= largest_block && kGrowth * largest < reach) largest *= kGrowth;
  }
  s.ring = largest;
  s.history.resize(s.lanes * s.ring);
  s.future.assign(s.lanes * 2 * s.ring, 0.0);
  s.product_stride = (2 * (largest + 1) + 7) / 8 * 8;
  s.products = fftw_buffer(s.product_stride * channels);
  s.output = fftw_buffer(2 * largest);
  for (std::size_t block = s.head; block <= largest; block *= kGrowth) {
    const std::size_t partitions = segments_of(block, largest, reach);
    const std::size_t bins = block + 1;
    const std::size_t stride = (2 * bins + 7) / 8 * 8;
    FftLevel level{block,  partitions, plans_for_size(2 * block), {}, stride, fftw_buffer(stride * partitions * s.lanes),
                   fftw_buffer(2 * block)};
    std::fill(level.padded.get(), level.padded.get() + 2 * block, 0.0);
    level.spectra.resize(2 * bins * partitions * s.kernel_count);
    const double scale = 1.0 / static_cast<double>(2 * block);
    for (std::size_t kernel = 0; kernel < s.kernel_count; ++kernel) {
      for (std::size_t p = 0; p < partitions; ++p) {
        const std::size_t first_tap = block * (1 + p);
        for (std::size_t q = 0; q < block; ++q) level.padded[q] = tap(kernel, first_tap + q);
        fftw_execute_dft_r2c(level.plans.forward, level.padded.get(), as_complex(s.products.get()));
        double* out = level.spectra.data() + 2 * bins * (kernel * partitions + p);
        for (std::size_t i = 0; i < 2 * bins; ++i) out[i] = scale * s.products[i];
      }
    }
    s.levels.push_back(std::move(level));
  }
}

OnlineConvolution::~OnlineConvolution() = default;
OnlineConvolution::OnlineConvolution(OnlineConvolution&&) noexcept = default;
OnlineConvolution& OnlineConvolution::operator=(OnlineConvolution&&) noexcept = default;

void OnlineConvolution::reset() {
  State& s = *state_;
  s.k = 0;
  std::fill(s.head_window.begin(), s.head_window.end(), 0.0);
  std::fill(s.future.begin(), s.future.end(), 0.0);
}

std::size_t OnlineConvolution::lane_count() const { return state_->lanes; }
std::size_t OnlineConvolution::samples() const { return state_->k; }
std::size_t OnlineConvolution::max_samples() const { return state_->max_samples; }
std::size_t OnlineConvolution::head_length() const { return state_->head; }
std::size_t OnlineConvolution::level_count() const { return state_->levels.size(); }
std::size_t OnlineConvolution::largest_block() const { return state_->ring; }

// The block that ends at first_output − 1 joins the level's delay line; every segment's product
// with its block is added to the outputs first_output … first_output + 2 block − 2 (those below
// max_samples). The channels of one kernel are multiplied together, segment by segment, so that
// each segment's spectrum is read from memory once for all of them.
void OnlineConvolution::State::apply_level(FftLevel& level, std::size_t first_output) {
  const std::size_t block = level.block;
  const std::size_t bins = block + 1;
  const std::size_t P = level.partitions;
  const std::size_t m = first_output / block - 1;  // the block just completed
  const std::size_t segments = std::min(P, m + 1);
  const std::size_t count = std::min(2 * block - 1, max_samples - first_output);
  // The outputs' place in the ring, in at most two contiguous pieces.
  const std::size_t start = first_output % (2 * ring);
  const std::size_t first_piece = std::min(count, 2 * ring - start);
  const auto delay_line = [&](std::size_t lane) { return level.inputs.get() + level.stride * P * lane; };
  double* x = level.padded.get();
  for (std::size_t lane = 0; lane < lanes; ++lane) {
    std::copy_n(history.data() + lane * ring + (m * block) % ring, block, x);
    fftw_execute_dft_r2c(level.plans.forward, x, as_complex(delay_line(lane) + level.stride * (m % P)));
  }
  double* y = output.get();
  for (std::size_t kernel = 0; kernel < kernel_count; ++kernel) {
    const double* kernel_spectra = level.spectra.data() + 2 * bins * P * kernel;
    for (std::size_t p = 0; p < segments; ++p) {
      const double* H = kernel_spectra + 2 * bins * p;
      for (std::size_t c = 0; c < channels; ++c) {
        const double* X = delay_line(c * kernel_count + kernel) + level.stride * ((m - p) % P);
        double* Y = products.get() + product_stride * c;
        if (p == 0) {
          for (std::size_t i = 0; i < bins; ++i) {
            Y[2 * i] = X[2 * i] * H[2 * i] - X[2 * i + 1] * H[2 * i + 1];
            Y[2 * i + 1] = X[2 * i] * H[2 * i + 1] + X[2 * i + 1] * H[2 * i];
          }
        } else {
          for (std::size_t i = 0; i < bins; ++i) {
            Y[2 * i] += X[2 * i] * H[2 * i] - X[2 * i + 1] * H[2 * i + 1];
            Y[2 * i + 1] += X[2 * i] * H[2 * i + 1] + X[2 * i + 1] * H[2 * i];
          }
        }
      }
    }
    for (std::size_t c = 0; c < channels; ++c) {
      fftw_execute_dft_c2r(level.plans.inverse, as_complex(products.get() + product_stride * c), y);
      double* out = future.data() + (c * kernel_count + kernel) * 2 * ring;
      for (std::size_t i = 0; i < first_piece; ++i) out[start + i] += y[i];
      for (std::size_t i = first_piece; i < count; ++i) out[i - first_piece] += y[i];
    }
  }
}

void OnlineConvolution::step(std::span<const double> inputs, std::span<double> outputs) {
  State& s = *state_;
  if (inputs.size() != s.lanes || outputs.size() != s.lanes) {
    throw std::invalid_argument("OnlineConvolution::step: expected " + std::to_string(s.lanes) +
                                " inputs and outputs");
  }
  if (s.k >= s.max_samples) throw std::logic_error("OnlineConvolution: more samples than max_samples");
  const std::size_t k = s.k;
  const std::size_t L = s.lanes;
  const std::size_t W = s.padded_lanes;
  const std::size_t p = k % s.head;
  double* row = s.head_window.data() + p * W;
  double* twin = s.head_window.data() + (p + s.head) * W;
  for (std::size_t lane = 0; lane < L; ++lane) row[lane] = twin[lane] = inputs[lane];
  if (s.ring != 0) {
    for (std::size_t lane = 0; lane < L; ++lane) s.history[lane * s.ring + k % s.ring] = inputs[lane];
  }
  // The head, summed oldest sample first in every lane, kHeadGroup lanes at a time in
  // registers: each lane's sum is the plain sequential one. Then the FFT levels' part, read and
  // cleared from the ring.
  const double* window = s.head_window.data() + (p + 1) * W;
  const std::size_t slot = s.ring == 0 ? 0 : k % (2 * s.ring);
  for (std::size_t group = 0; group < W; group += kHeadGroup) {
    std::array<double, kHeadGroup> sum{};
    for (std::size_t i = 0; i < s.head; ++i) {
      const double* c = s.head_kernel.data() + i * W + group;
      const double* e = window + i * W + group;
      for (std::size_t l = 0; l < kHeadGroup; ++l) sum[l] += c[l] * e[l];
    }
    for (std::size_t l = 0; l < kHeadGroup && group + l < L; ++l) {
      double fft_part = 0.0;
      if (s.ring != 0) {
        fft_part = std::exchange(s.future[(group + l) * 2 * s.ring + slot], 0.0);
      }
      outputs[group + l] = sum[l] + fft_part;
    }
  }
  s.k = k + 1;
  // Blocks completed by this sample. Block sizes grow from level to level by a whole factor, so
  // once one level has no complete block, no larger one has.
  if (s.k >= s.max_samples) return;
  for (FftLevel& level : s.levels) {
    if (s.k % level.block != 0) break;
    s.apply_level(level, s.k);
  }
}

}  // namespace fopid
