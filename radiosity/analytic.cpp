// Analytic form factors. An unoccluded pair gets its exact area-to-area
// factor by one of two routes, chosen so that each stays within 1e-6:
//   - near pairs (the smaller element, integrated over, lies closer to the
//     other than kFarDistance times its radius): the double contour integral
//     (polygon_form_factor.h), exact also for shared edges and vertices;
//   - far pairs: Lambert's point-to-polygon integral (element_geometry.h)
//     averaged by Gauss points over the smaller element, with as many points
//     as the integrand's analyticity needs (farOrder). Far apart, the contour
//     integral's terms cancel to many digits, and the point average is cheaper.
// Either way A_i F_ij comes out once per pair, so F is reciprocal, and the
// same whichever row asks first. Where j's plane cuts i, only the part of i in
// front of j is integrated.
// With a Visibility, probe rays (one from each of quadratureOrder^2 Gauss
// points to j's centroid, and a few corner to corner) decide whether a pair is
// occluded; an occluded pair's exact value is scaled by its visible share: the
// Gauss average of the point factors weighted by the fraction of jittered rays
// from each point that reach j, over the same average unweighted. A pair whose
// probes all pass is treated as unoccluded: thin occluders between probe rays
// are missed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/rng.h"
#include "radiosity/element_geometry.h"
#include "radiosity/form_factors.h"
#include "radiosity/polygon_form_factor.h"

namespace penumbra {
namespace {

// A pair is far when the integrated element's bounding sphere lies at least
// this many of its radii from the other element.
constexpr double kFarDistance = 2.0;
// The far rule's order bounds rho^(-2 order), the Gauss error's decay for an
// integrand analytic within the Bernstein ellipse of parameter rho, by this.
constexpr double kFarErrorBound = 1e-8;
constexpr int kMaxFarOrder = 12;

/// Gauss points per direction for an element of radius r whose nearest point
/// of the other element is at least d > 0 from its bounding sphere: along any
/// chord (at most 2r long) the point factor is analytic within distance d, so
/// within the Bernstein ellipse rho = d/r + sqrt(1 + (d/r)^2).
int farOrder(double d, double r) {
  const double t = d / r;
  const double rho = t + std::sqrt(1.0 + t * t);
  return std::clamp(int(std::ceil(std::log(1.0 / kFarErrorBound) / (2.0 * std::log(rho)))), 2, kMaxFarOrder);
}

/// The distance from x to a planar convex polygon with unit normal n.
double distanceToPolygon(const DVec3& x, std::span<const DVec3> polygon, const DVec3& n) {
  const double height = glm::dot(n, x - polygon[0]);
  const DVec3 projected = x - height * n;
  bool inside = true;
  double edge = std::numeric_limits<double>::infinity();
  double orientation = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const DVec3& a = polygon[k];
    const DVec3& b = polygon[(k + 1) % polygon.size()];
    const double side = glm::dot(n, glm::cross(b - a, projected - a));
    if (orientation == 0.0) orientation = side;
    if (side * orientation < 0.0) inside = false;
    const DVec3 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(x - a, ab) / len2, 0.0, 1.0) : 0.0;
    edge = std::min(edge, glm::length(x - (a + t * ab)));
  }
  return inside ? std::abs(height) : edge;
}

