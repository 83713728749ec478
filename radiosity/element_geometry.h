#pragma once
// Geometry the form-factor methods share: the exact point-to-polygon form
// factor, quadrature rules over elements, and uniform area sampling.
#include <cstddef>
#include <span>
#include <vector>

#include "engine/math.h"
#include "radiosity/mesher.h"

namespace penumbra {

/// F from a differential area at x with unit normal n to a planar convex
/// polygon (counter-clockwise seen from its front, whose unit normal is
/// polygonNormal): Lambert's contour integral
///     F = 1/(2 pi) sum_edges beta_e (n . gamma_e),
/// with beta_e the angle the edge subtends at x and gamma_e the unit normal of
/// the plane through x and the edge. The polygon is first clipped to the
/// half-space in front of x; 0 when x is behind the polygon's plane.
double pointToPolygonFormFactor(const DVec3& x, const DVec3& n, std::span<const DVec3> polygon,
                                const DVec3& polygonNormal);

struct QuadraturePoint {
  DVec3 p;
  double weight;  // the weights of an element sum to 1: they average, not integrate
};

/// Gauss-Legendre points of `order` per direction over the element, through
/// its bilinear map (a triangle is the quad with its last corner doubled).
std::vector<QuadraturePoint> elementQuadrature(const RadiosityMesh& mesh, std::size_t element, int order);
/// The same with a rule on [0, 1] from gaussLegendre01, for callers that keep one.
std::vector<QuadraturePoint> elementQuadrature(const RadiosityMesh& mesh, std::size_t element,
                                               std::span<const double> nodes, std::span<const double> weights);

/// Gauss points over a planar convex polygon: its fan triangles, each through
/// the collapsed-quad map; the weights sum to 1 over the polygon.
std::vector<QuadraturePoint> polygonQuadrature(std::span<const DVec3> polygon, int order);
std::vector<QuadraturePoint> polygonQuadrature(std::span<const DVec3> polygon, std::span<const double> nodes,
                                               std::span<const double> weights);

/// The part of a convex polygon in the half-space dot(n, y - x) >= 0 (Sutherland-Hodgman).
std::vector<DVec3> clipPolygonToFront(std::span<const DVec3> polygon, const DVec3& x, const DVec3& n);

/// The nodes and weights of Gauss-Legendre on [0, 1], order n.
void gaussLegendre01(int n, std::vector<double>& nodes, std::vector<double>& weights);

/// A point uniformly distributed over the element's area for (u, v) uniform in [0, 1)^2.
DVec3 sampleElement(const RadiosityMesh& mesh, std::size_t element, double u, double v);

/// A point uniformly distributed over a planar convex polygon (by fan triangle areas).
DVec3 samplePolygon(std::span<const DVec3> polygon, double u, double v);

}  // namespace penumbra
