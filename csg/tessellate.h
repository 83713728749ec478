#pragma once
// The CSG leaves as closed polygon meshes, for the polygonal booleans
// (bsp.h): vertices on the true surface, flat faces at most `tolerance` away
// from it (the sagitta of each facet's chord), wound counter-clockwise seen
// from outside. Curved surfaces are inscribed, so areas and volumes converge
// from below as the tolerance shrinks.
#include <vector>

#include "csg/bsp.h"
#include "engine/bounds.h"
#include "engine/mesh.h"
#include "engine/shape.h"
#include "engine/torus.h"
#include "engine/transform.h"

namespace penumbra {

/// Segments around a circle of `radius` whose chords stay within tolerance of it.
int circleSegments(double radius, double tolerance);

/// In the shape's own space. A half-space has no closed boundary; it becomes
/// one square on its plane, large enough to cross `extent` (the rest of the
/// tree), which is all a BSP tree needs of it: behind the plane is inside.
std::vector<BspPolygon> tessellate(const Shape& shape, double tolerance, MaterialId material, const Bounds3& extent);
std::vector<BspPolygon> tessellate(const Torus& torus, double tolerance, MaterialId material);
/// A mesh leaf is its own tessellation: one polygon per triangle (zero-area ones dropped).
std::vector<BspPolygon> tessellate(const TriangleMesh& mesh, MaterialId material);

/// Moves polygons to world space, keeping the winding outward under a mirroring transform.
void transformPolygons(std::vector<BspPolygon>& polygons, const Transform& worldFromObject);

}  // namespace penumbra
