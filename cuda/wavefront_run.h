#pragma once
// What one backend's run over a band of image rows returns, and the two
// backends' entry points; internal to cuda/ (renderOnGpu assembles them).
// Every run is a function of (backend, device, row range) only, so that
// several GPUs each take their own bands of rows (renderBands,
// cuda/wavefront_host.cpp).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cuda/wavefront_scene.h"
#include "engine/math.h"
#include "engine/status.h"

namespace penumbra::cuda {

struct WavefrontFigures {
  std::uint64_t primaryRays = 0;
  std::uint64_t secondaryRays = 0;
  std::uint64_t shadowRays = 0;     // any-hit queries plus transparent-shadow crossings
  std::uint64_t cutByDepth = 0;
  std::uint64_t cutByWeight = 0;
  std::uint64_t adaptivePixels = 0;
  std::uint64_t rejectedSamples = 0;
  std::uint64_t waves = 0;
  std::map<std::string, double> stageMs;  // summed kernel (or host loop) time per stage
};

/// The film sums of rows [y0, y1): per pixel sum(w L) and sum(w), in double.
struct WavefrontRows {
  std::uint32_t y0 = 0, y1 = 0;
  std::vector<DVec3> weightedSum;
  std::vector<double> weightSum;
  WavefrontFigures figures;
  std::string device;  // the card, or the host backend's name
};

Result<WavefrontRows> renderRowsOnHost(const WavefrontScene& scene, std::uint32_t y0, std::uint32_t y1,
                                       std::uint32_t maxPathsPerWave);
/// An Error when the build has no CUDA (cuda/no_cuda.cpp) or the device can not be used.
Result<WavefrontRows> renderRowsOnDevice(const WavefrontScene& scene, int device, std::uint32_t y0, std::uint32_t y1,
                                         std::uint32_t maxPathsPerWave);

}  // namespace penumbra::cuda
