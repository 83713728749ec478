#pragma once
// What the wavefront renderer's workers share with renderOnGpu, which
// schedules them; internal to cuda/. A worker (a GPU with the scene
// uploaded, or the host backend) adds samples to the film sums of a band of
// rows; renderOnGpu (cuda/wavefront_host.cpp) runs the sample passes over
// the bands, each band taken by the next free worker, and stops between
// waves and passes. A pixel's sums depend on its samples only, never on the
// worker or on how the samples were split into waves, passes or bands.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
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
  std::uint64_t waves = 0;
  std::map<std::string, double> stageMs;  // summed kernel (or host loop) time per stage
};

/// The film sums of the rows [y0, y1), per pixel, in double and in sample
/// order (as raytrace's FilmTile and AovTile keep them); the arrays a render
/// does not need are empty.
struct WavefrontFilm {
  std::uint32_t y0 = 0, y1 = 0;
  std::vector<DVec3> weightedSum;  // sum w L
  std::vector<double> weightSum;   // sum w
  std::vector<float> low, high;    // the luminance range of the first round's samples (adaptive sampling)
  std::vector<std::uint32_t> rejected;  // samples with NaN or infinite radiance or weight
  // With the variance AOV: sum w^2 L^2, sum w^2 L, sum w^2.
  std::vector<DVec3> squaredWeightedSquares, squaredWeightedSum;
  std::vector<double> squaredWeightSum;
  // With the first-hit AOVs (engine/aov_layers.h), over the first round's samples.
  std::vector<double> firstHitWeight, coverage;
  std::vector<DVec3> albedo, normal;
  std::vector<float> depth;
  std::vector<std::uint8_t> refine;  // per pixel: takes adaptive sampling's extra samples
  std::uint32_t samplesDone = 0;     // samples [0, samplesDone) of the first round are in the sums
  std::uint32_t refineDone = 0;      // and [spp, spp + refineDone) of the refined pixels

  /// Empty sums of the rows, with the arrays `moments` (variance) and `firstHits` need.
  WavefrontFilm(std::uint32_t y0, std::uint32_t y1, std::uint32_t width, bool moments, bool firstHits);
  std::size_t pixels() const { return weightSum.size(); }
};

/// Samples [first, last) of every pixel of a film's rows; with `refine`,
/// adaptive sampling's extra samples of the pixels whose refine flag is set.
struct SampleSpan {
  std::uint32_t first = 0, last = 0;
  bool refine = false;
};

struct WaveHooks {
  /// Asked before each wave; true ends the run there, the waves done kept.
  std::function<bool()> stop;
  /// Told after each wave how many pixel samples it added.
  std::function<void(std::uint64_t samples)> done;
};

class WavefrontWorker {
 public:
  virtual ~WavefrontWorker() = default;
  /// Adds the span's samples to the film, wave by wave. The sums stay with
  /// the worker (on its GPU) until store() or a run on another film.
  virtual Status run(WavefrontFilm& film, const SampleSpan& span, const WaveHooks& hooks) = 0;
  /// Writes the sums the worker holds back into their film.
  virtual Status store() = 0;
  virtual WavefrontFigures figures() const = 0;
  virtual std::string device() const = 0;
};

struct WorkerSetup {
  std::uint32_t maxPathsPerWave = 1u << 20;
  bool moments = false;    // keep the variance AOV's sums
  bool firstHits = false;  // keep the first-hit AOVs' sums
};

Result<std::unique_ptr<WavefrontWorker>> makeHostWorker(const WavefrontScene& scene, const WorkerSetup& setup);
/// An Error when the build has no CUDA (cuda/no_cuda.cpp) or the device can not be used.
Result<std::unique_ptr<WavefrontWorker>> makeDeviceWorker(const WavefrontScene& scene, int device,
                                                          const WorkerSetup& setup);

}  // namespace penumbra::cuda
