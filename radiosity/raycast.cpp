// Wallace, Elmquist and Haines (1989): ray-traced area-to-differential-area
// form factors. For element pair (i, j), s = raycastSamples jittered sample
// pairs (x_k on i, y_k on j, stratified on both); each y_k stands for a disk
// of area dA = A_j / s seen from x_k, whose exact form factor
//     cos_i cos_j dA / (pi r^2 + dA)
// stays bounded as r -> 0 (the disk approximation), and one visibility ray
// per pair decides whether it counts. Averaging over the x_k averages over i.
// Known limits: the disk approximation overestimates near pairs whose
// samples are far apart relative to r; noise falls as 1/sqrt(s).
// The samples and their contributions are radiosity/raycast_samples.h's,
// shared with the GPU form factors; this file adds the visibility.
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
      sampler_.pairSamples(i, j, scratch, samples);
      if (samples.empty()) continue;
      visible.assign(samples.size(), 1);
      if (options_.visibility) {
        const DVec3& nj = mesh_.elements[j].normal;
        counters.rays += samples.size();
        for (std::size_t k = 0; k < samples.size(); ++k)
          visible[k] = options_.visibility->visible(samples[k].from, ei.normal, samples[k].to, nj) ? 1 : 0;
      }
      row[j] = sumVisibleContributions(samples, visible);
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
