// From a point on a patch to the element under it, on grids and refined meshes.
#include <gtest/gtest.h>

#include "radiosity/adaptive.h"
#include "radiosity/element_locator.h"
#include "radiosity/mesher_solids.h"
#include "radiosity/nearest_element.h"

namespace penumbra {
namespace {

TEST(ElementLocator, FindsTheGridCellUnderAPoint) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 1.0 / 3 + 1e-9;
  // A unit square in the plane y = 2, facing -y, as a 3 x 3 grid.
  addPolygonPatch(mesh, {{0, 2, 0}, {0, 2, 1}, {1, 2, 1}, {1, 2, 0}}, 0, 0, limits);
  ASSERT_EQ(mesh.size(), 9u);
  const ElementLocator locator(mesh);
  for (std::uint32_t e = 0; e < mesh.size(); ++e) {
    EXPECT_EQ(locator.elementAt(0, mesh.elements[e].centroid), e);
    // Slightly off the plane and towards a corner: still the same element.
    const DVec3 nearCorner = 0.9 * mesh.corner(mesh.elements[e], 2) + 0.1 * mesh.elements[e].centroid + DVec3(0, 1e-4, 0);
    EXPECT_EQ(locator.elementAt(0, nearCorner), e);
  }
}

TEST(ElementLocator, FindsChildrenAfterRefinementAndMapsPolygonHits) {
  RadiosityMesh mesh;
  addPolygonPatch(mesh, {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}}, 0, 7, MeshingLimits{});
  const std::uint32_t one[] = {0};
  splitElements(mesh, one);
  const ElementLocator locator(mesh);
  SurfaceHit hit{};
  hit.kind = SurfaceKind::Polygon;
  hit.object = 7;
  hit.frontFace = true;
  hit.p = Vec3(1.5f, 0.4f, 0.0f);
  const std::uint32_t e = locator.elementAt(hit);
  ASSERT_NE(e, ElementLocator::kNone);
  EXPECT_NEAR(mesh.elements[e].centroid.x, 1.5, 1e-12);
  EXPECT_NEAR(mesh.elements[e].centroid.y, 0.5, 1e-12);
  hit.object = 3;  // a polygon radiosity never saw
  EXPECT_EQ(locator.elementAt(hit), ElementLocator::kNone);
  hit.kind = SurfaceKind::Shape;
  EXPECT_EQ(locator.elementAt(hit), ElementLocator::kNone);
}

/// The regular octahedron |x| + |y| + |z| = 1 about `centre`, its eight
/// faces as patches of one analytic shape (PatchSource::Shape, `object`),
/// facing out; face k lies in the octant of signs (x, y, z) = bits of k.
void addOctahedron(RadiosityMesh& mesh, const DVec3& centre, std::uint32_t object, const MeshingLimits& limits) {
  for (std::uint32_t k = 0; k < 8; ++k) {
    const DVec3 s(k & 1 ? -1.0 : 1.0, k & 2 ? -1.0 : 1.0, k & 4 ? -1.0 : 1.0);
    std::vector<DVec3> face = {centre + DVec3(s.x, 0, 0), centre + DVec3(0, s.y, 0), centre + DVec3(0, 0, s.z)};
    // Counter-clockwise seen from outside: flip when the octant's sign product is negative.
    if (s.x * s.y * s.z < 0.0) std::swap(face[1], face[2]);
    addPolygonPatch(mesh, face, 0, object, limits);
    mesh.patches.back().source = PatchSource::Shape;
    mesh.patches.back().triangle = k;
  }
}

std::uint32_t octantFace(const DVec3& d) { return (d.x < 0 ? 1u : 0u) | (d.y < 0 ? 2u : 0u) | (d.z < 0 ? 4u : 0u); }

TEST(NearestElement, DistanceToATriangle) {
  RadiosityMesh mesh;
  addOctahedron(mesh, DVec3(0.0), 0, MeshingLimits{});
  // Face 0 is the triangle (1,0,0), (0,1,0), (0,0,1) in the plane x + y + z = 1.
  EXPECT_NEAR(distanceToElement(mesh, 0, DVec3(1, 1, 1)), 2.0 / std::sqrt(3.0), 1e-12);  // projects inside
  EXPECT_NEAR(distanceToElement(mesh, 0, DVec3(1.0 / 3)), 0.0, 1e-12);
  EXPECT_NEAR(distanceToElement(mesh, 0, DVec3(2, 0, 0)), 1.0, 1e-12);           // nearest: the corner (1,0,0)
  EXPECT_NEAR(distanceToElement(mesh, 0, DVec3(1, 1, -1)), std::sqrt(1.5), 1e-12);  // nearest: (1/2,1/2,0)
}

