// Wallace, Elmquist and Haines (1989): ray-traced area-to-differential-area
// form factors. For element pair (i, j), s = raycastSamples jittered sample
// pairs (x_k on i, y_k on j, stratified on both); each y_k stands for a disk
// of area dA = A_j / s seen from x_k, whose exact form factor
//     cos_i cos_j dA / (pi r^2 + dA)
// stays bounded as r -> 0 (the disk approximation), and one visibility ray
// per pair decides whether it counts. Averaging over the x_k averages over i.
// Known limits: the disk approximation overestimates near pairs whose
// samples are far apart relative to r; noise falls as 1/sqrt(s).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "engine/rng.h"
#include "radiosity/element_geometry.h"
#include "radiosity/form_factors.h"

namespace penumbra {
namespace {

constexpr double kPiD = 3.14159265358979323846;

class RaycastFormFactors final : public FormFactorMethod {
 public:
  RaycastFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) : mesh_(mesh), options_(options) {}

  const char* name() const override { return "raycast"; }

  void computeRow(std::size_t i, std::span<float> row, FormFactorCounters& counters) const override {
    std::fill(row.begin(), row.end(), 0.0f);
    const Element& ei = mesh_.elements[i];
    const int s = options_.raycastSamples;
    const int side = std::max(1, int(std::ceil(std::sqrt(double(s)))));
    std::vector<DVec3> from(static_cast<std::size_t>(s)), to(static_cast<std::size_t>(s));
    std::vector<int> order(std::size_t(side) * side);
    for (std::size_t j = 0; j < mesh_.size(); ++j) {
      if (j == i) continue;
      const Element& ej = mesh_.elements[j];
      if (!straddles(j, ei)) continue;
      Pcg32 rng(mix64(options_.seed ^ mix64(i * 0x9E3779B97F4A7C15ULL + j)), 0x52AD);
      stratified(i, rng, side, order, from);
      stratified(j, rng, side, order, to);
      const double dA = ej.area / s;
      double f = 0.0;
      for (int k = 0; k < s; ++k) {
        const DVec3 d = to[std::size_t(k)] - from[std::size_t(k)];
        const double r2 = glm::dot(d, d);
        if (r2 <= 0.0) continue;
        const double r = std::sqrt(r2);
        const double cosI = glm::dot(ei.normal, d) / r;
        const double cosJ = -glm::dot(ej.normal, d) / r;
        if (cosI <= 0.0 || cosJ <= 0.0) continue;
        if (options_.visibility) {
          ++counters.rays;
          if (!options_.visibility->visible(from[std::size_t(k)], ei.normal, to[std::size_t(k)], ej.normal)) continue;
        }
        f += cosI * cosJ * dA / (kPiD * r2 + dA);
      }
      row[j] = float(f);
    }
  }

 private:
  /// Whether some corner of j lies in front of i's plane.
  bool straddles(std::size_t j, const Element& ei) const {
    const Element& ej = mesh_.elements[j];
    for (std::uint32_t k = 0; k < ej.vertexCount; ++k)
      if (glm::dot(mesh_.corner(ej, k) - ei.centroid, ei.normal) > 0.0) return true;
    return false;
  }

  /// s points, one per stratum of a side x side grid over the unit square
  /// (strata in a shuffled order, so pairs do not line up), mapped onto the element.
  void stratified(std::size_t element, Pcg32& rng, int side, std::vector<int>& order, std::vector<DVec3>& out) const {
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.nextU32() % k]);
    for (std::size_t k = 0; k < out.size(); ++k) {
      const int cell = order[k];
      const double u = (cell % side + rng.nextFloat()) / side;
      const double v = (cell / side + rng.nextFloat()) / side;
      out[k] = sampleElement(mesh_, element, u, v);
    }
  }

  const RadiosityMesh& mesh_;
  FormFactorOptions options_;
};

}  // namespace

std::unique_ptr<FormFactorMethod> makeRaycastFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) {
  return std::make_unique<RaycastFormFactors>(mesh, options);
}

}  // namespace penumbra
