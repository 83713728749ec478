#pragma once
// Random numbers for rendering: PCG32 (O'Neill 2014, the pcg32_random_r
// reference) and a 64-bit mixer. Every pixel sample owns a stream derived only
// from (seed, pixel, sample), so which thread renders it never changes a bit.
#include <cstdint>

#include "engine/hostdevice.h"

namespace penumbra {

/// splitmix64's finaliser (Stafford's Mix13): a bijection whose output bits
/// each depend on all input bits, so nearby keys give unrelated seeds.
PN_HOST_DEVICE inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

class Pcg32 {  // 16 bytes: state and stream increment
 public:
  static constexpr std::uint64_t kDefaultState = 0x853c49e6748fea9bULL;
  static constexpr std::uint64_t kDefaultStream = 0xda3e39cb94b95bdbULL;

  PN_HOST_DEVICE Pcg32() : state_(kDefaultState), increment_(kDefaultStream) {}
  /// pcg32_srandom_r: the same (seed, stream) gives the reference sequence.
  PN_HOST_DEVICE Pcg32(std::uint64_t seed, std::uint64_t stream) { setSequence(seed, stream); }

  PN_HOST_DEVICE void setSequence(std::uint64_t seed, std::uint64_t stream) {
    state_ = 0u;
    increment_ = (stream << 1u) | 1u;  // the increment must be odd
    nextU32();
    state_ += seed;
    nextU32();
  }

  PN_HOST_DEVICE std::uint32_t nextU32() {
    const std::uint64_t old = state_;
    state_ = old * kMultiplier + increment_;
    const auto xorShifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rotation = static_cast<std::uint32_t>(old >> 59u);
    return (xorShifted >> rotation) | (xorShifted << ((0u - rotation) & 31u));
  }

  /// Uniform in [0, 1): the top 24 bits scaled by 2^-24, so 1.0f is never
  /// returned (rounding a full 32-bit value to float could give it).
  PN_HOST_DEVICE float nextFloat() { return static_cast<float>(nextU32() >> 8) * 0x1p-24f; }

  /// Jumps ahead by `delta` steps in O(log delta) (Brown, "Random number
  /// generation with arbitrary strides").
  PN_HOST_DEVICE void advance(std::uint64_t delta) {
    std::uint64_t accMult = 1u, accPlus = 0u, curMult = kMultiplier, curPlus = increment_;
    while (delta > 0) {
      if (delta & 1u) {
        accMult *= curMult;
        accPlus = accPlus * curMult + curPlus;
      }
      curPlus = (curMult + 1u) * curPlus;
      curMult *= curMult;
      delta >>= 1u;
    }
    state_ = accMult * state_ + accPlus;
  }

 private:
  static constexpr std::uint64_t kMultiplier = 6364136223846793005ULL;
  std::uint64_t state_;
  std::uint64_t increment_;
};

/// The random stream of one pixel sample; a function of its arguments only.
PN_HOST_DEVICE inline Pcg32 pixelSampleRng(std::uint64_t seed, std::uint32_t pixelIndex, std::uint32_t sampleIndex) {
  const std::uint64_t key = (static_cast<std::uint64_t>(pixelIndex) << 32) | sampleIndex;
  const std::uint64_t state = mix64(seed ^ mix64(key));
  const std::uint64_t stream = mix64(state + 0x9e3779b97f4a7c15ULL);
  return Pcg32(state, stream);
}

}  // namespace penumbra
