#pragma once
// The raycast method's form factors with the visibility rays traced by the
// GPU traversal (cuda/traverse.h) on the scene's triangles flattened into a
// GpuBvh: the same sample pairs, seeds, unoccluded values and estimator as the CPU method
// (radiosity/raycast_samples.h) and the same rays (radiosity/visibility_ray.h),
// so the matrices differ only where Embree and the GPU traversal disagree on
// a ray (ties at edges). Rows are split over the GPUs as the Jacobi solve
// splits them ("computed where their rows live"); on each, batches of rows
// are sampled on the CPU (TBB), traced on the device and summed on the CPU.
#include <cstdint>
#include <vector>

#include "engine/scene.h"
#include "engine/status.h"
#include "radiosity/form_factors.h"
#include "radiosity/gpu_options.h"
#include "radiosity/mesher.h"

namespace penumbra {

struct GpuFormFactorFigures {
  std::vector<int> devices;     // empty when traced on the host
  std::size_t triangles = 0;
  double bvhBuildSeconds = 0.0;
  double traceSeconds = 0.0;    // kernel time, summed over the GPUs (or host traversal wall time)
  double sampleSeconds = 0.0;   // generating the sample pairs and summing, wall clock
  std::uint64_t rays = 0;
  std::uint64_t batches = 0;
};

/// F by the raycast method (options.raycastSamples, options.seed; options.visibility
/// is not used). An Error without a device (unless gpu.traceOnHost), and for
/// scenes with analytic shapes or CSG, which the GPU BVH does not hold.
Result<FormFactorMatrix> computeRaycastFormFactorsOnGpu(const Scene& scene, const RadiosityMesh& mesh,
                                                        const FormFactorOptions& options, const GpuOptions& gpu,
                                                        FormFactorCounters& counters,
                                                        GpuFormFactorFigures* figures = nullptr);

}  // namespace penumbra
