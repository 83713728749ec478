// Analytic form factors: Lambert's contour integral from each Gauss point of
// element i to the polygon of element j, averaged with the Gauss weights,
// over the smaller element of each pair (the other direction by reciprocity).
// Where j's plane cuts i, only the part of i in front of j is integrated.
// With a Visibility, probe rays (one from each Gauss point to j's centroid,
// and a few corner to corner) decide whether a pair is occluded;
// occluded pairs weight each Gauss point's exact value by the fraction of
// jittered rays from it to element j that get through. A pair whose probes all
// pass is treated as unoccluded: thin occluders between probe rays are missed.
#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/rng.h"
#include "radiosity/element_geometry.h"
#include "radiosity/form_factors.h"

namespace penumbra {
namespace {

class AnalyticFormFactors final : public FormFactorMethod {
 public:
  AnalyticFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) : mesh_(mesh), options_(options) {
    polygons_.reserve(mesh.size());
    for (std::size_t e = 0; e < mesh.size(); ++e) polygons_.push_back(mesh.polygon(e));
  }

  const char* name() const override { return "analytic"; }

  void computeRow(std::size_t i, std::span<float> row, FormFactorCounters& counters) const override {
    std::fill(row.begin(), row.end(), 0.0f);
    const double ai = mesh_.elements[i].area;
    for (std::size_t j = 0; j < mesh_.size(); ++j) {
      if (j == i || !facing(i, j)) continue;
      // Integrate over the smaller element of the pair, where the integrand
      // varies least, and get the other direction by reciprocity: F is then
      // reciprocal by construction, and the same whichever row asks first.
      const double aj = mesh_.elements[j].area;
      if (ai < aj || (ai == aj && i < j)) row[j] = float(estimate(i, j, counters));
      else row[j] = float(aj * estimate(j, i, counters) / ai);
    }
  }

 private:
  /// F from element `from` to element `to` by quadrature over `from`.
  double estimate(std::size_t from, std::size_t to, FormFactorCounters& counters) const {
    const Element& ei = mesh_.elements[from];
    const Element& ej = mesh_.elements[to];
    // Where j's plane cuts i, the integrand drops to 0 along the cut: integrate
    // over the part of i in front of j only, where it is smooth.
    std::vector<QuadraturePoint> points;
    double share = 1.0;
    if (cutBy(from, to)) {
      const std::vector<DVec3> front = clipPolygonToFront(polygons_[from], ej.centroid, ej.normal);
      if (front.size() < 3) return 0.0;
      share = polygonArea(front) / ei.area;
      if (share <= 0.0) return 0.0;
      points = polygonQuadrature(front, options_.quadratureOrder);
    } else {
      points = elementQuadrature(mesh_, from, options_.quadratureOrder);
    }
    const bool occluded = options_.visibility && probeOccluded(points, from, to, counters);
    double f = 0.0;
    for (std::size_t q = 0; q < points.size(); ++q) {
      const double exact = pointToPolygonFormFactor(points[q].p, ei.normal, polygons_[to], ej.normal);
      if (exact == 0.0) continue;
      const double visible = occluded ? visibleFraction(points[q].p, from, to, q, counters) : 1.0;
      f += points[q].weight * exact * visible;
    }
    if (occluded) ++counters.pairsWeighted;
    else ++counters.pairsExact;
    return share * f;
  }

  static double polygonArea(const std::vector<DVec3>& p) {
    DVec3 sum(0.0);
    for (std::size_t k = 1; k + 1 < p.size(); ++k) sum += glm::cross(p[k] - p[0], p[k + 1] - p[0]);
    return 0.5 * glm::length(sum);
  }

  /// Some of j is in front of i and some of i is in front of j.
  bool facing(std::size_t i, std::size_t j) const {
    const Element& ei = mesh_.elements[i];
    const Element& ej = mesh_.elements[j];
    bool jInFront = false, iInFront = false;
    for (const DVec3& v : polygons_[j]) jInFront |= glm::dot(ei.normal, v - ei.centroid) > 0.0;
    for (const DVec3& v : polygons_[i]) iInFront |= glm::dot(ej.normal, v - ej.centroid) > 0.0;
    return jInFront && iInFront;
  }

  /// Whether j's plane passes through the inside of i (corners strictly on both sides).
  bool cutBy(std::size_t i, std::size_t j) const {
    const Element& ej = mesh_.elements[j];
    const double scale = std::sqrt(mesh_.elements[i].area);
    bool behind = false, inFront = false;
    for (const DVec3& v : polygons_[i]) {
      const double d = glm::dot(ej.normal, v - ej.centroid);
      behind |= d < -1e-9 * scale;
      inFront |= d > 1e-9 * scale;
    }
    return behind && inFront;
  }

  /// A ray from every Gauss point to j's centroid, and rays between points
  /// pulled from the corners towards the centroids (corners themselves sit
  /// on neighbours' edges).
  bool probeOccluded(const std::vector<QuadraturePoint>& points, std::size_t i, std::size_t j,
                     FormFactorCounters& counters) const {
    const Element& ei = mesh_.elements[i];
    const Element& ej = mesh_.elements[j];
    for (const QuadraturePoint& q : points) {
      ++counters.rays;
      if (!options_.visibility->visible(q.p, ei.normal, ej.centroid, ej.normal)) return true;
    }
    for (std::uint32_t k = 0; k < std::min(ei.vertexCount, ej.vertexCount); ++k) {
      const DVec3 a = 0.8 * polygons_[i][k] + 0.2 * ei.centroid;
      const DVec3 b = 0.8 * polygons_[j][(k + 2) % ej.vertexCount] + 0.2 * ej.centroid;
      ++counters.rays;
      if (!options_.visibility->visible(a, ei.normal, b, ej.normal)) return true;
    }
    return false;
  }

  /// The fraction of jittered rays from x that reach the part of j in front
  /// of x: the part the contour integral covered, so a part hidden behind
  /// x's own plane is not counted twice.
  double visibleFraction(const DVec3& x, std::size_t i, std::size_t j, std::size_t q,
                         FormFactorCounters& counters) const {
    const DVec3& ni = mesh_.elements[i].normal;
    const std::vector<DVec3> target = clipPolygonToFront(polygons_[j], x, ni);
    if (target.size() < 3) return 0.0;
    const int side = std::max(1, int(std::sqrt(double(options_.raycastSamples))));
    Pcg32 rng(mix64(options_.seed ^ mix64(i * 0x9E3779B97F4A7C15ULL + j)), q);
    int visible = 0;
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b) {
        const double u = (a + rng.nextFloat()) / side, v = (b + rng.nextFloat()) / side;
        if (options_.visibility->visible(x, ni, samplePolygon(target, u, v), mesh_.elements[j].normal)) ++visible;
      }
    counters.rays += std::uint64_t(side * side);
    return double(visible) / (side * side);
  }

  const RadiosityMesh& mesh_;
  FormFactorOptions options_;
  std::vector<std::vector<DVec3>> polygons_;
};

}  // namespace

std::unique_ptr<FormFactorMethod> makeAnalyticFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) {
  return std::make_unique<AnalyticFormFactors>(mesh, options);
}

}  // namespace penumbra
