#pragma once
// Radiosity patches for the scene's solids: analytic shapes tessellated
// within a tolerance (csg/tessellate.h: vertices on the surface, facets
// inscribed, wound outward) and CSG trees through their polygonal booleans
// (csg/csg_mesh.h), each convex facet one patch split into elements like a
// polygon (mesher.h). Facets take the shape's material; a CSG solid's take
// the material of the leaf whose surface they lie on. Planes are infinite
// half-spaces with no patch to give: skipped with a warning.
#include "engine/bounds.h"
#include "radiosity/mesher.h"

namespace penumbra {

/// Used when MeshingLimits::tessellationTolerance is 0: the tolerance is this
/// fraction of each solid's bounding-box diagonal. A sphere then becomes
/// about 150 facets and keeps over 96% of its area: patches cost O(n^2) form
/// factors, so the default is coarse; set the tolerance for accuracy.
inline constexpr double kDefaultRelativeTessellation = 1e-2;

/// The tolerance a solid of world box `bounds` is tessellated to.
double tessellationTolerance(const Bounds3& bounds, const MeshingLimits& limits);

/// Appends Scene::shapes' patches (PatchSource::Shape, object = shape index)
/// and then Scene::csgs' (PatchSource::Csg, object = tree index); triangle is
/// the facet's index within its solid. A tree that can not be meshed is
/// skipped with a warning naming it. `solidsDone` hears of each shape and tree once.
void addSolidPatches(RadiosityMesh& mesh, const Scene& scene, const MeshingLimits& limits, Diagnostics& diagnostics,
                     const WorkDone& solidsDone = {});

}  // namespace penumbra
