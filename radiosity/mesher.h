#pragma once
// Scene surfaces to radiosity patches and elements. A patch is one surface of
// the scene (a quad, a polygon, one triangle of a mesh); its elements are the
// unknowns of the linear system. Patches are split on a regular grid (quads
// into nu x nv quads, triangles into k^2 triangles), so the elements of a patch
// meet edge to edge and share their vertices: no cracks and no T-junctions
// inside a patch. Vertices are not shared across patches, so a crease between
// two walls stays sharp when vertex radiosities are averaged for display.
//
// Element ids run from 0 in scene order: Scene::polygons first, then the mesh
// instances, each triangle in order, its elements in grid order, then the
// analytic shapes and the CSG solids, each facet in order (mesher_solids.h).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene.h"
#include "engine/settings.h"

namespace penumbra {

/// Where a patch came from in the Scene.
/// Shape and Csg patches are the facets of a tessellated solid (mesher_solids.h).
enum class PatchSource : std::uint8_t { Polygon, MeshTriangle, Shape, Csg };

struct Patch {
  PatchSource source;
  std::uint32_t object;    // index into Scene::polygons, meshInstances, shapes or csgs
  std::uint32_t triangle;  // the triangle within the mesh, the facet within a solid; 0 for polygons
  MaterialId material;
  std::uint32_t firstElement;
  std::uint32_t elementCount;
  double area;
};

/// A planar, convex element of three or four vertices, counter-clockwise seen
/// from its front (the side its normal points to).
struct Element {
  std::array<std::uint32_t, 4> vertices;  // into RadiosityMesh::vertices; the fourth unused for triangles
  std::uint32_t vertexCount;              // 3 or 4
  std::uint32_t patch;
  MaterialId material;
  double area;
  DVec3 centroid;  // area centroid
  DVec3 normal;    // unit, the front
};

/// A vertex adaptive subdivision made at the midpoint of edge (a, b). While
/// an element still has the whole edge (a, b), the vertex is a T-junction on
/// it and the display takes its value from a and b (radiosity/adaptive.h).
struct EdgeMidpoint {
  std::uint32_t a, b, midpoint;
};

struct RadiosityMesh {
  std::vector<DVec3> vertices;
  std::vector<Element> elements;
  std::vector<Patch> patches;
  std::vector<EdgeMidpoint> midpoints;  // in order of creation; empty unless adaptively refined

  std::size_t size() const { return elements.size(); }
  const DVec3& corner(const Element& e, std::uint32_t k) const { return vertices[e.vertices[k]]; }
  /// The element's corners in order, for code that wants them by value.
  std::vector<DVec3> polygon(std::size_t element) const;
};

/// How finely patches are split; a limit of 0 is "no limit".
struct MeshingLimits {
  double maxElementArea = 0.0;
  double maxElementEdge = 0.0;
  /// Largest distance of a facet from the curved surface of an analytic
  /// shape or CSG solid it stands for, scene units; 0: kDefaultRelativeTessellation
  /// of each solid's size (mesher_solids.h).
  double tessellationTolerance = 0.0;

  static MeshingLimits from(const RadiositySettings& s) {
    return {s.maxElementArea, s.maxElementEdge, s.tessellationTolerance};
  }
};

/// The grid counts that bring a patch within the limits. Quads: edge lengths
/// along u (v0->v1 and v3->v2) and v (v0->v3 and v1->v2); triangles: k along
/// every edge.
struct GridCounts {
  std::uint32_t nu = 1;
  std::uint32_t nv = 1;
};
GridCounts quadGridCounts(const std::array<DVec3, 4>& corners, const MeshingLimits& limits);
std::uint32_t triangleGridCount(const std::array<DVec3, 3>& corners, const MeshingLimits& limits);

/// Told, from the threads doing the work, how many more items (rows,
/// elements, solids) are done: what a progress display advances by.
using WorkDone = std::function<void(std::size_t count)>;

/// Meshes every polygon and mesh triangle of the scene, then its analytic
/// shapes and CSG solids (mesher_solids.h; planes skipped with a warning).
/// `solidsDone` (when set) hears of each of Scene::shapes and Scene::csgs
/// once: finely tessellated CSG solids are where meshing takes seconds.
RadiosityMesh buildRadiosityMesh(const Scene& scene, const MeshingLimits& limits, Diagnostics& diagnostics,
                                 const WorkDone& solidsDone = {});

/// Appends one polygon as a patch; exposed so tests can build meshes without a Scene.
void addPolygonPatch(RadiosityMesh& mesh, const std::vector<DVec3>& vertices, MaterialId material,
                     std::uint32_t object, const MeshingLimits& limits);

}  // namespace penumbra
