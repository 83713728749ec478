#include "engine/polygon_triangulate.h"

#include <algorithm>
#include <cmath>

namespace penumbra {
namespace {

// Float input carries about 6e-8 relative error, so areas below this fraction
// of the diameter squared are indistinguishable from zero.
constexpr double kDegenerateAreaRatio = 1e-6;

using DVec2 = glm::dvec2;

double cross2(const DVec2& a, const DVec2& b) { return a.x * b.y - a.y * b.x; }

// Twice the signed area of triangle (a, b, c): positive when counter-clockwise.
double orient(const DVec2& a, const DVec2& b, const DVec2& c) { return cross2(b - a, c - a); }

// Coordinates in the plane normal to `normal`, oriented so that a polygon
// running counter-clockwise about it (as every polygon does about Newell's
// normal) has positive area in 2D.
std::vector<DVec2> projectOntoPlane(const std::vector<Vec3>& vertices, const DVec3& normal) {
  const DVec3 n = glm::normalize(normal);
  const DVec3 helper = std::fabs(n.x) < 0.9 ? DVec3(1, 0, 0) : DVec3(0, 1, 0);
  const DVec3 u = glm::normalize(glm::cross(helper, n));
  const DVec3 v = glm::cross(n, u);  // u x v = n, so CCW about n stays CCW in (u, v)
  std::vector<DVec2> out;
  out.reserve(vertices.size());
  for (const Vec3& p : vertices) out.emplace_back(glm::dot(DVec3(p), u), glm::dot(DVec3(p), v));
  return out;
}

// Inside or on the boundary of counter-clockwise triangle (a, b, c).
bool inTriangle(const DVec2& p, const DVec2& a, const DVec2& b, const DVec2& c, double eps) {
  return orient(a, b, p) >= -eps && orient(b, c, p) >= -eps && orient(c, a, p) >= -eps;
}

// Segments [a, b] and [c, d] share a point (touching counts).
bool segmentsMeet(const DVec2& a, const DVec2& b, const DVec2& c, const DVec2& d, double eps) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps)))
    return true;
  auto onSegment = [eps](const DVec2& p, const DVec2& q, const DVec2& r, double o) {
    return std::fabs(o) <= eps && r.x >= std::min(p.x, q.x) - 1e-12 && r.x <= std::max(p.x, q.x) + 1e-12 &&
           r.y >= std::min(p.y, q.y) - 1e-12 && r.y <= std::max(p.y, q.y) + 1e-12;
  };
  return onSegment(c, d, a, d1) || onSegment(c, d, b, d2) || onSegment(a, b, c, d3) || onSegment(a, b, d, d4);
}

double diameter2D(const std::vector<DVec2>& p) {
  DVec2 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const DVec2& q : p) {
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  return glm::length(hi - lo);
}

}  // namespace

DVec3 newellNormal(const std::vector<Vec3>& vertices) {
  DVec3 n(0.0);
  const std::size_t count = vertices.size();
  for (std::size_t i = 0; i < count; ++i) {
    const DVec3 a(vertices[i]), b(vertices[(i + 1) % count]);
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

double polygonArea(const std::vector<Vec3>& vertices) { return 0.5 * glm::length(newellNormal(vertices)); }

double polygonDiameter(const std::vector<Vec3>& vertices) {
  DVec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const Vec3& p : vertices) {
    lo = glm::min(lo, DVec3(p));
    hi = glm::max(hi, DVec3(p));
  }
  return vertices.empty() ? 0.0 : glm::length(hi - lo);
}

bool isDegeneratePolygon(const std::vector<Vec3>& vertices) {
  if (vertices.size() < 3) return true;
  const double d = polygonDiameter(vertices);
  return d == 0.0 || polygonArea(vertices) <= kDegenerateAreaRatio * d * d;
}

bool isDegenerateTriangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const DVec3 e0 = DVec3(b) - DVec3(a), e1 = DVec3(c) - DVec3(a), e2 = DVec3(c) - DVec3(b);
  const double longest2 = std::max({glm::dot(e0, e0), glm::dot(e1, e1), glm::dot(e2, e2)});
  return longest2 == 0.0 || 0.5 * glm::length(glm::cross(e0, e1)) <= kDegenerateAreaRatio * longest2;
}

double nonPlanarity(const std::vector<Vec3>& vertices) {
  if (isDegeneratePolygon(vertices)) return 0.0;
  const DVec3 n = glm::normalize(newellNormal(vertices));
  DVec3 centroid(0.0);
  for (const Vec3& p : vertices) centroid += DVec3(p);
  centroid /= double(vertices.size());
  double worst = 0.0;
  for (const Vec3& p : vertices) worst = std::max(worst, std::fabs(glm::dot(DVec3(p) - centroid, n)));
  return worst;
}

double distanceFromFirstCornerPlane(const std::vector<Vec3>& vertices) {
  if (vertices.size() < 4) return 0.0;
  const DVec3 v0(vertices[0]);
  const DVec3 n = glm::cross(DVec3(vertices[1]) - v0, DVec3(vertices[2]) - v0);
  if (glm::length(n) == 0.0) return 0.0;
  const DVec3 unit = glm::normalize(n);
  double worst = 0.0;
  for (std::size_t i = 3; i < vertices.size(); ++i)
    worst = std::max(worst, std::fabs(glm::dot(DVec3(vertices[i]) - v0, unit)));
  return worst;
}

