// Ray-traced form factors: the unoccluded factor by the exact kernel, its
// visible share by Wallace, Elmquist and Haines' (1989) sample pairs.
//
// For element pair (i, j), the factor without occluders is the exact
// point-to-polygon contour integral (radiosity/element_geometry.h) from the
// points of i's receiver rule, averaged with their weights
// (RaycastSampler::receiverRule: Gauss points over i for far j, cells refined
// towards the outlines of near ones). s = raycastSamples jittered sample
// pairs (x_k on i, y_k on j, stratified on both) carry one visibility ray
// each; the visible share is the sum of Wallace's disk terms
//     c_k = cos_i cos_j dA / (pi r^2 + dA),   dA = A_j / s,
// of the pairs whose ray gets through, over the sum of all of them, and
// F_ij = unoccluded * share.
//
// Why not Wallace's sum of c_k alone, as before: the disk term samples the
// kernel, and where a pair's samples lie closer together than their disks
// are wide (adjacent elements, near ones) it is biased (high for faces
// sharing an edge, far low for nearly touching ones: radiosity/NOTES.md),
// and its noise made rows of a closed box sum past 1, which near rho = 1
// has no steady state. Every j of a row is integrated at the same points of
// i (one rule for the near j, one for the far), and the kernels from a point
// to polygons that tile its hemisphere sum to 1, so rows of a closed convex
// enclosure sum to 1 within the quadrature's error. Wallace's terms are kept
// for what they do well: weighting each ray by how much its segment
// carries, so a partly hidden pair's share is a kernel-weighted fraction.
// Known limits: that share is estimated from s rays (noise as 1/sqrt(s) in
// partly occluded pairs), weighted by disk terms that are themselves off
// for near pairs; where j's plane cuts i the points behind j count 0, which
// integrates the kink coarsely.
// The samples and their estimator are radiosity/raycast_samples.h's, shared
// with the GPU form factors; this file adds the visibility.
#include <algorithm>
#include <vector>

#include "radiosity/form_factors.h"
#include "radiosity/raycast_samples.h"

namespace penumbra {
namespace {

class RaycastFormFactors final : public FormFactorMethod {
 public:
  RaycastFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options)
      : mesh_(mesh), options_(options), sampler_(mesh, options.raycastSamples, options.seed) {}

  const char* name() const override { return "raycast"; }

  void computeRow(std::size_t i, std::span<float> row, FormFactorCounters& counters) const override {
    std::fill(row.begin(), row.end(), 0.0f);
    const Element& ei = mesh_.elements[i];
    RaycastSampler::Scratch scratch;
    std::vector<RaycastSample> samples;
    std::vector<std::uint8_t> visible;
    for (std::size_t j = 0; j < mesh_.size(); ++j) {
      const double unoccluded = sampler_.pairSamples(i, j, scratch, samples);
      if (unoccluded == 0.0) continue;
      visible.assign(samples.size(), 1);
      if (options_.visibility) {
        const DVec3& nj = mesh_.elements[j].normal;
        counters.rays += samples.size();
        for (std::size_t k = 0; k < samples.size(); ++k)
          visible[k] = options_.visibility->visible(samples[k].from, ei.normal, samples[k].to, nj) ? 1 : 0;
      }
      row[j] = raycastFormFactor(unoccluded, samples, visible);
    }
  }

 private:
  const RadiosityMesh& mesh_;
  FormFactorOptions options_;
  RaycastSampler sampler_;
};

}  // namespace

std::unique_ptr<FormFactorMethod> makeRaycastFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) {
  return std::make_unique<RaycastFormFactors>(mesh, options);
}

}  // namespace penumbra
