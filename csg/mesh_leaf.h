#pragma once
// A closed triangle mesh as a CSG leaf. Roth's method needs every span of the
// ray's whole line inside the leaf, not only the first hit, so the leaf keeps
// its own small BVH over its triangles (median splits, a few triangles per
// node) and collects every crossing of the line with it.
//
// Robust at shared edges and vertices: each triangle is tested with the
// watertight test of Woop, Benthin and Wald (2013) in double precision, whose
// edge functions are computed from the edge's two vertices alone, so a line
// through an edge or vertex meets at least one of the triangles there, never
// slips between them. It may meet several (every triangle at a vertex); the
// crossings, sorted along the line, are grouped where they lie within the
// tree's tie tolerance and a group counts once: entering when all of it
// enters (normal against the direction), exiting when all of it exits, and
// not at all when it does both (the line touches the surface and goes on, as
// at a silhouette vertex). A depth count over the groups gives the spans.
//
// Inside or outside: the generalised winding number (Jacobson et al. 2013),
// the sum of the triangles' solid angles over 4 pi, exactly 1 inside and 0
// outside a closed mesh, with no ray to be unlucky with.
#include <cstdint>
#include <vector>

#include "csg/csg_spans.h"
#include "engine/mesh.h"
#include "engine/shape.h"

namespace penumbra {

struct CsgMeshNode {  // 32 bytes
  Bounds3 box;          // padded, so rounding in the slab test never drops a triangle on the box's face
  std::uint32_t offset;  // leaf: first triangle; interior: the second child (the first follows this node)
  std::uint32_t count;   // triangles in a leaf; 0 for an interior node
};

struct CsgMeshLeaf {
  std::vector<Vec3> positions;         // the leaf's own space
  std::vector<std::uint32_t> indices;  // three per triangle, in BVH order, counter-clockwise seen from outside
  std::vector<CsgMeshNode> nodes;      // nodes[0] is the root
  int maxSpans = 1;                    // the budget csgCapacityNeeded gave this leaf

  std::size_t triangleCount() const { return indices.size() / 3; }
  std::size_t bytes() const;
};

/// The mesh (closed, wound outward) with its BVH; maxSpans as the tree budgets it.
CsgMeshLeaf buildCsgMeshLeaf(const TriangleMesh& mesh, int maxSpans);

/// One crossing of the line with a triangle.
struct CsgMeshCrossing {
  float t;
  std::uint32_t triangle;
  bool entering;
};

/// Every crossing of the ray's whole line (t over all reals) with the mesh,
/// unsorted; writes at most `capacity` and returns how many there are.
int csgMeshCrossings(const CsgMeshLeaf& mesh, const Ray& ray, CsgMeshCrossing* out, int capacity);

/// The spans of the line inside the mesh, in ray units; crossings closer
/// than eps are one (see above). At most mesh.maxSpans: beyond that the last
/// span is stretched to the end of the next ones.
void csgMeshSpans(const CsgMeshLeaf& mesh, const Ray& ray, float eps, std::uint16_t leafId, CsgSpanList& out);

/// The point at ray parameter t on the triangle the line crosses there (the
/// crossing nearest t), with the triangle's outward normal and barycentric uv.
SurfacePoint csgMeshSurface(const CsgMeshLeaf& mesh, const Ray& ray, float t);

/// The generalised winding number at p: 1 inside, 0 outside, 1/2 on a face.
double csgMeshWindingNumber(const CsgMeshLeaf& mesh, const Vec3& p);
inline bool insideCsgMesh(const CsgMeshLeaf& mesh, const Vec3& p) { return csgMeshWindingNumber(mesh, p) >= 0.5; }

}  // namespace penumbra