DVec3 spanningNormal(const std::vector<Vec3>& vertices) {
  if (vertices.size() < 3) return DVec3(0.0);
  const DVec3 a(vertices[0]);
  DVec3 b = a;
  for (const Vec3& v : vertices)
    if (glm::dot(DVec3(v) - a, DVec3(v) - a) > glm::dot(b - a, b - a)) b = DVec3(v);
  DVec3 widest(0.0);
  for (const Vec3& v : vertices) {
    const DVec3 c = glm::cross(b - a, DVec3(v) - a);
    if (glm::dot(c, c) > glm::dot(widest, widest)) widest = c;
  }
  return widest;
}

bool isCollinearPolygon(const std::vector<Vec3>& vertices) {
  if (vertices.size() < 3) return true;
  const double d = polygonDiameter(vertices);
  // Half the cross product is the spanning triangle's area: the same measure as isDegeneratePolygon's.
  return d == 0.0 || 0.5 * glm::length(spanningNormal(vertices)) <= kDegenerateAreaRatio * d * d;
}

std::optional<std::array<std::size_t, 2>> crossingEdges(const std::vector<Vec3>& vertices) {
  const std::size_t n = vertices.size();
  if (n < 4) return std::nullopt;
  // Zero net area with wide vertices is a polygon whose halves wind opposite
  // ways; only a polygon that is also collinear has no plane to look along.
  const bool cancelled = isDegeneratePolygon(vertices);
  if (cancelled && isCollinearPolygon(vertices)) return std::nullopt;
  const DVec3 normal = cancelled ? spanningNormal(vertices) : newellNormal(vertices);
  const std::vector<DVec2> p = projectOntoPlane(vertices, normal);
  const double d = diameter2D(p);
  const double eps = 1e-12 * d * d;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (segmentsMeet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n], eps)) return std::array<std::size_t, 2>{i, j};
    }
  }
  return std::nullopt;
}

bool isSimplePolygon(const std::vector<Vec3>& vertices) {
  return !isDegeneratePolygon(vertices) && !crossingEdges(vertices);
}

std::vector<TriangleIndices> triangulatePolygon(const std::vector<Vec3>& vertices) {
  std::vector<TriangleIndices> triangles;
  if (isDegeneratePolygon(vertices)) return triangles;
  const std::vector<DVec2> p = projectOntoPlane(vertices, newellNormal(vertices));
  const double d = diameter2D(p);
  // Corners whose turn is below this are treated as straight: clipping them
  // would make a zero-area sliver.
  const double straight = 1e-9 * d * d;

  std::vector<std::uint32_t> ring(vertices.size());
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = std::uint32_t(i);
  triangles.reserve(vertices.size() - 2);

  auto isEar = [&](std::size_t k) {
    const std::size_t m = ring.size();
    const std::uint32_t a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
    if (orient(p[a], p[b], p[c]) <= straight) return false;
    for (std::uint32_t q : ring) {
      if (q == a || q == b || q == c) continue;
      // A vertex coinciding with a corner of the ear (a bridge) does not block it.
      if (p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
      if (inTriangle(p[q], p[a], p[b], p[c], straight)) return false;
    }
    return true;
  };

  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t chosen = m;
    for (std::size_t k = 0; k < m && chosen == m; ++k)
      if (isEar(k)) chosen = k;
    if (chosen == m) {
      // No proper ear: a straight corner can go without losing area;
      // otherwise rounding broke simplicity and the most convex corner is the
      // least bad choice.
      double best = -std::numeric_limits<double>::infinity();
      bool straightFound = false;
      for (std::size_t k = 0; k < m; ++k) {
        const double turn = orient(p[ring[(k + m - 1) % m]], p[ring[k]], p[ring[(k + 1) % m]]);
        if (std::fabs(turn) <= straight) {
          chosen = k;
          straightFound = true;
          break;
        }
        if (turn > best) {
          best = turn;
          chosen = k;
        }
      }
      if (straightFound) {
        ring.erase(ring.begin() + std::ptrdiff_t(chosen));
        continue;
      }
    }
    triangles.push_back({ring[(chosen + m - 1) % m], ring[chosen], ring[(chosen + 1) % m]});
    ring.erase(ring.begin() + std::ptrdiff_t(chosen));
  }
  if (orient(p[ring[0]], p[ring[1]], p[ring[2]]) > straight) triangles.push_back({ring[0], ring[1], ring[2]});
  return triangles;
}

std::size_t convexCornerStart(const std::vector<Vec3>& vertices) {
  const std::size_t n = vertices.size();
  if (n < 3 || isDegeneratePolygon(vertices)) return 0;
  const DVec3 normal = glm::normalize(newellNormal(vertices));
  // The sine of the angle at v0 between v0->v1 and v0->v2, signed by the
  // polygon's orientation: positive when the corner at v1 is convex, and the
  // larger the better conditioned the front normal.
  auto sineAt = [&](std::size_t start) {
    const DVec3 a(vertices[start]), b(vertices[(start + 1) % n]), c(vertices[(start + 2) % n]);
    const DVec3 e0 = b - a, e1 = c - a;
    const double l0 = glm::length(e0), l1 = glm::length(e1);
    if (l0 == 0.0 || l1 == 0.0) return -1.0;
    return glm::dot(glm::cross(e0, e1), normal) / (l0 * l1);
  };
  // Keep the author's order whenever it already works, so that vertex numbers
  // in messages match the file.
  constexpr double kWellConditioned = 1e-3;
  if (sineAt(0) > kWellConditioned) return 0;
  std::size_t best = 0;
  double bestSine = -std::numeric_limits<double>::infinity();
  for (std::size_t start = 0; start < n; ++start) {
    const double sine = sineAt(start);
    if (sine > bestSine) {
      bestSine = sine;
      best = start;
    }
  }
  return best;
}

}  // namespace penumbra
