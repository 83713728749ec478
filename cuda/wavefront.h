#pragma once
// The GPU renderer: --integrator raycast and whitted as a wavefront of ray
// queues (camera, closest-hit, shading, shadow and accumulation stages) on a
// CUDA device, or the very same stage functions run in loops on the host (the
// host backend, which is how machines without a GPU test the renderer's
// logic). Plain C++: no CUDA header.
//
// Images correspond to raytrace's render() sample by sample: the same random
// streams (pixelSampleRng, the same draw order), the same filter importance
// sampling and film sums, the same sample passes (engine/sample_passes.h).
// They differ by float rounding only: the triangle test (Woop's watertight
// test against Embree's) and world-space instead of object-space hit points
// for instanced meshes (the kernels are built without FMA contraction,
// cuda/CMakeLists.txt, so the device and the host backend agree); those move
// a hit point by ulps, and rarely a ray grazing an edge to the other triangle
// or a shadow ray's verdict at a silhouette.
#include <cstdint>
#include <functional>
#include <string>

#include "engine/aov_layers.h"
#include "engine/cancel.h"
#include "engine/completion.h"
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
  /// pixel of a band of rows, as many as fit (at least one) within a pass.
  std::uint32_t maxPathsPerWave = 1u << 20;
  /// Layers to compute beside the image (engine/aov_layers.h), from the
  /// first hits of the camera rays the image's samples trace anyway.
  AovSet aovs;
  /// Stop at the end of the sample pass that reaches this many seconds of
  /// rendering (0: no limit), as raytrace's render() does.
  double timeLimitSeconds = 0.0;
  /// Set from elsewhere (another thread, a signal handler) to stop before the
  /// next wave; the image holds the waves done.
  const CancelToken* cancel = nullptr;
  /// Called after each wave with the pixel samples done and those asked for
  /// (adaptive sampling's extra samples included); from the worker threads,
  /// so it must be thread-safe and quick.
  std::function<void(std::uint64_t done, std::uint64_t total)> onProgress;
  bool showProgress = false;  // a progress bar on stderr when it is a terminal
  /// Render only the first this many sample passes (0: all), as a render
  /// stopped there would: what a stopped render is compared with.
  std::uint32_t maxPasses = 0;
};

struct GpuRenderOutput {
  Image image;  // linear radiance, camera.width x camera.height, with the AOV layers asked for
  /// device, gpu.kernel_ms.<stage>, rays.{primary,shadow,secondary,total},
  /// rays.<kind>_mrays_per_second (rays over the kernel time of their trace
  /// stage), render.*, bvh.*, scene.*, image.*
  Stats stats;
  Completion completion = Completion::Complete;
  /// Samples every pixel has, and the most any pixel has: a stopped render
  /// holds samples [0, n) of every pixel of a band of rows, n at a wave
  /// boundary; with one worker the image is one band, so they are equal.
  std::uint32_t samplesAll = 0;
  std::uint32_t samplesMost = 0;
  bool partial() const { return completion != Completion::Complete; }
};

/// Renders scene.camera's view with settings.integrator (raycast or whitted).
/// An Error when the build has no CUDA or there is no device (Device
/// backend), or for what the GPU renderer does not do yet (CSG objects, image
/// textures, other integrators): each message says to use --device cpu.
Result<GpuRenderOutput> renderOnGpu(const Scene& scene, const RenderSettings& settings,
                                    const GpuRenderOptions& options = {});

}  // namespace penumbra::cuda
