#pragma once
// The camera ray of one pixel sample, shared by every integrator so that they
// all see the same film positions for the same (seed, pixel, sample).
#include "engine/camera.h"
#include "engine/rng.h"
#include "engine/sampling.h"
#include "raytrace/filter.h"

namespace penumbra {

struct CameraSample {
  Ray ray;
  float filterWeight;  // f / pdf of the film position (raytrace/filter.h)
};

/// Sample `index` of `count` of pixel (x, y). Draws four numbers from rng:
/// the jitter within the sample's stratum, then the lens position.
inline CameraSample cameraSample(const CameraFrame& camera, const Filter& filter, int x, int y, std::uint32_t index,
                                 std::uint32_t count, Pcg32& rng) {
  const float jx = rng.nextFloat();
  const float jy = rng.nextFloat();
  const FilterSample f = filter.sample(stratifiedSample2D(index, count, Vec2(jx, jy)));
  const float lx = rng.nextFloat();
  const float ly = rng.nextFloat();
  const Vec2 film(float(x) + 0.5f + f.offset.x, float(y) + 0.5f + f.offset.y);
  return {camera.generate(film.x, film.y, Vec2(lx, ly)), f.weight};
}

}  // namespace penumbra
