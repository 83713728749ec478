// Hierarchical radiosity against closed forms (the furnace, Howell's catalog)
// and against the dense solve of the same scene; energy balance; link counts.
#include "radiosity/hierarchical.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "radiosity/display.h"
#include "radiosity/form_factors.h"
#include "radiosity/hierarchy.h"
#include "tests/radiosity/test_meshes.h"
#include "tests/radiosity/view_factors.h"

namespace penumbra {
namespace {

HierarchicalOptions options(double floorEdge, double epsilon = 0.005) {
  HierarchicalOptions o;
  o.floor.edge = floorEdge;
  o.epsilon = epsilon;
  o.solve.tolerance = 1e-7;
  o.solve.maxIterations = 5000;
  return o;
}

/// Area-weighted mean B of each patch.
std::vector<DVec3> patchMeans(const RadiosityMesh& mesh, std::span<const DVec3> b) {
  std::vector<DVec3> mean(mesh.patches.size(), DVec3(0.0));
  std::vector<double> area(mesh.patches.size(), 0.0);
  for (std::size_t e = 0; e < mesh.size(); ++e) {
    mean[mesh.elements[e].patch] += mesh.elements[e].area * b[e];
    area[mesh.elements[e].patch] += mesh.elements[e].area;
  }
  for (std::size_t p = 0; p < mean.size(); ++p) mean[p] /= area[p];
  return mean;
}

/// The closed unit cube, one face emitting 1, every face reflecting rho.
RadiositySystem cubeWithLight(const RadiosityMesh& mesh, double rho) {
  RadiositySystem s = test::uniformSystem(mesh, rho, 0.0);
  for (std::size_t e = 0; e < mesh.size(); ++e)
    if (mesh.elements[e].patch == 0) s.emission[e] = DVec3(1.0);
  return s;
}

TEST(Hierarchical, FurnaceReachesEOverOneMinusRho) {
  for (const double rho : {0.5, 0.99}) {
    const RadiosityMesh roots = test::closedCube(1);
    const RadiositySystem system = test::uniformSystem(roots, rho, 1.0);
    const Result<HierarchicalSolution> h = solveHierarchical(roots, system, options(1.0 / 8));
    ASSERT_TRUE(h.ok());
    ASSERT_TRUE(h->solution.converged);
    const double expected = 1.0 / (1.0 - rho);
    // A row-sum deficit d of the links gives B off by about rho d / (1 - rho):
    // 1 % at rho = 0.99 is d ~ 1e-4.
    for (std::size_t e = 0; e < h->mesh.size(); ++e)
      ASSERT_NEAR(h->solution.radiosity[e].x, expected, 0.01 * expected) << "rho " << rho << " element " << e;
  }
}

TEST(Hierarchical, AgreesWithDensePerFaceAndPerElement) {
  const double rho = 0.7;
  // Dense: the 8 x 8 grid per face, exact point-to-polygon factors, Jacobi.
  const RadiosityMesh dense = test::closedCube(8);
  const RadiositySystem denseSystem = cubeWithLight(dense, rho);
  FormFactorOptions ffo;
  ffo.quadratureOrder = 4;
  const auto method = makeAnalyticFormFactors(dense, ffo);
  FormFactorCounters counters;
  const FormFactorMatrix f = computeFormFactorMatrix(*method, dense.size(), counters);
  SolveOptions so;
  so.tolerance = 1e-9;
  const Result<Solution> d = solveJacobi(denseSystem, f, so);
  ASSERT_TRUE(d.ok());

  const RadiosityMesh roots = test::closedCube(1);
  const Result<HierarchicalSolution> h = solveHierarchical(roots, cubeWithLight(roots, rho), options(1.0 / 8 + 1e-9));
  ASSERT_TRUE(h.ok());
  const std::vector<DVec3> hm = patchMeans(h->mesh, h->solution.radiosity);
  const std::vector<DVec3> dm = patchMeans(dense, d->radiosity);
  for (std::size_t p = 0; p < 6; ++p) EXPECT_NEAR(hm[p].x, dm[p].x, 0.01 * dm[p].x) << "face " << p;
  // Where refinement went to the floor, leaves are the dense grid's elements.
  int matched = 0;
  for (std::size_t e = 0; e < h->mesh.size(); ++e) {
    if (h->mesh.elements[e].area > 1.0 / 64 + 1e-9) continue;
    for (std::size_t j = 0; j < dense.size(); ++j) {
      if (glm::length(dense.elements[j].centroid - h->mesh.elements[e].centroid) > 1e-9) continue;
      EXPECT_NEAR(h->solution.radiosity[e].x, d->radiosity[j].x, 0.02 * d->radiosity[j].x) << "element " << e;
      ++matched;
    }
  }
  EXPECT_GT(matched, 0);
}

TEST(Hierarchical, ClosedBoxAbsorbsWhatItEmits) {
  const RadiosityMesh roots = test::closedCube(1);
  const RadiositySystem system = cubeWithLight(roots, 0.8);
  const Result<HierarchicalSolution> h = solveHierarchical(roots, system, options(1.0 / 16));
  ASSERT_TRUE(h.ok());
  double emitted = 0.0, absorbed = 0.0, leaving = 0.0, arriving = 0.0;
  for (std::size_t e = 0; e < h->mesh.size(); ++e) {
    const double a = h->system.area[e];
    emitted += a * h->system.emission[e].x;
    absorbed += a * (1.0 - h->system.reflectance[e].x) * h->irradiance[e].x;
    leaving += a * h->solution.radiosity[e].x;
    arriving += a * h->irradiance[e].x;
  }
  EXPECT_NEAR(absorbed, emitted, 0.01 * emitted);
  EXPECT_NEAR(arriving, leaving, 0.002 * leaving);  // a closed box lets nothing escape
}

/// A k x k grid of separate tiles on the floor of an open scene under one emitter.
RadiosityMesh tiles(int k) {
  RadiosityMesh mesh;
  const double pitch = 1.0 / k, size = 0.8 * pitch;
  std::uint32_t object = 0;
  addPolygonPatch(mesh, {{0, 0, 2}, {0, 1, 2}, {1, 1, 2}, {1, 0, 2}}, 1, object++, {});  // the emitter, facing down
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double x = i * pitch, y = j * pitch;
      addPolygonPatch(mesh, {{x, y, 0}, {x + size, y, 0}, {x + size, y + size, 0}, {x, y + size, 0}}, 0, object++, {});
    }
  // Walls facing in, so tiles exchange light through them.
  addPolygonPatch(mesh, {{0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 0}}, 0, object++, {});
  addPolygonPatch(mesh, {{0, 1, 0}, {1, 1, 0}, {1, 1, 2}, {0, 1, 2}}, 0, object++, {});
  return mesh;
}

TEST(Hierarchical, LinksGrowSubQuadratically) {
  std::size_t links[2];
  std::size_t elements[2];
  const int sizes[2] = {8, 32};
  for (int s = 0; s < 2; ++s) {
    const RadiosityMesh roots = tiles(sizes[s]);
    RadiositySystem system = test::uniformSystem(roots, 0.7, 0.0);
    for (std::size_t e = 0; e < roots.size(); ++e)
      if (roots.elements[e].patch == 0) system.emission[e] = DVec3(1.0);
    HierarchicalOptions o = options(0.0, 0.01);
    o.floor.maxDepth = 0;  // the tiles stay whole: only clustering keeps links below n^2
    const Result<HierarchicalSolution> h = solveHierarchical(roots, system, o);
    ASSERT_TRUE(h.ok());
    links[s] = h->links;
    elements[s] = h->mesh.size();
  }
  const double n = double(elements[1]) / double(elements[0]);
  const double grew = double(links[1]) / double(links[0]);
  // 16 times the elements: quadratic growth would be 256 times the links.
  EXPECT_LT(grew, std::pow(n, 1.5)) << links[0] << " -> " << links[1] << " links";
  EXPECT_GT(grew, 1.0);
}

/// A 1 x 1 emitter and a 1e-3 x 1e-3 receiver facing it at height 1 over its
/// centre: area ratio 1e6. B of the receiver is rho F E, F the point-to-square factor.
TEST(Hierarchical, TinyPatchFacingAHugeOne) {
  RadiosityMesh mesh;
  const double t = 0.5e-3;
  addPolygonPatch(mesh, {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0}}, 0, 0, {});
  addPolygonPatch(mesh, {{-t, -t, 1}, {-t, t, 1}, {t, t, 1}, {t, -t, 1}}, 0, 1, {});
  RadiositySystem system = test::uniformSystem(mesh, 0.5, 0.0);
  system.emission[0] = DVec3(1.0);
  const Result<HierarchicalSolution> h = solveHierarchical(mesh, system, options(0.0, 1e-4));
  ASSERT_TRUE(h.ok());
  const double f = 4.0 * test::pointToCornerRectangle(0.5, 0.5, 1.0);
  const std::vector<DVec3> m = patchMeans(h->mesh, h->solution.radiosity);
  EXPECT_NEAR(m[1].x, 0.5 * f, 1e-4 * 0.5 * f);
  // What the tiny one sends back is A_tiny F / A_big of it: below 1e-6 relative.
  EXPECT_NEAR(m[0].x, 1.0, 1e-6);
}

