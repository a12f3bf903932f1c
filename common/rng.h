#pragma once
/// @file
/// Counter-based random streams (doc 04: a draw depends only on (seed, stream, index), so a
/// result is bit-identical whatever the order or thread that asks for it).
///
/// The generator is SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014) applied to a hash of (seed, stream, index); normals come from
/// the Box-Muller transform. No std::*_distribution: their output is implementation-defined.

#include <cstdint>

namespace tricert {

/// One SplitMix64 finaliser step: a bijective mix of 64 bits.
constexpr std::uint64_t SplitMix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Uniform double in (0, 1) from 64 random bits: the centres of 2^52 equal cells, so the
/// extremes are 2^-53 and 1 - 2^-53, both exact (53 bits would round the top cell to 1.0).
constexpr double ToOpenUnit(std::uint64_t bits) noexcept {
  return (static_cast<double>(bits >> 12) + 0.5) * (1.0 / 4503599627370496.0);
}

/// A named stream of draws: draw k is a pure function of (seed, stream, k).
class CounterRng {
 public:
  constexpr CounterRng(std::uint64_t seed, std::uint64_t stream) noexcept
      : key_(SplitMix64(SplitMix64(seed) ^ (stream * 0xD1B54A32D192ED03ULL))) {}

  /// 64 random bits of draw k, sub-draw j (j < 4).
  constexpr std::uint64_t Bits(std::uint64_t k, std::uint64_t j = 0) const noexcept {
    return SplitMix64(key_ ^ SplitMix64(k * 4 + j));
  }
  /// Uniform in (0, 1).
  double Uniform(std::uint64_t k, std::uint64_t j = 0) const noexcept {
    return ToOpenUnit(Bits(k, j));
  }
  /// Standard normal draw k (Box-Muller on sub-draws 0 and 1).
  double Normal(std::uint64_t k) const noexcept;

 private:
  std::uint64_t key_;
};

}  // namespace tricert
