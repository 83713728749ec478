#pragma once
// Embree's answers in TriangleSoup numbering: the reference the GPU layout is
// held to, ray by ray.
#include <cstdint>
#include <vector>

#include "cuda/bvh_build.h"
#include "raytrace/embree_scene.h"
#include "validation/ray_sets.h"

namespace penumbra::cuda {

inline std::vector<ReferenceHit> embreeClosest(const EmbreeScene& embree, const TriangleSoup& soup,
                                               const std::vector<Ray>& rays) {
  std::vector<ReferenceHit> hits(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    RayHit h;
    if (embree.intersect(rays[i], h)) hits[i] = {h.t, soup.fromEmbree(h.geomId, h.primId, h.instId)};
    else hits[i] = {kInfinity, kNoReferenceHit};
  }
  return hits;
}

inline std::vector<std::uint8_t> embreeOccluded(const EmbreeScene& embree, const std::vector<Ray>& rays) {
  std::vector<std::uint8_t> occluded(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) occluded[i] = embree.occluded(rays[i]) ? 1 : 0;
  return occluded;
}

}  // namespace penumbra::cuda
