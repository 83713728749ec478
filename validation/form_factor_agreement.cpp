#include "validation/form_factor_agreement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "cuda/bvh_build.h"
#include "radiosity/raycast_samples.h"
#include "radiosity/visibility_ray.h"
#include "validation/exact_reference.h"

namespace penumbra {
namespace {

/// F_ij's range over the answers exact arithmetic allows each of its rays.
struct Bounds {
  double low, high;
};

Bounds exactBounds(const std::vector<Vec3>& triangles, const RadiosityMesh& mesh, const RaycastSampler& sampler,
                   double margin, std::size_t i, std::size_t j) {
  RaycastSampler::Scratch scratch;
  std::vector<RaycastSample> samples;
  const double unoccluded = sampler.pairSamples(i, j, scratch, samples);
  std::vector<std::uint8_t> low(samples.size()), high(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::optional<Ray> ray =
        visibilityRay(samples[k].from, mesh.elements[i].normal, samples[k].to, mesh.elements[j].normal, margin);
    if (!ray) {
      low[k] = high[k] = 1;
      continue;
    }
    const cuda::ExactAnswers answers(triangles, *ray);
    const bool mayBeOccluded = answers.allowsOcclusion(true), mayBeVisible = answers.allowsOcclusion(false);
    low[k] = mayBeVisible && !mayBeOccluded ? 1 : 0;
    high[k] = mayBeVisible ? 1 : 0;
  }
  return {raycastFormFactor(unoccluded, samples, low), raycastFormFactor(unoccluded, samples, high)};
}

bool within(double value, const Bounds& b, double tolerance) {
  return value >= b.low - tolerance && value <= b.high + tolerance;
}

}  // namespace

FormFactorAgreement compareRaycastFormFactors(const Scene& scene, const RadiosityMesh& mesh,
                                              const FormFactorOptions& options, const FormFactorMatrix& a,
                                              const FormFactorMatrix& b, double tolerance) {
  FormFactorAgreement agreement;
  const std::size_t n = std::min(a.size(), b.size());
  agreement.entries = n * n;
  const std::vector<Vec3> triangles = cuda::flattenScene(scene).vertices;
  const RaycastSampler sampler(mesh, options.raycastSamples, options.seed);
  const double margin = visibilityMargin(scene);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double difference = std::fabs(double(a(i, j)) - double(b(i, j)));
      agreement.largestDifference = std::max(agreement.largestDifference, difference);
      if (difference <= tolerance) continue;
      ++agreement.differing;
      const Bounds exact = exactBounds(triangles, mesh, sampler, margin, i, j);
      if (!within(a(i, j), exact, tolerance)) ++agreement.referenceOutside;
      if (within(b(i, j), exact, tolerance)) {
        ++agreement.explained;
      } else {
        ++agreement.unexplained;
        agreement.largestUnexplained = std::max(agreement.largestUnexplained, difference);
      }
    }
  return agreement;
}

}  // namespace penumbra
