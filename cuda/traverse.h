#pragma once
// Batches of rays traced through a GpuBvh on the CUDA device: closest hit and
// any hit (shadow rays). Plain C++: no CUDA header. Each call uploads what it
// needs and waits for the answers; the timed variant keeps the BVH and rays
// resident and launches the kernel repeatedly.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cuda/bvh_build.h"
#include "cuda/bvh_traverse.h"
#include "engine/ray.h"
#include "engine/status.h"

namespace penumbra::cuda {

enum class TraceQuery : std::uint8_t { Closest, Any };

/// One ray per thread in a grid that covers the batch, or Aila & Laine's
/// persistent threads: a grid that just fills the GPU, whose warps take 32
/// rays at a time from a global atomic counter until the batch is done.
/// Variants of the persistent kernels exist for measuring: PersistentSpeculative
/// (any-hit queries traverse speculatively, cuda/bvh_traverse.h; the default
/// does not, measured faster on Hopper, bench/gpu.md) and
/// PersistentHighOccupancy (registers capped for 62.5% occupancy instead of
/// 50%; same answers).
enum class TraceScheduling : std::uint8_t {
  OneRayPerThread,
  PersistentThreads,
  PersistentSpeculative,
  PersistentHighOccupancy,
};

/// The closest hit of every ray, in TriangleSoup numbering (GpuHit::triangle).
Result<std::vector<GpuHit>> traceClosest(const GpuBvh& bvh, const std::vector<Ray>& rays,
                                         TraceScheduling scheduling = TraceScheduling::PersistentThreads);
/// 1 where anything lies in (tMin, tMax), 0 elsewhere.
Result<std::vector<std::uint8_t>> traceAny(const GpuBvh& bvh, const std::vector<Ray>& rays,
                                           TraceScheduling scheduling = TraceScheduling::PersistentThreads);

struct TraceTiming {
  double medianMs = 0.0;  // kernel time per batch, cudaEvent timing
  double minMs = 0.0;
  double maxMs = 0.0;
  int repeats = 0;
  double mraysPerSecond() const { return medianMs > 0.0 ? double(rays) / (medianMs * 1e3) : 0.0; }
  std::size_t rays = 0;
};

struct TraceBenchOptions {
  TraceScheduling scheduling = TraceScheduling::PersistentThreads;
  int warmup = 3;
  int repeats = 20;
};

/// Times the kernel alone (no transfers): warm-up launches, then the median of `repeats`.
Result<TraceTiming> timeTrace(const GpuBvh& bvh, const std::vector<Ray>& rays, TraceQuery query,
                              const TraceBenchOptions& options = {});

/// A BVH kept resident on one device for many batches of any-hit rays (the
/// raycast form factors' visibility): the tree is uploaded once, the ray and
/// answer buffers grow to the largest batch and are reused.
class OcclusionTracer {
 public:
  static Result<std::unique_ptr<OcclusionTracer>> create(const GpuBvh& bvh, int device = 0);
  ~OcclusionTracer();
  OcclusionTracer(const OcclusionTracer&) = delete;
  OcclusionTracer& operator=(const OcclusionTracer&) = delete;

  /// occluded[i] = 1 when anything lies in (tMin, tMax) of rays[i] (persistent threads); waits for the answer.
  Status traceAny(std::span<const Ray> rays, std::vector<std::uint8_t>& occluded);
  int device() const;
  /// Kernel time summed over the batches so far (cudaEvent timing), and the rays traced.
  double kernelSeconds() const;
  std::uint64_t raysTraced() const;

 private:
  struct Impl;
  explicit OcclusionTracer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace penumbra::cuda
