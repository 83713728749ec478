#pragma once
// Triangle meshes used as solids (CSG leaves): a mesh bounds a volume only
// when it is closed and consistently oriented, i.e. every edge, taken between
// vertices at the same positions, is run once in each direction by exactly
// two triangles. That single check covers holes (an edge of one face),
// non-manifold edges (three or more faces) and flipped faces (both run it the
// same way).
#include <string>

#include "engine/mesh.h"

namespace penumbra {

/// Empty when the mesh bounds a solid; else the first defect in words,
/// naming the edge by its end points, e.g. "the edge from (0, 0, 0) to
/// (1, 0, 0) belongs to 1 triangle; a closed mesh has 2 on every edge".
/// Vertices are matched by exact position, so meshes whose files split
/// vertices (per-face normals or uvs) are judged by their shape.
std::string closedMeshProblem(const TriangleMesh& mesh);

/// The volume enclosed, by the divergence theorem: positive when the
/// triangles wind counter-clockwise seen from outside.
double signedVolume(const TriangleMesh& mesh);

/// Turns every triangle over (and the vertex normals with them).
void reverseWinding(TriangleMesh& mesh);

}  // namespace penumbra
