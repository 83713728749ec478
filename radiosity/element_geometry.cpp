#include "radiosity/element_geometry.h"

#include <cmath>

namespace penumbra {
namespace {

constexpr double kPiD = 3.14159265358979323846;

std::vector<DVec3> clipToFrontImpl(std::span<const DVec3> polygon, const DVec3& x, const DVec3& n) {
  std::vector<DVec3> out;
  const std::size_t m = polygon.size();
  for (std::size_t k = 0; k < m; ++k) {
    const DVec3& a = polygon[k];
    const DVec3& b = polygon[(k + 1) % m];
    const double da = glm::dot(n, a - x);
    const double db = glm::dot(n, b - x);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
  }
  return out;
}

DVec3 bilinear(const DVec3& c0, const DVec3& c1, const DVec3& c2, const DVec3& c3, double u, double v) {
  return (1 - u) * (1 - v) * c0 + u * (1 - v) * c1 + u * v * c2 + (1 - u) * v * c3;
}

}  // namespace

double pointToPolygonFormFactor(const DVec3& x, const DVec3& n, std::span<const DVec3> polygon,
                                const DVec3& polygonNormal) {
  if (glm::dot(polygonNormal, x - polygon[0]) <= 0.0) return 0.0;
  const std::vector<DVec3> front = clipToFrontImpl(polygon, x, n);
  if (front.size() < 3) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 0; k < front.size(); ++k) {
    const DVec3 r0 = front[k] - x;
    const DVec3 r1 = front[(k + 1) % front.size()] - x;
    const DVec3 c = glm::cross(r0, r1);
    const double len = glm::length(c);
    if (len <= 0.0) continue;  // the edge passes through x's line of sight: no solid angle
    const double angle = std::atan2(len, glm::dot(r0, r1));
    sum += angle * glm::dot(n, c) / len;
  }
  return std::abs(sum) / (2.0 * kPiD);
}

void gaussLegendre01(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(std::size_t(n), 0.0);
  weights.assign(std::size_t(n), 0.0);
  for (int i = 0; i < n; ++i) {
    // Newton on P_n from Chebyshev's estimate of the i-th root.
    double z = std::cos(kPiD * (i + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = 0.0;
      for (int k = 1; k <= n; ++k) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      derivative = n * (z * p0 - p1) / (z * z - 1.0);
      const double step = p0 / derivative;
      z -= step;
      if (std::abs(step) < 1e-15) break;
    }
    nodes[std::size_t(i)] = 0.5 * (1.0 - z);
    weights[std::size_t(i)] = 1.0 / ((1.0 - z * z) * derivative * derivative);  // half of 2/((1-z^2)P'^2)
  }
}

std::vector<DVec3> clipPolygonToFront(std::span<const DVec3> polygon, const DVec3& x, const DVec3& n) {
  return clipToFrontImpl(polygon, x, n);
}

std::vector<QuadraturePoint> polygonQuadrature(std::span<const DVec3> polygon, int order) {
  std::vector<double> nodes, weights;
  gaussLegendre01(order, nodes, weights);
  return polygonQuadrature(polygon, nodes, weights);
}

std::vector<QuadraturePoint> polygonQuadrature(std::span<const DVec3> polygon, std::span<const double> nodes,
                                               std::span<const double> weights) {
  const int order = int(nodes.size());
  std::vector<QuadraturePoint> points;
  double total = 0.0;
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    const DVec3& c0 = polygon[0];
    const DVec3& c1 = polygon[k];
    const DVec3& c2 = polygon[k + 1];
    const double twiceArea = glm::length(glm::cross(c1 - c0, c2 - c0));
    for (int a = 0; a < order; ++a)
      for (int b = 0; b < order; ++b) {
        // (u, v) in the square to the triangle: p = c0 + u (c1 - c0) + u v (c2 - c1), Jacobian u.
        const double u = nodes[std::size_t(a)], v = nodes[std::size_t(b)];
        const double w = weights[std::size_t(a)] * weights[std::size_t(b)] * u * twiceArea;
        points.push_back({c0 + u * (c1 - c0) + u * v * (c2 - c1), w});
        total += w;
      }
  }
  if (total > 0.0)
    for (QuadraturePoint& q : points) q.weight /= total;
  return points;
}

std::vector<QuadraturePoint> elementQuadrature(const RadiosityMesh& mesh, std::size_t element, int order) {
  std::vector<double> nodes, weights;
  gaussLegendre01(order, nodes, weights);
  return elementQuadrature(mesh, element, nodes, weights);
}

std::vector<QuadraturePoint> elementQuadrature(const RadiosityMesh& mesh, std::size_t element,
                                               std::span<const double> nodes, std::span<const double> weights) {
  const int order = int(nodes.size());
  const Element& e = mesh.elements[element];
  const DVec3& c0 = mesh.corner(e, 0);
  const DVec3& c1 = mesh.corner(e, 1);
  const DVec3& c2 = mesh.corner(e, 2);
  const DVec3& c3 = e.vertexCount == 4 ? mesh.corner(e, 3) : c2;
  std::vector<QuadraturePoint> points;
  double total = 0.0;
  for (int a = 0; a < order; ++a)
    for (int b = 0; b < order; ++b) {
      const double u = nodes[std::size_t(a)], v = nodes[std::size_t(b)];
      const DVec3 du = (1 - v) * (c1 - c0) + v * (c2 - c3);
      const DVec3 dv = (1 - u) * (c3 - c0) + u * (c2 - c1);
      const double jacobian = glm::length(glm::cross(du, dv));
      const double w = weights[std::size_t(a)] * weights[std::size_t(b)] * jacobian;
      points.push_back({bilinear(c0, c1, c2, c3, u, v), w});
      total += w;
    }
  for (QuadraturePoint& q : points) q.weight /= total;
  return points;
}

DVec3 sampleElement(const RadiosityMesh& mesh, std::size_t element, double u, double v) {
  const Element& e = mesh.elements[element];
  const DVec3& c0 = mesh.corner(e, 0);
  DVec3 b = mesh.corner(e, 1), c = mesh.corner(e, 2);
  if (e.vertexCount == 4) {
    // Pick one of the two triangles by area, reusing u.
    const double first = 0.5 * glm::length(glm::cross(b - c0, c - c0));
    const double share = first / e.area;
    if (u < share) {
      u = u / share;
    } else {
      u = (u - share) / (1.0 - share);
      b = c;
      c = mesh.corner(e, 3);
    }
  }
  const double s = std::sqrt(u);
  return (1.0 - s) * c0 + s * (1.0 - v) * b + s * v * c;
}

DVec3 samplePolygon(std::span<const DVec3> polygon, double u, double v) {
  double total = 0.0;
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
    total += glm::length(glm::cross(polygon[k] - polygon[0], polygon[k + 1] - polygon[0]));
  double target = u * total;
  std::size_t k = 1;
  for (; k + 2 < polygon.size(); ++k) {
    const double a = glm::length(glm::cross(polygon[k] - polygon[0], polygon[k + 1] - polygon[0]));
    if (target < a) break;
    target -= a;
  }
  const double a = glm::length(glm::cross(polygon[k] - polygon[0], polygon[k + 1] - polygon[0]));
  const double uu = a > 0.0 ? glm::clamp(target / a, 0.0, 1.0) : 0.5;
  const double s = std::sqrt(uu);
  return (1.0 - s) * polygon[0] + s * (1.0 - v) * polygon[k] + s * v * polygon[k + 1];
}

}  // namespace penumbra
