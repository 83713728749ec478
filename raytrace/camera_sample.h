#pragma once
// The camera ray of one pixel sample, shared by every integrator so that they
// all see the same film positions for the same (seed, pixel, sample).
#include "engine/camera.h"
#include "engine/rng.h"
#include "engine/sampling.h"
#include "raytrace/film.h"
#include "raytrace/filter.h"
#include "raytrace/pixel_sampler.h"

namespace penumbra {

struct CameraSample {
  Ray ray;
  float filterWeight;  // f / pdf of the film position (raytrace/filter.h)
};

/// Sample `index` of `count` of pixel (x, y). Takes the sampler's first two
/// 2D draws: the film position (the jitter within the sample's stratum for
/// the stratified sampler), then the lens position. For the PCG samplers
/// these are the stream's first four numbers.
inline CameraSample cameraSample(const CameraFrame& camera, const Filter& filter, int x, int y, std::uint32_t index,
                                 std::uint32_t count, PixelSampler& sampler) {
  const Vec2 u = sampler.next2D();
  const FilterSample f = filter.sample(sampler.kind() == SamplerKind::Stratified ? stratifiedSample2D(index, count, u) : u);
  const Vec2 lens = sampler.next2D();
  const Vec2 film(float(x) + 0.5f + f.offset.x, float(y) + 0.5f + f.offset.y);
  return {camera.generate(film.x, film.y, lens), f.weight};
}

/// The 4x4 pixel block at (bx, by) clipped to a tile: the lanes of one
/// 16-wide packet, lane i at (bx + i % 4, by + i / 4).
struct PixelBlock {
  int px[16], py[16];
  bool inside[16];
  int lanes = 0;  // how many of the 16 lie inside the tile

  PixelBlock(int bx, int by, const TileRect& rect) {
    for (int i = 0; i < 16; ++i) {
      px[i] = bx + (i & 3);
      py[i] = by + (i >> 2);
      inside[i] = rect.contains(px[i], py[i]);
      lanes += inside[i] ? 1 : 0;
    }
  }
};

/// Sample `s` of every inside lane of a block: its camera ray, filter weight
/// and the lane's sampler, positioned just after the camera's draws.
struct CameraPacket {
  PixelSampler samplers[16];
  Ray rays[16];
  float weights[16] = {};

  CameraPacket(const CameraFrame& camera, const Filter& filter, SamplerKind kind, std::uint64_t seed, int imageWidth,
               const PixelBlock& block, std::uint32_t s, std::uint32_t count) {
    for (int i = 0; i < 16; ++i) {
      if (!block.inside[i]) continue;
      const std::uint32_t pixel = std::uint32_t(block.py[i]) * std::uint32_t(imageWidth) + std::uint32_t(block.px[i]);
      samplers[i] = PixelSampler(kind, seed, pixel, s, count);
      const CameraSample c = cameraSample(camera, filter, block.px[i], block.py[i], s, count, samplers[i]);
      rays[i] = c.ray;
      weights[i] = c.filterWeight;
    }
  }
};

}  // namespace penumbra
