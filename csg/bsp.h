#pragma once
// Polygonal booleans by BSP trees (Thibault and Naylor 1987; the formulation
// of Evan Wallace's csg.js): each solid's boundary polygons build a BSP tree
// whose leaves behind every plane are inside; a boolean clips each solid's
// polygons against the other's tree and keeps the parts the operation needs.
//
// Double precision throughout. A vertex within epsilon of a plane is on it;
// a polygon on a splitting plane goes to the side its normal faces, which is
// what makes coincident faces resolve consistently (two touching boxes lose
// the faces between them; a face shared by a difference's operands is kept
// once). Split points are computed from the edge's endpoints in a canonical
// order, so that the two polygons sharing an edge get bit-identical points.
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/math.h"

namespace penumbra {

using MaterialId = std::uint32_t;

struct BspPolygon {
  std::vector<DVec3> vertices;  // convex, counter-clockwise seen from the front
  DVec3 normal;                 // unit, out of the solid
  double offset;                // dot(normal, p) on the polygon's plane
  MaterialId material;
};

/// The polygon's plane from its vertices (Newell's normal); false when it has no area.
bool setPlaneFromVertices(BspPolygon& polygon);

/// Boundary polygons of two closed solids combined. epsilon: distance below
/// which a point counts as on a plane (scale it with the solids' size).
std::vector<BspPolygon> bspUnion(std::vector<BspPolygon> a, std::vector<BspPolygon> b, double epsilon);
std::vector<BspPolygon> bspIntersection(std::vector<BspPolygon> a, std::vector<BspPolygon> b, double epsilon);
std::vector<BspPolygon> bspDifference(std::vector<BspPolygon> a, std::vector<BspPolygon> b, double epsilon);

}  // namespace penumbra
