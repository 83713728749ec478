#include "cuda/bvh_wide_traverse.h"

namespace penumbra::cuda {

std::vector<GpuHit> traceClosestWideOnHost(const GpuWideBvh& bvh, const std::vector<Ray>& rays) {
  std::vector<GpuHit> hits(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i)
    traverseWideBvh<false>(bvh.nodes.data(), bvh.triangles.data(), rays[i], hits[i]);
  return hits;
}

std::vector<std::uint8_t> traceAnyWideOnHost(const GpuWideBvh& bvh, const std::vector<Ray>& rays) {
  std::vector<std::uint8_t> occluded(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    GpuHit hit;
    occluded[i] = traverseWideBvh<true>(bvh.nodes.data(), bvh.triangles.data(), rays[i], hit) ? 1 : 0;
  }
  return occluded;
}

}  // namespace penumbra::cuda
