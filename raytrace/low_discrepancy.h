#pragma once
// The pieces of a padded, scrambled Sobol sampler, each a pure function:
// the first two dimensions of Sobol's sequence, which together are a
// (0,2)-sequence in base 2 and need no table of direction numbers; Owen's
// nested uniform scrambling driven by a hash, which keeps every elementary
// interval's single point while randomising where in it the point falls;
// and a seeded permutation of [0, n) that shuffles the sample order of one
// dimension pair against the others (padding: pairs of one pixel stay
// uncorrelated, yet each pair on its own is still the sequence's first n
// points). Values are 32-bit fixed point fractions (v / 2^32).
#include <cstdint>

#include "engine/hostdevice.h"
#include "engine/rng.h"

namespace penumbra {

/// Bits reversed: the radical inverse in base 2, the sequence's first dimension
/// (van der Corput).
PN_HOST_DEVICE inline std::uint32_t reverseBits32(std::uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
  return (v >> 16) | (v << 16);
}

PN_HOST_DEVICE inline std::uint32_t sobolDimension0(std::uint32_t index) { return reverseBits32(index); }

/// Sobol's second dimension. Its primitive polynomial is x + 1, so every
/// direction number m_k is 1 and v_k = v_{k-1} xor (v_{k-1} >> 1): the
/// generator matrix is Pascal's triangle mod 2.
PN_HOST_DEVICE inline std::uint32_t sobolDimension1(std::uint32_t index) {
  std::uint32_t v = 0x80000000u, x = 0u;
  for (; index != 0u; index >>= 1, v ^= v >> 1)
    if (index & 1u) x ^= v;
  return x;
}

/// A 32-bit mixer (Wellons' lowbias32 constants): cheap, and each output bit
/// depends on every input bit.
PN_HOST_DEVICE inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

/// Owen's nested uniform scramble of the top 24 bits (all a float in [0, 1)
/// keeps): digit k is flipped by a hash of the seed and the k digits above
/// it, so points that share a prefix share its flips and every elementary
/// interval maps onto one of the same size. Below `depth` digits the rest
/// are flipped together, by one hash of the seed and the depth-digit prefix:
/// once a point set's points sit one to an interval of that depth (2^depth
/// points of a net), that is the same distribution as flipping each digit on
/// its own, for depth + 1 hashes instead of 24. The low 8 bits are cleared.
PN_HOST_DEVICE inline std::uint32_t owenScramble(std::uint32_t v, std::uint32_t seed, int depth = 24) {
  if (depth > 24) depth = 24;
  const std::uint32_t key = hash32(seed ^ 0x68e31da4u);
  std::uint32_t flips = 0u;
  for (int level = 0; level < depth; ++level) {
    // The digits above this one, with a marker bit that tells the level apart.
    const std::uint32_t prefix = level == 0 ? 1u : ((v >> (32 - level)) | (1u << level));
    flips |= (hash32(prefix + key) >> 31) << (31 - level);
  }
  if (depth < 24) {
    const std::uint32_t prefix = depth == 0 ? 1u : ((v >> (32 - depth)) | (1u << depth));
    const std::uint32_t below = (0xffffffffu >> depth) & 0xffffff00u;
    flips |= hash32(hash32(prefix + key) ^ 0x9e3779b9u) & below;
  }
  return (v ^ flips) & 0xffffff00u;
}

/// Element i of a seeded permutation of [0, n): a bijection of the
/// ceil(log2 n)-bit numbers (xor, odd multiplications and right xorshifts,
/// each invertible modulo 2^bits), walked along its cycle until it lands
/// below n, which it must since i is (an i past n is taken modulo n first).
PN_HOST_DEVICE inline std::uint32_t permuteIndex(std::uint32_t i, std::uint32_t n, std::uint64_t seed) {
  if (n <= 1u) return 0u;
  i %= n;
  int bits = 1;
  while (bits < 32 && (std::uint64_t(1) << bits) < n) ++bits;
  const std::uint32_t mask = bits == 32 ? 0xffffffffu : (1u << bits) - 1u;
  const std::uint32_t a = std::uint32_t(seed), b = std::uint32_t(seed >> 32);
  const int shift = bits / 2 + 1;
  do {
    i = (i ^ a) & mask;
    i = (i * 0x9e3779b1u) & mask;
    i ^= i >> shift;
    i = (i * (b | 1u)) & mask;
    i = (i + (a >> 7)) & mask;
    i ^= i >> shift;
    i = (i * 0x85ebca6bu) & mask;
    i ^= i >> (shift > 1 ? shift - 1 : 1);
  } while (i >= n);
  return i;
}

/// A 32-bit fixed-point fraction as a float in [0, 1): the top 24 bits, so 1 is never reached.
PN_HOST_DEVICE inline float fixedToFloat(std::uint32_t v) { return float(v >> 8) * 0x1p-24f; }

}  // namespace penumbra
