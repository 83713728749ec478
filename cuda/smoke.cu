#include "cuda/smoke.h"

#include <limits>

#include "cuda/check.h"
#include "cuda/device.h"
#include "cuda/device_buffer.h"

namespace penumbra::cuda {

namespace {

__global__ void closestSphereHitKernel(const Sphere* spheres, int sphereCount, const Ray* rays, int rayCount,
                                       float* nearest) {
  const int i = int(blockIdx.x * blockDim.x + threadIdx.x);
  if (i < rayCount) nearest[i] = closestSphereHit(spheres, sphereCount, rays[i]);
}

Result<std::vector<float>> runKernel(const std::vector<Sphere>& spheres, const std::vector<Ray>& rays) {
  DeviceBuffer<Sphere> deviceSpheres;
  DeviceBuffer<Ray> deviceRays;
  DeviceBuffer<float> deviceNearest;
  if (Status s = deviceSpheres.upload(spheres); !s) return s.error();
  if (Status s = deviceRays.upload(rays); !s) return s.error();
  if (Status s = deviceNearest.allocate(rays.size()); !s) return s.error();

  constexpr int kThreadsPerBlock = 128;
  const int rayCount = int(rays.size());
  const int blocks = (rayCount + kThreadsPerBlock - 1) / kThreadsPerBlock;
  closestSphereHitKernel<<<blocks, kThreadsPerBlock>>>(deviceSpheres.data(), int(spheres.size()), deviceRays.data(),
                                                       rayCount, deviceNearest.data());
  CUDA_CHECK_LAUNCH(closestSphereHitKernel);

  std::vector<float> nearest;
  if (Status s = deviceNearest.download(nearest); !s) return s.error();
  return nearest;
}

}  // namespace

Result<std::vector<float>> intersectSpheresOnDevice(const std::vector<Sphere>& spheres, const std::vector<Ray>& rays) {
  constexpr std::size_t kMaxCount = std::size_t(std::numeric_limits<int>::max());
  if (spheres.size() > kMaxCount || rays.size() > kMaxCount) {
    return Error{"intersectSpheresOnDevice: at most 2^31 - 1 spheres and rays in one call"};
  }
  if (rays.empty()) return std::vector<float>{};
  if (deviceCount() == 0) return Error{deviceDescription(0)};
  return runKernel(spheres, rays);
}

}  // namespace penumbra::cuda
