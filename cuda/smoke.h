#pragma once
// The smoke test of the device path: engine math (rays, box slabs, the
// analytic shapes) compiled unchanged into a kernel and run there, so that
// a header which stops compiling or computing the same in device code shows
// in tests/cuda/device_test.cpp. Plain C++: no CUDA header is needed to use it.
#include <vector>

#include "engine/shape_intersect.h"
#include "engine/status.h"

namespace penumbra::cuda {

/// The nearest t in (tMin, tMax) at which `ray` crosses any sphere's surface,
/// +inf when it crosses none. Each sphere's box is tested first with slabs(),
/// as a BVH node would be, then the sphere with closestHit(). The same code
/// runs on the host and in the kernel.
PN_HOST_DEVICE inline float closestSphereHit(const Sphere* spheres, int count, Ray ray) {
  float nearest = kInfinity;
  for (int i = 0; i < count; ++i) {
    const Shape shape(spheres[i]);
    if (slabs(shapeBounds(shape), ray).empty()) continue;
    SpanPoint hit;
    if (closestHit(shape, ray, hit)) {
      nearest = hit.t;
      ray.tMax = hit.t;
    }
  }
  return nearest;
}

/// closestSphereHit() for every ray, computed on CUDA device 0: one t per ray.
/// An Error when there is no device or a CUDA call fails.
Result<std::vector<float>> intersectSpheresOnDevice(const std::vector<Sphere>& spheres, const std::vector<Ray>& rays);

}  // namespace penumbra::cuda
