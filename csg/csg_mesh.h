#pragma once
// A CSG tree as polygons, for radiosity and display: leaves tessellated to a
// chosen tolerance (tessellate.h), combined by BSP booleans (bsp.h), then
// welded into one closed triangle mesh. The booleans leave T-junctions where
// one solid's faces were split and its neighbour's not; welding inserts the
// vertices lying on an edge into it, so that every edge of the output is
// shared by exactly two triangles.
#include <vector>

#include "csg/bsp.h"
#include "engine/csg_tree.h"
#include "engine/mesh.h"
#include "engine/status.h"

namespace penumbra {

/// The tree's boundary as convex polygons in world space, outward facing,
/// each with its leaf's material. tolerance: the largest distance of a facet
/// from the curved surface it stands for, in scene units.
Result<std::vector<BspPolygon>> csgPolygons(const CsgTree& tree, double tolerance);

/// Polygons welded by position (within weldDistance) into an indexed
/// triangle mesh with per-face materials, T-junctions resolved.
TriangleMesh weldPolygons(const std::vector<BspPolygon>& polygons, double weldDistance);

/// csgPolygons then weldPolygons, with a weld distance far below the tolerance.
Result<TriangleMesh> csgMesh(const CsgTree& tree, double tolerance);

}  // namespace penumbra
