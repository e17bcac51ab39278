#pragma once
// Counter-based random numbers: each value is a pure function of a key, with no generator state.
//
// A key is a chain of 64-bit words (a seed, then e.g. a stream, a draw index, a field, a sample):
//   CounterKey(seed).then(stream).then(draw).then(field).uniform()
// Any thread, any process, or a resumed run that builds the same chain gets the same number, bit
// for bit, and the number at one key never depends on which other keys were used first (unlike
// a sequential engine, where value k needs the k before it).
//
// The hash is SplitMix64's output function (the "Mix13" finaliser of Stafford, as in Steele, Lea
// and Flood 2014), a bijection of 64-bit words with full avalanche; a key word is scrambled, then
// XOR-ed into the chain and scrambled again, so for one prefix, distinct last words give distinct
// chains. Uniforms and Gaussians come from our own arithmetic (no std:: distribution, whose
// algorithms differ between standard libraries). The integer part is exact on every platform;
// the Gaussian uses std::log, std::sqrt, std::erfc and std::exp, so it is bit for bit the same for
// one build and C library (every thread and process of a run), not necessarily across C libraries.
#include <cstdint>
#include <string_view>

namespace fopid {

// SplitMix64's output function: mix64(0x9e3779b97f4a7c15) is the first output of SplitMix64
// seeded with 0, 0xe220a8397b1dcdaf.
constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class CounterKey {
 public:
  constexpr explicit CounterKey(std::uint64_t seed) noexcept : chain_(mix64(seed + kGolden)) {}

  // The key extended by one word.
  constexpr CounterKey then(std::uint64_t word) const noexcept {
    return CounterKey(Chain{mix64(chain_ ^ mix64(word + kGolden))});
  }

  // 64 random bits of this key. Whitened once more, so that a key's bits and the chain of a
  // longer key built from it are not the same word.
  constexpr std::uint64_t bits() const noexcept { return mix64(chain_ ^ kOutput); }

  // A uniform number in the open interval (0, 1): (j + 1/2) 2^-52 for j = the top 52 bits, so
  // never 0 or 1, every value exact, and 1 − u is a value too (the set is symmetric about 1/2).
  double uniform() const noexcept {
    return (static_cast<double>(bits() >> 12) + 0.5) * 0x1p-52;
  }

  // A standard normal number: standard_normal_quantile(uniform()).
  double normal() const noexcept;

  constexpr bool operator==(const CounterKey&) const = default;

 private:
  static constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;  // SplitMix64's increment
  static constexpr std::uint64_t kOutput = 0xd1b54a32d192ed03ULL;  // any odd constant ≠ kGolden
  struct Chain {
    std::uint64_t value;
  };
  constexpr explicit CounterKey(Chain chain) noexcept : chain_(chain.value) {}

  std::uint64_t chain_;
};

// A 64-bit word for a text (e.g. a scenario id), to use as a key word: FNV-1a over the bytes,
// then mix64. Different texts give different words except with probability ~2^-64.
constexpr std::uint64_t text_word(std::string_view text) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a offset basis
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;  // FNV prime
  }
  return mix64(h);
}

// Φ(x), the standard normal distribution function, to full double precision in both tails
// (0.5 erfc(−x/√2)).
double standard_normal_cdf(double x) noexcept;

// Φ⁻¹(p) for p in (0, 1): Acklam's rational approximation (relative error < 1.2e-9), refined by
// one Halley step on Φ to about machine precision. Computed on the lower half only and mirrored
// (Φ⁻¹(1 − p) = −Φ⁻¹(p) exactly), so that the upper tail is as accurate as the lower.
// p outside (0, 1) or NaN gives NaN; callers pass uniform() values, which are always inside.
double standard_normal_quantile(double p) noexcept;

}  // namespace fopid
