#pragma once
// The triangle BVH the CUDA traversal kernels read, built and flattened on the
// CPU. Plain C++: no CUDA header, so tests and tools can build it, inspect it
// and traverse it on the host (cuda/bvh_traverse.h) without a GPU.
//
// Layout (Aila & Laine 2009, "Understanding the efficiency of ray traversal
// on GPUs"): a 2-wide node that holds both children's boxes, so one node
// fetch (four 16-byte loads, one 64-byte sector pair) decides both children
// and the traversal loop never fetches a node only to reject it. A 4- or
// 8-wide compressed node (CWBVH) moves fewer bytes per ray, but needs
// quantised boxes, child ordering by octant and a more register-hungry
// loop; the 2-wide node is the simplest layout whose traversal is known to
// be near the memory ceiling on GPUs without RT cores. An 8-wide compressed
// layout was measured slower on Hopper (bench/gpu.md) and removed; git
// history keeps it.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/math.h"
#include "engine/scene.h"
#include "engine/status.h"

namespace penumbra::cuda {

/// 16 bytes, 16-byte aligned, so that the kernels read it with one LDG.128.
struct alignas(16) Float4 {
  float x, y, z, w;
};

/// One 2-wide node, 64 bytes:
///   bytes  0..15  lo.x(c0) hi.x(c0) lo.y(c0) hi.y(c0)
///   bytes 16..31  lo.x(c1) hi.x(c1) lo.y(c1) hi.y(c1)
///   bytes 32..47  lo.z(c0) hi.z(c0) lo.z(c1) hi.z(c1)
///   bytes 48..63  child0 child1 count0 count1   (int32, stored as float bits)
/// child >= 0: index of an inner node. child < 0: a leaf holding the
/// triangles [~child, ~child + count) of GpuBvh::triangles; count is 0 for
/// inner children. The root is node 0; a tree that is one leaf gets a root
/// whose two children are that leaf, and an empty one a single degenerate
/// triangle, so that every leaf the traversal enters holds a triangle.
struct GpuBvhNode {
  Float4 xy0;
  Float4 xy1;
  Float4 z01;
  Float4 children;
};
static_assert(sizeof(GpuBvhNode) == 64);

/// One triangle, 48 bytes: its three vertices in world space, which is what
/// the watertight test (Woop, Benthin & Wald 2013) starts from; the test's
/// per-ray shear depends on the ray, so nothing can be precomputed per
/// triangle without losing watertightness.
///   bytes  0..15  v0.x v0.y v0.z id   (id: uint32 stored as float bits, the triangle's index in
///                                      build order, see GpuBvh::sources)
///   bytes 16..31  v1.x v1.y v1.z last (uint32 1 for the last triangle of its leaf, else 0: the
///                                        traversal needs no count, as in Aila & Laine's sentinel)
///   bytes 32..47  v2.x v2.y v2.z 0
struct GpuTriangle {
  Float4 v0;
  Float4 v1;
  Float4 v2;
};
static_assert(sizeof(GpuTriangle) == 48);

/// The builder stops splitting at this depth, so a traversal stack of 64 entries never overflows.
inline constexpr int kMaxBvhDepth = 60;

enum class TriangleOrigin : std::uint8_t { MeshInstance, Polygon };

/// Where a flattened triangle came from (raytrace/ SurfaceHit's kind, object, primitive).
struct TriangleSource {
  TriangleOrigin kind;
  std::uint32_t object;      // Scene::meshInstances or Scene::polygons index
  std::uint32_t primitive;   // triangle within the mesh, or within the polygon's triangulation
};

/// The triangles of a Scene in world space, in the order EmbreeScene numbers
/// them: mesh instances first (each mesh instance one top-level geometry,
/// empty meshes skipped), then all polygons in one geometry.
struct TriangleSoup {
  std::vector<Vec3> vertices;             // three per triangle
  std::vector<TriangleSource> sources;    // one per triangle
  /// Per Embree top-level geometry id: the index of its first triangle here.
  std::vector<std::uint32_t> firstTriangleOfGeometry;

  std::size_t size() const { return sources.size(); }
  /// The triangle index of an Embree hit (geomId, primId, instId), or kNone.
  std::uint32_t fromEmbree(std::uint32_t geomId, std::uint32_t primId, std::uint32_t instId) const;
};

struct BvhBuildStats {
  double buildSeconds = 0.0;      // SAH build plus flattening, wall clock
  std::size_t nodes = 0;
  std::size_t leaves = 0;
  std::size_t triangles = 0;
  int maxDepth = 0;
  double sahCost = 0.0;           // expected cost with traversal 1, intersection 1 per triangle
  std::size_t deviceBytes() const { return nodes * sizeof(GpuBvhNode) + triangles * sizeof(GpuTriangle); }
  double bytesPerTriangle() const { return triangles ? double(deviceBytes()) / double(triangles) : 0.0; }
};

struct GpuBvh {
  std::vector<GpuBvhNode> nodes;
  std::vector<GpuTriangle> triangles;   // in leaf order; each carries its build-order id
  BvhBuildStats stats;
};

struct BvhBuildOptions {
  int bins = 16;             // SAH bins per axis (centroid binning)
  int maxLeafTriangles = 4;  // a larger node is always split
  float traversalCost = 1.0f;  // relative to one triangle test
};

/// Every mesh instance with its transform baked in and every polygon
/// triangulated with triangulatePolygon, as EmbreeScene does. Analytic
/// shapes and CSG are not triangles and are left out.
TriangleSoup flattenScene(const Scene& scene);

/// A binned-SAH BVH over `vertices` (three per triangle), flattened into the
/// layout above. Our own builder rather than rtcBuildBVH: it has no Embree
/// dependency (so penumbra_cuda stays free of it), builds the same tree on
/// every run (no threading order), and gives us the exact leaf sizes and
/// split rule the kernels are tuned for. Degenerate triangles are kept (a
/// ray never hits them). An Error only for more than 2^31 - 1 triangles.
Result<GpuBvh> buildGpuBvh(const std::vector<Vec3>& vertices, const BvhBuildOptions& options = {});

}  // namespace penumbra::cuda