class AnalyticFormFactors final : public FormFactorMethod {
 public:
  AnalyticFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) : mesh_(mesh), options_(options) {
    polygons_.reserve(mesh.size());
    radius_.reserve(mesh.size());
    for (std::size_t e = 0; e < mesh.size(); ++e) {
      polygons_.push_back(mesh.polygon(e));
      double r = 0.0;
      for (const DVec3& v : polygons_.back()) r = std::max(r, glm::length(v - mesh.elements[e].centroid));
      radius_.push_back(r);
    }
    rules_.resize(std::size_t(std::max(kMaxFarOrder, options.quadratureOrder)) + 1);
    for (std::size_t order = 1; order < rules_.size(); ++order)
      gaussLegendre01(int(order), rules_[order].nodes, rules_[order].weights);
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
  /// F from element `from` to element `to`: exact, times the visible share when occluded.
  double estimate(std::size_t from, std::size_t to, FormFactorCounters& counters) const {
    const double exact = unoccluded(from, to);
    if (exact == 0.0) return 0.0;
    if (!options_.visibility) {
      ++counters.pairsExact;
      return exact;
    }
    const std::vector<QuadraturePoint> points = frontQuadrature(from, to, std::max(1, options_.quadratureOrder));
    if (points.empty()) return 0.0;
    if (!probeOccluded(points, from, to, counters)) {
      ++counters.pairsExact;
      return exact;
    }
    ++counters.pairsWeighted;
    const Element& ei = mesh_.elements[from];
    const Element& ej = mesh_.elements[to];
    double seen = 0.0, all = 0.0;
    for (std::size_t q = 0; q < points.size(); ++q) {
      const double f = points[q].weight * pointToPolygonFormFactor(points[q].p, ei.normal, polygons_[to], ej.normal);
      if (f == 0.0) continue;
      all += f;
      seen += f * visibleFraction(points[q].p, from, to, q, counters);
    }
    return all > 0.0 ? exact * seen / all : 0.0;
  }

  /// F from `from` to `to` with nothing between them.
  double unoccluded(std::size_t from, std::size_t to) const {
    const Element& ei = mesh_.elements[from];
    const Element& ej = mesh_.elements[to];
    const double gap = distanceToPolygon(ei.centroid, polygons_[to], ej.normal) - radius_[from];
    if (gap < kFarDistance * radius_[from])
      return polygonFormFactorArea(polygons_[from], ei.normal, polygons_[to], ej.normal) / ei.area;
    const std::vector<QuadraturePoint> points = frontQuadrature(from, to, farOrder(gap, radius_[from]));
    double f = 0.0;
    for (const QuadraturePoint& q : points) f += q.weight * pointToPolygonFormFactor(q.p, ei.normal, polygons_[to], ej.normal);
    return share(from, to) * f;
  }

  /// Gauss points over the part of `from` in front of `to`'s plane, where
  /// the point factor is smooth (it drops to 0 along a cut), weighted to sum to 1 over that part.
  std::vector<QuadraturePoint> frontQuadrature(std::size_t from, std::size_t to, int order) const {
    const Rule& rule = rules_[std::size_t(order)];
    if (!cutBy(from, to)) return elementQuadrature(mesh_, from, rule.nodes, rule.weights);
    const Element& ej = mesh_.elements[to];
    const std::vector<DVec3> front = clipPolygonToFront(polygons_[from], ej.centroid, ej.normal);
    if (front.size() < 3 || polygonArea(front) <= 0.0) return {};
    return polygonQuadrature(front, rule.nodes, rule.weights);
  }

  /// The share of `from`'s area in front of `to`'s plane.
  double share(std::size_t from, std::size_t to) const {
    if (!cutBy(from, to)) return 1.0;
    const Element& ej = mesh_.elements[to];
    const std::vector<DVec3> front = clipPolygonToFront(polygons_[from], ej.centroid, ej.normal);
    return front.size() < 3 ? 0.0 : polygonArea(front) / mesh_.elements[from].area;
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
  std::vector<double> radius_;  // of each element's bounding sphere about its centroid
  struct Rule {
    std::vector<double> nodes, weights;
  };
  std::vector<Rule> rules_;  // Gauss-Legendre on [0, 1] by order
};

}  // namespace

std::unique_ptr<FormFactorMethod> makeAnalyticFormFactors(const RadiosityMesh& mesh, const FormFactorOptions& options) {
  return std::make_unique<AnalyticFormFactors>(mesh, options);
}

}  // namespace penumbra
