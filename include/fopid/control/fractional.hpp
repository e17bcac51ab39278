#pragma once
// Fractional-order operators on a sampled signal (docs/model.md §2).
//
// D^α for α > 0 is a derivative, α < 0 an integral (I^a = D^−a), α = 0 the identity.
//
//  * gl        Grünwald–Letnikov with full memory (the definition, the default):
//                D^α[e]_k = T0^−α Σ_{j=0..k} w_j e_{k−j},  w_0 = 1, w_j = w_{j−1} (1 − (α+1)/j),
//              zero history before t = 0. Cost O(k) per sample.
//              Order 1 is exactly the backward difference, order −1 exactly the rectangle sum.
//  * gl_short  the same sum cut to the last `memory_length` samples ("short memory principle").
//              Cost O(memory_length) per sample, whatever the horizon.
//  * gl_blocked the sum exact over the last `memory_length` samples; older samples in blocks of
//              `block_length` lags, each block's weights replaced by their mean and its samples
//              by a sliding sum (updated in O(1) per sample). Exact for a signal that is
//              constant over each block (once the oldest block is full); with blocks of one lag
//              it is full-memory GL. Cost O(memory_length + k / block_length) per sample.
//  * gl_fft    full-memory GL, the same sum as `gl`, computed by an exact online FFT convolution
//              (OnlineConvolution, online_convolution.hpp): O(log² N) per sample instead of O(k),
//              agreeing with `gl` to ~1e-14 relative per output (rounding only). For long
//              horizons (the long-horizon probe uses it for `gl`). FractionalOperator, the
//              reference of the tests, sums it directly as `gl`.
//  * oustaloup Oustaloup's recursive approximation of s^α over the band [ωb, ωh] with 2N+1
//              first-order sections, each discretised at T0 by the bilinear (Tustin) transform.
//              Cost O(N) per sample.
#include <complex>
#include <string>
#include <string_view>
#include <vector>

namespace fopid {

enum class FractionalMethod { gl, gl_short, gl_blocked, gl_fft, oustaloup };

std::string_view to_string(FractionalMethod method);
// Throws InputError prefixed by `where`: "<where> = "x": unknown fractional operator (expected
// one of: gl, gl_short, ...)".
FractionalMethod fractional_method_from_string(const std::string& name, const std::string& where);
const std::vector<std::string>& fractional_method_names();

// The largest Oustaloup order N: 2N+1 sections, and far beyond what any accuracy needs.
inline constexpr int kMaxOustaloupOrder = 20;

struct FractionalSettings {
  FractionalMethod method = FractionalMethod::gl;
  int memory_length = 200;         // gl_short, gl_blocked: samples summed exactly; >= 1
  int block_length = 10;           // gl_blocked: lags per block of the older history; >= 1
  int oustaloup_order = 4;         // oustaloup: N, 2N+1 sections; in [1, kMaxOustaloupOrder]
  double band_low_rad_s = 1e-3;    // oustaloup: ωb > 0
  double band_high_rad_s = 10.0;   // oustaloup: ωh > ωb, below the Nyquist frequency π/T0
  // Throws InputError naming the field, e.g. "FractionalSettings::memory_length = 0: must be
  // >= 1"; `sample_time_s` is needed for the Nyquist check.
  void validate(double sample_time_s) const;
  bool operator==(const FractionalSettings&) const = default;
};

// The first `count` Grünwald–Letnikov weights w_j of order α (without the T0^−α factor).
std::vector<double> grunwald_letnikov_weights(double alpha, std::size_t count);

// The older history of gl_blocked for one signal: lags >= memory_length in blocks of
// block_length lags. step() returns Σ_blocks (mean kernel over the block) × (sliding sum of the
// block's samples), for the kernel given (e.g. GL weights or the controller's fused kernel).
class BlockedTail {
 public:
  // `kernel` holds c_0 … c_{N−1} for every lag the run can reach (N = its samples).
  BlockedTail(const std::vector<double>& kernel, std::size_t memory_length, std::size_t block_length);

  // The contribution at sample k, with history[i] = e_i for i = 0 … k. Call for k = 0, 1, …
  double step(const double* history, std::size_t k);
  void reset();

  // The block means, for the lock-step controller that keeps its own sliding sums.
  const std::vector<double>& block_weights() const { return weights_; }

 private:
  std::size_t memory_, block_;
  std::vector<double> weights_;  // mean of the kernel over each block's lags
  std::vector<double> sums_;     // Σ e_{k−j} over each block's lags j
};

// One fractional operator applied sample by sample (the controller keeps its own fused form of
// the same sums; this class is the reference the tests check against analytic results).
class FractionalOperator {
 public:
  // `max_samples` bounds the number of step() calls for the GL methods (the history is
  // allocated once, here). Throws InputError for bad settings.
  FractionalOperator(double alpha, double sample_time_s, const FractionalSettings& settings,
                     std::size_t max_samples);

  // Feeds e_k and returns D^α[e]_k. Throws std::logic_error past max_samples.
  double step(double e);
  void reset();

 private:
  FractionalSettings settings_;
  std::vector<double> weights_;  // w_j (GL methods)
  double scale_ = 1.0;           // T0^−α
  std::vector<double> history_;         // e_0 … e_k (GL methods)
  std::vector<BlockedTail> tail_;       // gl_blocked: the older history (one, or none)
  std::vector<double> section_b0_, section_b1_, section_a1_, section_input_, section_output_;
  double oustaloup_gain_ = 1.0;
};

// Oustaloup's continuous approximation of s^α: gain K and the zeros/poles (rad/s, positive,
// meaning factors (s + ω'_k)/(s + ω_k)), k = −N … N.
struct OustaloupFilter {
  double gain = 1.0;
  std::vector<double> zeros;
  std::vector<double> poles;

  static OustaloupFilter design(double alpha, int order, double band_low_rad_s,
                                double band_high_rad_s);
  std::complex<double> frequency_response(double omega_rad_s) const;
};

// A first-order section (s + z)/(s + p) discretised with Tustin at T0:
// y_k = b0 x_k + b1 x_{k−1} − a1 y_{k−1}.
struct DiscreteSection {
  double b0, b1, a1;
  static DiscreteSection tustin(double zero_rad_s, double pole_rad_s, double sample_time_s);
};

}  // namespace fopid
