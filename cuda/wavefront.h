#pragma once
// The GPU renderer: --integrator raycast and whitted as a wavefront of ray
// queues (camera, closest-hit, shading, shadow and accumulation stages) on a
// CUDA device, or the very same stage functions run in loops on the host (the
// host backend, which is how machines without a GPU test the renderer's
// logic). Plain C++: no CUDA header.
//
// Images correspond to raytrace's render() sample by sample: the same random
// streams (pixelSampleRng, the same draw order), the same filter importance
// sampling and film sums. They differ by float rounding only: the triangle
// test (Woop's watertight test against Embree's) and world-space instead of
// object-space hit points for instanced meshes (the kernels are built without
// FMA contraction, cuda/CMakeLists.txt, so the device and the host backend
// agree); those move a hit point by ulps, and rarely a ray grazing an edge to
// the other triangle or a shadow ray's verdict at a silhouette.
#include <cstdint>
#include <string>

#include "engine/image.h"
#include "engine/scene.h"
#include "engine/settings.h"
#include "engine/stats.h"
#include "engine/status.h"

namespace penumbra::cuda {

enum class GpuBackend : std::uint8_t {
  Device,  // CUDA kernels on options.device
  Host,    // the same stages in loops on this thread
};

struct GpuRenderOptions {
  GpuBackend backend = GpuBackend::Device;
  int device = 0;  // CUDA device index when gpus == 1
  /// GPUs the image's row bands are shared out over (0 = every visible one,
  /// CUDA_VISIBLE_DEVICES chooses); the scene and BVH are copied to each.
  /// The Host backend takes it as a count of worker threads. A pixel's
  /// samples never depend on which worker traced them, so the image is
  /// bit-identical for any count.
  int gpus = 1;
  /// Runs `gpus` virtual GPUs on device 0 (tests; also PENUMBRA_FORCE_GPUS).
  int forceVirtualGpus = 0;
  /// Pixel samples traced together; a wave covers whole samples of every
  /// pixel, as many as fit (at least one).
  std::uint32_t maxPathsPerWave = 1u << 20;
};

struct GpuRenderOutput {
  Image image;  // linear radiance, camera.width x camera.height
  /// device, gpu.kernel_ms.<stage>, rays.{primary,shadow,secondary,total},
  /// rays.<kind>_mrays_per_second (rays over the kernel time of their trace
  /// stage), render.*, bvh.*, scene.*, image.*
  Stats stats;
};

/// Renders scene.camera's view with settings.integrator (raycast or whitted).
/// An Error when the build has no CUDA or there is no device (Device
/// backend), or for what the GPU renderer does not do yet (CSG objects, image
/// textures, other integrators): each message says to use --device cpu.
Result<GpuRenderOutput> renderOnGpu(const Scene& scene, const RenderSettings& settings,
                                    const GpuRenderOptions& options = {});

}  // namespace penumbra::cuda
