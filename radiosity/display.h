#pragma once
// Display of a radiosity solution: vertex radiosities by area-weighted
// averaging of the elements around each vertex (vertices are shared inside a
// patch only, so creases between patches stay sharp), Gouraud-interpolated
// across each element, seen through the scene's camera with the z-buffer.
// Radiance is B / pi (Lambertian). renderRadiosityImage is a z-buffer view
// of the mesh, used by tests; the image `penumbra radiosity -o` writes is the
// ray-traced display of radiosity/render_integrators.h (`render --integrator
// radiosity`), which shares vertexRadiosity and interpolateInElement.
#include <span>
#include <vector>

#include "engine/camera.h"
#include "engine/image.h"
#include "radiosity/mesher.h"

namespace penumbra {

/// B at every mesh vertex: sum of A_e B_e over the elements using it, over
/// their area; hanging vertices of an adaptively refined mesh then take the
/// mean of their edge's ends (snapHangingVertices), so the shading has no cracks.
std::vector<DVec3> vertexRadiosity(const RadiosityMesh& mesh, std::span<const DVec3> elementRadiosity);

/// The Gouraud interpolation of per-vertex values at p (a point in the
/// element's plane): barycentric in a triangle; a quad as the two triangles
/// split along v0-v2. The z-buffer display and the ray-traced one share it.
DVec3 interpolateInElement(const RadiosityMesh& mesh, std::size_t element, const DVec3& p,
                           std::span<const DVec3> vertexValues);

/// The camera's view of the mesh, radiance B / pi per pixel, `supersampling`^2
/// z-buffer samples per pixel (box-filtered); black where no element is seen.
Image renderRadiosityImage(const RadiosityMesh& mesh, std::span<const DVec3> vertexB, const Camera& camera,
                           int supersampling = 2);

}  // namespace penumbra
