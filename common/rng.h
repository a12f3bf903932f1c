#pragma once
/// @file
/// Counter-based random streams (doc 04: a draw depends only on (seed, stream, index), so a
/// result is bit-identical whatever the order, thread, rank or machine that asks for it).
///
/// The generator is Random123's Philox4x32-10 (Salmon, Moraes, Dror, Shaw, "Parallel random
/// numbers: as easy as 1, 2, 3", SC'11; it passes TestU01 BigCrush), a keyed bijection of a
/// 128-bit counter: draw (k, j) of stream (seed, stream) is Philox4x32-10(counter, key) with
///
///   key     = (seed mod 2^32, seed / 2^32)                     the 64 bits of the seed
///   counter = (k mod 2^32, k / 2^32 + j 2^30, stream mod 2^32, stream / 2^32)
///
/// and the draw's 64 bits are the first two output words (word 0 low). Philox4x32's key has
/// 64 bits and (seed, stream) 128, so the stream goes into the counter's upper half: the map
/// (seed, stream, k < 2^62, j < 4) -> (key, counter) is then injective and no two draws of
/// any two streams share a Philox input (a 64-bit hash of (seed, stream) into the key would
/// let two streams coincide). Different keys or counters give outputs as unrelated as the
/// cipher's rounds make them: that is the counter-based generator's whole claim.
///
/// Normals come from the inverse of the normal CDF (Wichura's AS241 PPND16, Applied
/// Statistics 37(3), 1988, about 16 digits) of one uniform, with a natural logarithm written
/// here in IEEE arithmetic (LogIeee): the only libm call left is std::sqrt, which IEEE 754
/// requires to be correctly rounded, so a draw does not depend on the platform's libm. The
/// file is compiled with the project's -ffp-contract=off (no fused multiply-add changes a
/// rounding). No std::*_distribution: their output is implementation-defined.

#include <Random123/philox.h>

#include <cstdint>

namespace tricert {

/// One SplitMix64 finaliser step: a bijective mix of 64 bits (Steele, Lea, Flood, OOPSLA
/// 2014). Not the generator any more (Philox4x32-10 is); kept for hashing a name or an index
/// into a seed where a caller wants one.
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

/// The Philox4x32-10 block function of Random123 (counter, key) -> 4 words.
inline r123::Philox4x32::ctr_type Philox4x32_10(r123::Philox4x32::ctr_type ctr,
                                                 r123::Philox4x32::key_type key) noexcept {
  return r123::Philox4x32_R<10>()(ctr, key);
}

/// Natural logarithm in IEEE double arithmetic only (no libm call): x = 2^e m with frexp and
/// ldexp (exact), m in [sqrt(1/2), sqrt(2)), and log(m) = log1p(f), f = m - 1, from
/// s = f / (2 + f) and fdlibm's minimax polynomial R(s^2) for 2 atanh(s) (Sun's e_log.c,
/// |error| < 2^-58.45), combined with ln 2 split in a high part of 32 bits (e ln2_hi exact)
/// and a low part. Error below 1 ulp against the exact logarithm (tests/common/rng_test.cc
/// sweeps it against std::log). log(0) = -inf, log(x < 0) and log(NaN) = NaN, log(inf) = inf.
double LogIeee(double x) noexcept;

/// The standard normal quantile Phi^-1(p) for p in (0, 1) (Wichura, AS241 PPND16: rational
/// approximations in three regions, about 1e-16 relative), with LogIeee and std::sqrt.
/// Returns NaN outside (0, 1): the callers' p come from ToOpenUnit.
double NormalQuantile(double p) noexcept;

/// A named stream of draws: draw k is a pure function of (seed, stream, k).
class CounterRng {
 public:
  /// The largest draw index + 1 (the counter's word 1 keeps 30 bits of k, 2 of j).
  static constexpr std::uint64_t kMaxDraws = std::uint64_t{1} << 62;

  constexpr CounterRng(std::uint64_t seed, std::uint64_t stream) noexcept
      : key_{{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}},
        stream_lo_(static_cast<std::uint32_t>(stream)),
        stream_hi_(static_cast<std::uint32_t>(stream >> 32)) {}

  /// 64 random bits of draw k, sub-draw j.
  /// @pre k < kMaxDraws, j < 4 (higher bits would alias another draw; every caller indexes
  ///      by sample, far below 2^62).
  std::uint64_t Bits(std::uint64_t k, std::uint64_t j = 0) const noexcept {
    const r123::Philox4x32::ctr_type ctr = {{static_cast<std::uint32_t>(k),
                                             static_cast<std::uint32_t>(k >> 32) | static_cast<std::uint32_t>(j << 30),
                                             stream_lo_, stream_hi_}};
    const auto out = Philox4x32_10(ctr, key_);
    return static_cast<std::uint64_t>(out.v[0]) | (static_cast<std::uint64_t>(out.v[1]) << 32);
  }
  /// Uniform in (0, 1).
  double Uniform(std::uint64_t k, std::uint64_t j = 0) const noexcept {
    return ToOpenUnit(Bits(k, j));
  }
  /// Standard normal draw k: NormalQuantile(Uniform(k, 0)). Its range is
  /// +-Phi^-1(1 - 2^-53) = +-8.21 (the uniform's extreme cells).
  double Normal(std::uint64_t k) const noexcept { return NormalQuantile(Uniform(k, 0)); }

 private:
  r123::Philox4x32::key_type key_;
  std::uint32_t stream_lo_, stream_hi_;
};

}  // namespace tricert