/// Two unit squares facing each other 0.01 apart: Howell's C-11 gives F = 0.9801.
TEST(Hierarchical, NearlyTouchingParallelSquares) {
  RadiosityMesh mesh;
  const double c = 0.01;
  addPolygonPatch(mesh, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 0, 0, {});
  addPolygonPatch(mesh, {{0, 0, c}, {0, 1, c}, {1, 1, c}, {1, 0, c}}, 0, 1, {});
  RadiositySystem system = test::uniformSystem(mesh, 0.0, 0.0);
  system.emission[0] = DVec3(1.0);
  system.reflectance[1] = DVec3(0.5);
  const Result<HierarchicalSolution> h = solveHierarchical(mesh, system, options(1.0 / 64, 1e-4));
  ASSERT_TRUE(h.ok());
  const double f = test::parallelRectangles(1.0, 1.0, c);
  const std::vector<DVec3> m = patchMeans(h->mesh, h->solution.radiosity);
  EXPECT_NEAR(m[1].x, 0.5 * f, 0.005 * 0.5 * f);
}

TEST(Hierarchical, NoEmissionGivesZero) {
  const RadiosityMesh roots = test::closedCube(1);
  const Result<HierarchicalSolution> h = solveHierarchical(roots, test::uniformSystem(roots, 0.5, 0.0), options(0.25));
  ASSERT_TRUE(h.ok());
  EXPECT_TRUE(h->solution.converged);
  for (const DVec3& b : h->solution.radiosity) EXPECT_EQ(b.x, 0.0);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

/// A closed 10 x 6 x 3 room lit by a 0.5 m lamp under its ceiling: its
/// clusters pair the floor with the ceiling, whose projected area seen from
/// the walls' centroids is zero although their members exchange light.
TEST(Hierarchical, ElongatedRoomWithSmallLampAbsorbsWhatItEmits) {
  RadiosityMesh mesh;
  const std::vector<std::vector<DVec3>> faces{
      {{0, 0, 0}, {0, 0, 6}, {10, 0, 6}, {10, 0, 0}}, {{0, 3, 0}, {10, 3, 0}, {10, 3, 6}, {0, 3, 6}},
      {{0, 0, 0}, {10, 0, 0}, {10, 3, 0}, {0, 3, 0}}, {{0, 0, 6}, {0, 3, 6}, {10, 3, 6}, {10, 0, 6}},
      {{0, 0, 0}, {0, 3, 0}, {0, 3, 6}, {0, 0, 6}},   {{10, 0, 0}, {10, 0, 6}, {10, 3, 6}, {10, 3, 0}},
      {{4.75, 2.5, 2.75}, {5.25, 2.5, 2.75}, {5.25, 2.5, 3.25}, {4.75, 2.5, 3.25}}};
  for (std::size_t f = 0; f < faces.size(); ++f) addPolygonPatch(mesh, faces[f], 0, std::uint32_t(f), {});
  RadiositySystem system = test::uniformSystem(mesh, 0.5, 0.0);
  system.emission[6] = DVec3(100.0);
  system.reflectance[6] = DVec3(0.0);
  const Result<HierarchicalSolution> h = solveHierarchical(mesh, system, options(1.0, 0.02));
  ASSERT_TRUE(h.ok());
  double emitted = 0.0, absorbed = 0.0;
  for (std::size_t e = 0; e < h->mesh.size(); ++e) {
    emitted += h->system.area[e] * h->system.emission[e].x;
    absorbed += h->system.area[e] * (1.0 - h->system.reflectance[e].x) * h->irradiance[e].x;
  }
  // The lamp's back faces the ceiling 0.5 m above it; nothing leaves the room.
  EXPECT_NEAR(absorbed, emitted, 0.01 * emitted);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

/// One quad split four levels deep along one edge of a quarter left whole:
/// that edge has hanging vertices of three levels (no 2:1 rule).
/// The display's vertex values must run linearly along every leaf edge
/// through them, or the Gouraud surface has cracks.
TEST(Hierarchical, DisplayHasNoCracksAtTJunctionsOfAnyDepth) {
  RadiosityMesh roots;
  addPolygonPatch(roots, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, 0, 0, {});
  addPolygonPatch(roots, {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}}, 0, 1, {});
  Hierarchy tree(roots, test::uniformSystem(roots, 0.5, 0.0), {});
  // Quarter 1 of the quad, then its quarter 0, then that one's quarter 3:
  // each touches the edge quarter 0 of the quad (left whole) shares with
  // quarter 1, so that edge carries midpoints of three levels.
  tree.split(0);
  const std::uint32_t quarter = tree[0].children[1];
  tree.split(quarter);
  const std::uint32_t sixteenth = tree[quarter].children[0];
  tree.split(sixteenth);
  tree.split(tree[sixteenth].children[3]);
  std::vector<std::uint32_t> leafNode;
  const RadiosityMesh leaves = tree.leafMesh(roots, leafNode);
  std::vector<DVec3> values(leaves.size());
  for (std::size_t e = 0; e < values.size(); ++e) values[e] = DVec3(double(e * e % 17), 0.0, 0.0);  // any values
  const std::vector<DVec3> vb = vertexRadiosity(leaves, values);
  std::vector<std::uint32_t> floorVertices;
  for (const Element& e : leaves.elements)
    floorVertices.insert(floorVertices.end(), e.vertices.begin(), e.vertices.begin() + e.vertexCount);
  std::sort(floorVertices.begin(), floorVertices.end());
  floorVertices.erase(std::unique(floorVertices.begin(), floorVertices.end()), floorVertices.end());
  int hanging = 0;
  for (const Element& e : leaves.elements) {
    for (std::uint32_t k = 0; k < e.vertexCount; ++k) {
      const std::uint32_t a = e.vertices[k], b = e.vertices[(k + 1) % e.vertexCount];
      const DVec3 pa = leaves.vertices[a], pb = leaves.vertices[b];
      const double length = glm::length(pb - pa);
      for (const std::uint32_t v : floorVertices) {
        if (v == a || v == b) continue;
        const DVec3 p = leaves.vertices[v];
        const double t = glm::dot(p - pa, pb - pa) / (length * length);
        if (t <= 1e-9 || t >= 1 - 1e-9 || glm::length(pa + t * (pb - pa) - p) > 1e-12) continue;
        ++hanging;
        const double expected = (1 - t) * vb[a].x + t * vb[b].x;
        ASSERT_NEAR(vb[v].x, expected, 1e-9 * std::max(1e-3, std::abs(expected))) << "vertex " << v;
      }
    }
  }
  EXPECT_GE(hanging, 3);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

/// The inside of a geodesic sphere of radius 1: an octahedron's faces split
/// `levels` times into four, the vertices pushed onto the sphere, each
/// triangle its own patch facing the centre.
RadiosityMesh insideOfSphere(int levels) {
  using Tri = std::array<DVec3, 3>;
  std::vector<Tri> tris;
  const DVec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  for (const double sx : {1.0, -1.0})
    for (const double sy : {1.0, -1.0})
      for (const double sz : {1.0, -1.0}) {
        Tri t{sx * x, sy * y, sz * z};
        if (sx * sy * sz < 0) std::swap(t[1], t[2]);  // counter-clockwise seen from outside
        tris.push_back(t);
      }
  for (int l = 0; l < levels; ++l) {
    std::vector<Tri> finer;
    for (const Tri& t : tris) {
      const DVec3 a = glm::normalize(t[0] + t[1]), b = glm::normalize(t[1] + t[2]), c = glm::normalize(t[2] + t[0]);
      finer.push_back({t[0], a, c});
      finer.push_back({a, t[1], b});
      finer.push_back({c, b, t[2]});
      finer.push_back({a, b, c});
    }
    tris.swap(finer);
  }
  RadiosityMesh mesh;
  std::uint32_t object = 0;
  for (const Tri& t : tris) addPolygonPatch(mesh, {t[0], t[2], t[1]}, 0, object++, {});  // reversed: facing in
  return mesh;
}

/// Inside a closed sphere every element sees every other unoccluded, and
/// much of the transport goes over cluster links between distant groups of
/// triangles whose normals spread: the links' factors must send out no
/// more than what leaves a triangle (absorbed = emitted in a closed scene).
/// The closed form: F_ij = A_j / A for a sphere, so B_i = E_i + rho Ebar / (1 - rho).
TEST(Hierarchical, ClusterLinksConserveEnergyInsideATessellatedSphere) {
  const RadiosityMesh roots = insideOfSphere(4);
  ASSERT_EQ(roots.size(), 2048u);
  for (const Element& e : roots.elements) ASSERT_LT(glm::dot(e.normal, e.centroid), 0.0);
  const double rho = 0.8;
  RadiositySystem system = test::uniformSystem(roots, rho, 0.0);
  double area = 0.0, power = 0.0;
  for (std::size_t e = 0; e < roots.size(); ++e) {
    if (roots.elements[e].centroid.z > 0.8) system.emission[e] = DVec3(1.0);
    area += roots.elements[e].area;
    power += roots.elements[e].area * system.emission[e].x;
  }
  HierarchicalOptions o = options(0.0, 0.005);
  o.floor.maxDepth = 0;  // the triangles stay whole: clusters carry the transport between distant ones
  const Result<HierarchicalSolution> h = solveHierarchical(roots, system, o);
  ASSERT_TRUE(h.ok());
  ASSERT_TRUE(h->solution.converged);
  EXPECT_GT(h->clusterLinks, h->links / 5) << h->links << " links";
  // The estimates overstate, so the row sums had to be brought down to 1.
  EXPECT_GT(h->largestRowSum, 1.0);
  double emitted = 0.0, absorbed = 0.0;
  for (std::size_t e = 0; e < h->mesh.size(); ++e) {
    emitted += h->system.area[e] * h->system.emission[e].x;
    absorbed += h->system.area[e] * (1.0 - h->system.reflectance[e].x) * h->irradiance[e].x;
  }
  EXPECT_NEAR(absorbed, emitted, 0.01 * emitted);
  const double reflected = rho * (power / area) / (1.0 - rho);
  double worst = 0.0;
  for (std::size_t e = 0; e < h->mesh.size(); ++e)
    worst = std::max(worst, std::abs(h->solution.radiosity[e].x - h->system.emission[e].x - reflected) / reflected);
  EXPECT_LT(worst, 0.03);
}

/// Blocks segments that pass through a ball: a sphere of triangles inside
/// the cube, traced as the ball its triangles' planes enclose.
class BallOccluder final : public Visibility {
 public:
  BallOccluder(DVec3 centre, double radius) : centre_(centre), radius_(radius) {}
  bool visible(const DVec3& a, const DVec3&, const DVec3& b, const DVec3&) const override {
    const DVec3 d = b - a;
    const double t = std::clamp(glm::dot(centre_ - a, d) / glm::dot(d, d), 0.0, 1.0);
    return glm::length(a + t * d - centre_) > radius_;
  }

 private:
  DVec3 centre_;
  double radius_;
};

/// The closed cube, lit from its floor, with a ball of 512 triangles facing
/// out at its centre: the triangles are below the floor's size, so clusters
/// of them carry the transport, and the ball shadows pairs partly, where
/// the links' 16 rays make their factors noisy both ways. Every surface's
/// view ends on a front face (closed fractions 1): brought to that up as
/// well as down, the rows keep the balance that bringing them down only
/// loses.
TEST(Hierarchical, ClosedFractionsBalanceACubeWithATessellatedBall) {
  RadiosityMesh roots = test::closedCube(1);
  const DVec3 centre(0.5, 0.5, 0.5);
  const double radius = 0.25;
  const RadiosityMesh ball = insideOfSphere(3);
  for (const Element& e : ball.elements) {
    const DVec3 p0 = ball.corner(e, 0), p1 = ball.corner(e, 1), p2 = ball.corner(e, 2);
    addPolygonPatch(roots, {centre + radius * p0, centre + radius * p2, centre + radius * p1}, 0,
                    std::uint32_t(roots.patches.size()), {});  // reversed again: facing out
  }
  const RadiositySystem system = cubeWithLight(roots, 0.8);
  const BallOccluder occluder(centre, 0.97 * radius);
  HierarchicalOptions o = options(0.25, 0.005);
  o.visibility = &occluder;
  const auto imbalance = [&](const HierarchicalOptions& with) {
    const Result<HierarchicalSolution> h = solveHierarchical(roots, system, with);
    EXPECT_TRUE(h.ok() && h->solution.converged);
    EXPECT_GT(h->clusterLinks, 0u);
    double emitted = 0.0, absorbed = 0.0;
    for (std::size_t e = 0; e < h->mesh.size(); ++e) {
      emitted += h->system.area[e] * h->system.emission[e].x;
      absorbed += h->system.area[e] * (1.0 - h->system.reflectance[e].x) * h->irradiance[e].x;
    }
    return absorbed / emitted - 1.0;
  };
  const double without = imbalance(o);
  o.closedFractions = [](const RadiosityMesh& mesh) { return std::vector<double>(mesh.size(), 1.0); };
  const double with = imbalance(o);
  std::printf("  absorbed / emitted - 1: %+.4f%% without the closed fractions, %+.4f%% with\n", 100 * without,
              100 * with);
  EXPECT_LT(std::abs(with), 1e-3);
  EXPECT_LT(std::abs(with), 0.5 * std::abs(without));
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

/// Refinement that would pass the link cap stops there and says so; the
/// coarser links still solve.
TEST(Hierarchical, LinkCapStopsRefinementWithAWarning) {
  const RadiosityMesh roots = test::closedCube(1);
  const RadiositySystem system = cubeWithLight(roots, 0.5);
  HierarchicalOptions o = options(1.0 / 16);
  const Result<HierarchicalSolution> free = solveHierarchical(roots, system, o);
  ASSERT_TRUE(free.ok());
  EXPECT_TRUE(free->warnings.empty());
  o.maxLinks = 200;
  const Result<HierarchicalSolution> capped = solveHierarchical(roots, system, o);
  ASSERT_TRUE(capped.ok());
  EXPECT_TRUE(capped->solution.converged);
  ASSERT_EQ(capped->warnings.size(), 1u);
  EXPECT_NE(capped->warnings[0].find("200 links"), std::string::npos) << capped->warnings[0];
  EXPECT_LT(capped->links, free->links);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

/// Sliver triangles (long, a thousandth as wide) standing almost wholly
/// inside a solid, as a CAD model's interpenetrating parts have them: the
/// open-area strata (open_area.h, weighted by the Jacobian, which vanishes
/// at a triangle's collapsed corner) give them open fractions of 1e-4 and
/// less (4e-5 on 2CylinderEngine.glb), while their links' rays are not
/// blocked alike. Sending E + (B - E) / f over such links made the
/// iteration diverge to infinity, and the NaN residual then read as
/// converged. Here the links see the slivers unoccluded (no visibility), the
/// strongest form of that disagreement: the solve must stay finite, converge
/// and conserve energy in the closed cube.
TEST(Hierarchical, SliverTrianglesWithTinyOpenFractionsStayFinite) {
  RadiosityMesh roots = test::closedCube(1);
  const std::size_t box = roots.size();
  // Two facing pairs of slivers 1e-3 apart, and one whose third corner lies
  // 1e-9 off the line through the other two (area 5e-10).
  for (int pair = 0; pair < 2; ++pair) {
    const double y = 0.3 + 0.4 * pair;
    addPolygonPatch(roots, {{0.2, y, 0.5}, {0.8, y, 0.5}, {0.5, y + 1e-3, 0.5}}, 0, 10 + 2 * pair, {});
    addPolygonPatch(roots, {{0.2, y, 0.501}, {0.5, y + 1e-3, 0.501}, {0.8, y, 0.501}}, 0, 11 + 2 * pair, {});
  }
  addPolygonPatch(roots, {{0.2, 0.5, 0.2}, {0.8, 0.5, 0.2}, {0.5, 0.5 + 1e-9, 0.2}}, 0, 14, {});
  ASSERT_EQ(roots.size(), box + 5);
  RadiositySystem system = cubeWithLight(roots, 0.8);
  HierarchicalOptions o = options(0.0, 0.005);
  o.floor.maxDepth = 3;
  o.openFractions = [](const RadiosityMesh& mesh) {
    std::vector<double> f(mesh.size(), 1.0);
    for (std::size_t e = 0; e < mesh.size(); ++e)
      if (mesh.elements[e].area < 1e-3) f[e] = 1e-4 * (1.0 + double(e % 3));  // the slivers and their children
    return f;
  };
  const Result<HierarchicalSolution> h = solveHierarchical(roots, system, o);
  ASSERT_TRUE(h.ok()) << h.error().message;
  EXPECT_TRUE(h->solution.converged);
  ASSERT_TRUE(std::isfinite(h->solution.residual));
  double emitted = 0.0, absorbed = 0.0;
  for (std::size_t e = 0; e < h->mesh.size(); ++e) {
    ASSERT_TRUE(std::isfinite(h->solution.radiosity[e].x) && std::isfinite(h->irradiance[e].x) &&
                std::isfinite(h->system.area[e]))
        << "leaf " << e;
    emitted += h->system.area[e] * h->system.emission[e].x;
    absorbed += h->system.area[e] * (1.0 - h->system.reflectance[e].x) * h->irradiance[e].x;
  }
  EXPECT_NEAR(absorbed, emitted, 0.01 * emitted);
  // The cube's own faces are the furnace's, little changed by slivers of 1e-3 m^2 in all.
  const std::vector<DVec3> m = patchMeans(h->mesh, h->solution.radiosity);
  for (std::size_t p = 1; p < box; ++p) EXPECT_LT(m[p].x, 5.0) << "face " << p;
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

/// A uniform number in [0, 1) from a splitmix64 state.
double uniform01(std::uint64_t& state) {
  std::uint64_t x = (state += 0x9e3779b97f4a7c15ull);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return double((x ^ (x >> 31)) >> 11) * 0x1.0p-53;
}

/// A model of many sliver triangles (0.2 long, 1e-3 wide: a CAD model's
/// tessellated cylinders) in a lit box. Each is longer than half the
/// floor's edge, so their clusters' bounding spheres stay larger than the
/// floor however few slivers they hold; opened for their radius alone they
/// were refined down to sliver pairs (n^2 links). A cluster whose members
/// add up to no more area than the floor's stands for them.
TEST(Hierarchical, ManySliversLinkThroughClusters) {
  RadiosityMesh roots = test::closedCube(1);
  std::uint64_t state = 7;
  const int slivers = 1500;
  for (int s = 0; s < slivers; ++s) {
    const DVec3 c(0.3 + 0.4 * uniform01(state), 0.2 + 0.3 * uniform01(state), 0.3 + 0.4 * uniform01(state));
    const double a = 6.283185307179586 * uniform01(state), b = 3.141592653589793 * uniform01(state);
    const DVec3 along(std::cos(a) * std::sin(b), std::sin(a) * std::sin(b), std::cos(b));
    const DVec3 side = glm::normalize(glm::cross(along, std::abs(along.z) < 0.9 ? DVec3(0, 0, 1) : DVec3(1, 0, 0)));
    addPolygonPatch(roots, {c - 0.1 * along, c + 0.1 * along, c + 1e-3 * side}, 0, std::uint32_t(10 + s), {});
  }
  const RadiositySystem system = cubeWithLight(roots, 0.7);
  const Result<HierarchicalSolution> h = solveHierarchical(roots, system, options(0.25));
  ASSERT_TRUE(h.ok());
  EXPECT_TRUE(h->solution.converged);
  EXPECT_LT(h->links, std::size_t(20 * slivers)) << h->links << " links, " << h->clusterLinks << " with clusters";
  double emitted = 0.0, absorbed = 0.0;
  for (std::size_t e = 0; e < h->mesh.size(); ++e) {
    emitted += h->system.area[e] * h->system.emission[e].x;
    absorbed += h->system.area[e] * (1.0 - h->system.reflectance[e].x) * h->irradiance[e].x;
  }
  EXPECT_NEAR(absorbed, emitted, 0.01 * emitted);
}

}  // namespace
}  // namespace penumbra
