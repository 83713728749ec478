#pragma once
// The numbers of one pixel sample, a function of (kind, seed, pixel, sample,
// count) only, so which thread renders a sample never changes a bit.
//
// Every kind keeps the sample's PCG stream (pixelSampleRng) for the draws an
// integrator takes from rng() directly. Independent and stratified draw
// next1D/next2D from that stream too (the camera then places a stratified
// sample in its stratum: raytrace/camera_sample.h). Sobol gives each call
// its own dimension: call k of a sample is the Sobol (0,2)-sequence's point,
// in the first coordinate (1D) or both (2D), at this sample's index permuted
// by a hash of (seed, pixel, k), then Owen-scrambled by another hash of the
// same. The permutation pads the dimensions (no two calls see the samples
// in the same order, so a sample's coordinates are not correlated across
// calls) and the pixel in the hash decorrelates neighbouring pixels; each
// call on its own still sees the sequence's first `count` points, so with
// 2^k samples every 2D call's points fill every elementary interval of area
// 2^-k exactly once.
#include <cstdint>

#include "engine/math.h"
#include "engine/rng.h"
#include "engine/settings.h"
#include "raytrace/low_discrepancy.h"

namespace penumbra {

class PixelSampler {
 public:
  PixelSampler() = default;
  PixelSampler(SamplerKind kind, std::uint64_t seed, std::uint32_t pixel, std::uint32_t index, std::uint32_t count)
      : kind_(kind),
        rng_(pixelSampleRng(seed, pixel, index)),
        key_(mix64(seed ^ mix64(0x5bd1e9955bd1e995ULL ^ pixel))),
        index_(index),
        count_(count),
        depth_(scrambleDepth(count)) {}

  SamplerKind kind() const { return kind_; }
  /// The PCG stream of this sample, for draws that are not the sampler's dimensions.
  Pcg32& rng() { return rng_; }

  float next1D() {
    if (kind_ != SamplerKind::Sobol) return rng_.nextFloat();
    const std::uint64_t h = dimensionHash();
    const std::uint32_t i = sequenceIndex(h);
    return fixedToFloat(owenScramble(sobolDimension0(i), std::uint32_t(mix64(h) >> 32), depth_));
  }

  Vec2 next2D() {
    if (kind_ != SamplerKind::Sobol) {
      const float x = rng_.nextFloat();  // two statements: the order of draws is fixed
      const float y = rng_.nextFloat();
      return Vec2(x, y);
    }
    const std::uint64_t h = dimensionHash();
    const std::uint32_t i = sequenceIndex(h);
    const std::uint64_t scramble = mix64(h);
    return Vec2(fixedToFloat(owenScramble(sobolDimension0(i), std::uint32_t(scramble), depth_)),
                fixedToFloat(owenScramble(sobolDimension1(i), std::uint32_t(scramble >> 32), depth_)));
  }

 private:
  /// Digits scrambled one by one: enough for the samples of a pixel to sit
  /// one to an interval in each coordinate (owenScramble), plus two.
  static int scrambleDepth(std::uint32_t count) {
    int bits = 0;
    while (bits < 24 && (std::uint64_t(1) << bits) < count) ++bits;
    return bits + 2;
  }
  std::uint64_t dimensionHash() { return mix64(key_ + 0x9e3779b97f4a7c15ULL * ++dimension_); }
  /// The sequence point this sample takes in the current dimension: its
  /// index permuted within its block of `count` (samples past count, which
  /// adaptive sampling adds, take the next blocks).
  std::uint32_t sequenceIndex(std::uint64_t hash) const {
    return index_ / count_ * count_ + permuteIndex(index_ % count_, count_, hash);
  }

  SamplerKind kind_ = SamplerKind::Stratified;
  Pcg32 rng_;
  std::uint64_t key_ = 0;
  std::uint32_t index_ = 0, count_ = 1;
  int depth_ = 2;
  std::uint32_t dimension_ = 0;
};

}  // namespace penumbra