TEST(ElementLocator, ShapeHitsFindTheFacetUnderTheirProjection) {
  RadiosityMesh mesh;
  MeshingLimits limits;
  limits.maxElementEdge = 0.5;  // each face split, so the element must be the one under the projection too
  addOctahedron(mesh, DVec3(0.0), 0, limits);
  addOctahedron(mesh, DVec3(5, 0, 0), 1, limits);
  const ElementLocator locator(mesh);
  SurfaceHit hit{};
  hit.kind = SurfaceKind::Shape;
  hit.frontFace = true;
  // Points on the circumscribed unit sphere (where a true sphere's hits lie: the
  // facets are inscribed) and off it, with the face their projection lands in.
  const DVec3 points[] = {DVec3(0.55, 0.33, 0.33), glm::normalize(DVec3(1, 0.2, -0.1)),
                          glm::normalize(DVec3(-0.3, -0.4, 0.8)), DVec3(-0.2, 0.7, -0.05), glm::normalize(DVec3(-1, -1, -1.2))};
  for (const DVec3& d : points) {
    hit.object = 0;
    hit.p = Vec3(d);
    const std::uint32_t e = locator.elementAt(hit);
    ASSERT_NE(e, ElementLocator::kNone);
    const Patch& patch = mesh.patches[mesh.elements[e].patch];
    EXPECT_EQ(patch.object, 0u);
    EXPECT_EQ(patch.triangle, octantFace(d)) << d.x << " " << d.y << " " << d.z;
    EXPECT_EQ(locator.patchOf(hit), mesh.elements[e].patch);
    // The element holds the projection of the point onto its plane.
    const Element& el = mesh.elements[e];
    const DVec3 q = d - glm::dot(d - mesh.corner(el, 0), el.normal) * el.normal;
    EXPECT_LT(distanceToElement(mesh, e, q), 1e-12);
    // The same point as a hit on the other octahedron finds one of its facets.
    hit.object = 1;
    const std::uint32_t other = locator.elementAt(hit);
    ASSERT_NE(other, ElementLocator::kNone);
    EXPECT_EQ(mesh.patches[mesh.elements[other].patch].object, 1u);
  }
  hit.object = 2;  // a shape radiosity did not mesh
  EXPECT_EQ(locator.elementAt(hit), ElementLocator::kNone);
  hit.kind = SurfaceKind::Csg;
  hit.object = 0;
  EXPECT_EQ(locator.elementAt(hit), ElementLocator::kNone);
}

TEST(NearestElement, GridSearchAgreesWithAScanOverEveryElement) {
  Scene scene;
  const MaterialId white = scene.addMaterial("white", Material{});
  scene.shapes.push_back({Sphere{Vec3(1, 2, 3), 1.5f}, Transform(), white, "ball"});
  scene.shapes.push_back({Box{Vec3(-1.0f), Vec3(1, 0.2f, 2)}, Transform::rotate(0.3f, Vec3(1, 1, 0)), white, "box"});
  MeshingLimits limits;
  limits.maxElementEdge = 0.3;
  Diagnostics diagnostics;
  RadiosityMesh mesh;
  addSolidPatches(mesh, scene, limits, diagnostics);
  std::vector<std::uint32_t> all(mesh.size());
  for (std::uint32_t e = 0; e < all.size(); ++e) all[e] = e;
  ASSERT_GT(all.size(), 200u);
  const NearestElementIndex index(mesh, all);
  std::uint64_t state = 12345;
  const auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  for (int i = 0; i < 500; ++i) {
    // Inside, near and far outside the solids' box.
    const DVec3 p(-6 + 14 * uniform(), -5 + 14 * uniform(), -4 + 14 * uniform());
    double best = 1e300;
    for (const std::uint32_t e : all) best = std::min(best, distanceToElement(mesh, e, p));
    const std::uint32_t found = index.nearest(p);
    ASSERT_NE(found, NearestElementIndex::kNone);
    EXPECT_EQ(distanceToElement(mesh, found, p), best) << i;
  }
}

}  // namespace
}  // namespace penumbra
