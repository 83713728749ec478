#include "radiosity/mesher_solids.h"

#include <algorithm>

#include <fmt/format.h>

#include "csg/csg_mesh.h"
#include "csg/tessellate.h"
#include "engine/shape_intersect.h"

namespace penumbra {

namespace {

void addFacets(RadiosityMesh& mesh, const std::vector<BspPolygon>& facets, PatchSource source, std::uint32_t object,
               const MeshingLimits& limits) {
  for (std::size_t f = 0; f < facets.size(); ++f) {
    if (facets[f].vertices.size() < 3) continue;
    addPolygonPatch(mesh, facets[f].vertices, facets[f].material, object, limits);
    mesh.patches.back().source = source;
    mesh.patches.back().triangle = std::uint32_t(f);
  }
}

}  // namespace

double tessellationTolerance(const Bounds3& bounds, const MeshingLimits& limits) {
  if (limits.tessellationTolerance > 0.0) return limits.tessellationTolerance;
  const double size = bounds.empty() ? 1.0 : double(glm::length(bounds.diagonal()));
  return kDefaultRelativeTessellation * (size > 0.0 ? size : 1.0);
}

void addSolidPatches(RadiosityMesh& mesh, const Scene& scene, const MeshingLimits& limits, Diagnostics& diagnostics,
                     const WorkDone& solidsDone) {
  const auto done = [&solidsDone] {
    if (solidsDone) solidsDone(1);
  };
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const ShapeInstance& s = scene.shapes[i];
    if (s.shape.kind == ShapeKind::Plane) {
      diagnostics.warn("radiosity.plane",
                       fmt::format("radiosity: plane '{}' is infinite, so it has no patches; it is ignored by the "
                                   "radiosity solution (use a quad or polygon for a floor)",
                                   s.name));
      done();
      continue;
    }
    const Bounds3 world = s.worldFromObject.bounds(shapeBounds(s.shape));
    // The shape is tessellated in its own space, where a transform's stretch
    // would scale the world tolerance: divide by the largest stretch.
    const Mat3 m(s.worldFromObject.m);
    const double stretch =
        std::max({double(glm::length(m[0])), double(glm::length(m[1])), double(glm::length(m[2])), 1e-30});
    std::vector<BspPolygon> facets =
        tessellate(s.shape, tessellationTolerance(world, limits) / stretch, s.material, Bounds3());
    transformPolygons(facets, s.worldFromObject);
    addFacets(mesh, facets, PatchSource::Shape, std::uint32_t(i), limits);
    done();
  }
  for (std::size_t i = 0; i < scene.csgs.size(); ++i) {
    const CsgTree& tree = scene.csgs[i];
    const Result<std::vector<BspPolygon>> facets = csgPolygons(tree, tessellationTolerance(csgFiniteLeafBounds(tree), limits));
    if (!facets) {
      diagnostics.warn("radiosity.csg", fmt::format("radiosity: CSG object '{}' could not be meshed ({}); it is "
                                                    "ignored by the radiosity solution",
                                                    tree.name, facets.error().message));
      done();
      continue;
    }
    addFacets(mesh, facets.value(), PatchSource::Csg, std::uint32_t(i), limits);
    done();
  }
}

}  // namespace penumbra
