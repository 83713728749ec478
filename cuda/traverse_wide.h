#pragma once
// Batches of rays traced through a GpuWideBvh (the 8-wide compressed layout,
// cuda/bvh_wide.h) on the CUDA device, in the shape of cuda/traverse.h, so
// that one run can time both layouts on the same rays. Plain C++: no CUDA header.
#include <cstdint>
#include <vector>

#include "cuda/bvh_wide.h"
#include "cuda/bvh_wide_traverse.h"
#include "cuda/traverse.h"
#include "engine/ray.h"
#include "engine/status.h"

namespace penumbra::cuda {

/// The closest hit of every ray, in TriangleSoup numbering (GpuHit::triangle).
/// Scheduling: OneRayPerThread or PersistentThreads; the wide any-hit
/// traversal does not speculate, so PersistentSpeculative is
/// PersistentThreads; PersistentHighOccupancy caps the registers as for the 2-wide
/// kernels; PersistentWithContraction is not built for this layout (an Error).
Result<std::vector<GpuHit>> traceClosestWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays,
                                             TraceScheduling scheduling = TraceScheduling::PersistentThreads);
/// 1 where anything lies in (tMin, tMax), 0 elsewhere.
Result<std::vector<std::uint8_t>> traceAnyWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays,
                                               TraceScheduling scheduling = TraceScheduling::PersistentThreads);

/// Times the kernel alone (no transfers): warm-up launches, then the median of `repeats`.
Result<TraceTiming> timeTraceWide(const GpuWideBvh& bvh, const std::vector<Ray>& rays, TraceQuery query,
                                  const TraceBenchOptions& options = {});

}  // namespace penumbra::cuda
