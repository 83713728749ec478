// The flattened GPU BVH, traversed on the CPU by the kernels' own code, held
// to closed-form answers and, ray by ray, to Embree.
#include "cuda/bvh_build.h"

#include <bit>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "cuda/bvh_traverse.h"
#include "embree_reference.h"
#include "engine/diagnostics.h"
#include "engine/rng.h"
#include "engine/scene_loader.h"
#include "validation/hit_compare.h"
#include "validation/ray_sets.h"
#include "validation/test_scenes.h"

namespace penumbra::cuda {
namespace {

GpuBvh build(const std::vector<Vec3>& vertices) {
  Result<GpuBvh> bvh = buildGpuBvh(vertices);
  EXPECT_TRUE(bvh.ok());
  return std::move(bvh).value();
}

TEST(GpuBvh, SingleTriangleHitHasClosedFormDistanceAndBarycentrics) {
  const GpuBvh bvh = build({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  // Straight down onto (0.25, 0.5) from z = 2: t = 2, weight of v1 = x, weight of v2 = y.
  const std::vector<GpuHit> hits = traceClosestOnHost(bvh, {Ray{Vec3(0.25f, 0.5f, 2.0f), 0.0f, Vec3(0, 0, -1)}});
  ASSERT_EQ(hits[0].triangle, 0u);
  EXPECT_FLOAT_EQ(hits[0].t, 2.0f);
  EXPECT_FLOAT_EQ(hits[0].u, 0.25f);
  EXPECT_FLOAT_EQ(hits[0].v, 0.5f);
  // Outside the hypotenuse x + y = 1, and beyond tMax: misses.
  const std::vector<GpuHit> misses = traceClosestOnHost(
      bvh, {Ray{Vec3(0.6f, 0.6f, 2.0f), 0.0f, Vec3(0, 0, -1)}, Ray{Vec3(0.2f, 0.2f, 2.0f), 0.0f, Vec3(0, 0, -1), 1.5f}});
  EXPECT_EQ(misses[0].triangle, GpuHit::kNoHit);
  EXPECT_EQ(misses[1].triangle, GpuHit::kNoHit);
}

/// triangleTest alone, without the boxes that would cull most such rays before it.
bool triangleHit(const Ray& ray, const Vec3& a, const Vec3& b, const Vec3& c, float& t) {
  const detail::PreparedRay r = detail::prepare(ray);
  float u, v;
  return detail::triangleTest(r, ray, Float4{a.x, a.y, a.z, 0.0f}, Float4{b.x, b.y, b.z, 0.0f},
                              Float4{c.x, c.y, c.z, 0.0f}, kInfinity, t, u, v);
}

TEST(GpuBvh, RayLeavingATrianglesPlaneMissesIt) {
  // A ray from just above the Cornell box's floor (y = 1e-7), going up: its
  // true distance to the plane y = 0 is negative, but the float sum rounds it
  // to +8.8e-6 (found by the since removed 8-wide layout, whose looser boxes
  // let it reach the floor).
  const Ray up{Vec3(434.204742f, 1.00000008e-07f, 368.608521f), 0.0f, Vec3(-0.271476686f, 0.174909338f, -0.946418047f)};
  const Vec3 a(552.8f, 0, 0), b(0, 0, 559.2f), c(549.6f, 0, 559.2f);  // the floor's triangle under the origin
  float t = 0.0f;
  EXPECT_FALSE(triangleHit(up, a, b, c, t)) << "hit at t = " << t;
  // The same ray reversed meets the floor at t = 1e-7 / 0.1749.
  const Ray down{up.origin, 0.0f, -up.direction};
  ASSERT_TRUE(triangleHit(down, a, b, c, t));
  EXPECT_NEAR(t, 1.00000008e-07 / 0.174909338, 1e-12);
}

TEST(GpuBvh, RayInATrianglesPlaneMissesIt) {
  // Along the edge v1 -> v2 (direction exactly v2 - v1, from before v1): in
  // the plane, so the determinant is zero in exact arithmetic and Embree and
  // exact arithmetic miss; the double edge functions were rounding noise that
  // made a hit at v1 (found on a random soup of 1M triangles).
  const Vec3 v0(-0.280633092f, 1.11753464f, -0.906395555f), v1(-0.134002239f, 1.37921154f, -0.0551753044f),
      v2(-0.294486105f, 1.41602695f, -0.461619198f);
  const Ray along{Vec3(-0.053760305f, 1.36080384f, 0.148046643f), 0.0f,
                  Vec3(-0.160483867f, 0.0368154049f, -0.406443894f)};
  ASSERT_EQ(along.direction, v2 - v1);
  float t = 0.0f;
  EXPECT_FALSE(triangleHit(along, v0, v1, v2, t)) << "hit at t = " << t;
}

TEST(GpuBvh, EmptyInputBuildsARootThatEveryRayMisses) {
  const GpuBvh bvh = build({});
  ASSERT_EQ(bvh.nodes.size(), 1u);
  EXPECT_EQ(traceClosestOnHost(bvh, {Ray{Vec3(0.0f), 0.0f, Vec3(0, 0, 1)}})[0].triangle, GpuHit::kNoHit);
  EXPECT_EQ(traceAnyOnHost(bvh, {Ray{Vec3(0.0f), 0.0f, Vec3(0, 0, 1)}})[0], 0);
}

/// Every triangle in exactly one leaf, inside the box its parent gives that
/// leaf, with the leaf-end flag on the leaf's last triangle.
void expectSoundTree(const GpuBvh& bvh, std::size_t triangles) {
  EXPECT_EQ(bvh.stats.triangles, triangles);
  EXPECT_EQ(bvh.stats.nodes + 1, bvh.stats.leaves);  // a full binary tree
  EXPECT_LE(bvh.stats.maxDepth, kMaxBvhDepth);
  std::vector<int> seen(bvh.triangles.size(), 0);
  for (const GpuBvhNode& node : bvh.nodes) {
    const float* xy[2] = {&node.xy0.x, &node.xy1.x};
    const float z[2][2] = {{node.z01.x, node.z01.y}, {node.z01.z, node.z01.w}};
    const std::int32_t links[2] = {std::bit_cast<std::int32_t>(node.children.x), std::bit_cast<std::int32_t>(node.children.y)};
    const std::int32_t counts[2] = {std::bit_cast<std::int32_t>(node.children.z), std::bit_cast<std::int32_t>(node.children.w)};
    for (int c = 0; c < 2; ++c) {
      if (links[c] >= 0) {
        EXPECT_EQ(counts[c], 0);
        continue;
      }
      const std::int32_t first = ~links[c];
      for (std::int32_t i = first; i < first + counts[c]; ++i) {
        ++seen[std::size_t(i)];
        const GpuTriangle& t = bvh.triangles[std::size_t(i)];
        EXPECT_EQ(std::bit_cast<std::uint32_t>(t.v1.w), i == first + counts[c] - 1 ? 1u : 0u) << "leaf end flag";
        for (const Float4* v : {&t.v0, &t.v1, &t.v2}) {
          EXPECT_TRUE(v->x >= xy[c][0] && v->x <= xy[c][1] && v->y >= xy[c][2] && v->y <= xy[c][3] &&
                      v->z >= z[c][0] && v->z <= z[c][1]);
        }
      }
    }
  }
  for (int s : seen) ASSERT_EQ(s, 1);
}

TEST(GpuBvh, EveryTriangleSitsInExactlyOneLeafInsideItsParentsBox) {
  const Scene scene = makeTriangleSoupScene(5000, 3);
  const TriangleSoup soup = flattenScene(scene);
  const GpuBvh bvh = build(soup.vertices);
  expectSoundTree(bvh, 5000);
  // Device bytes: 48 per triangle plus 64 per node.
  EXPECT_EQ(bvh.stats.deviceBytes(), bvh.nodes.size() * 64 + bvh.triangles.size() * 48);
}

/// A row of `count` unit-ish triangles along x at spacing `step`, scaled by `scale`:
/// triangle k spans x in [k, k + 0.5] * step * scale, facing +z.
std::vector<Vec3> rowOfTriangles(int count, float step, float scale) {
  std::vector<Vec3> v;
  for (int k = 0; k < count; ++k) {
    const float x0 = float(k) * step * scale, x1 = x0 + 0.5f * step * scale;
    v.insert(v.end(), {Vec3(x0, 0.0f, 0.0f), Vec3(x1, 0.0f, 0.0f), Vec3(x0, 0.5f * step * scale, 0.0f)});
  }
  return v;
}

// At the ends of float's range the centroid sum, the binning's (c - lo) * bins
// / extent and the SAH's areas overflow or underflow; each once turned a bin
// index into NaN (a crash) or every split into a tie (a list, not a tree).
// (No ray is traced there: the triangle test's products of coordinates
// themselves overflow or underflow at these scales, in any float tracer.)
TEST(GpuBvh, CoordinatesNearFloatMaxBuildATree) {
  // Triangles 1e37 apart, ending near 3e38: lo + hi of a box overflows float.
  const GpuBvh bvh = build(rowOfTriangles(30, 1e37f, 1.0f));
  expectSoundTree(bvh, 30);
  EXPECT_LE(bvh.stats.maxDepth, 6);  // split by the SAH, not halved as a list
}

TEST(GpuBvh, CentroidExtentsNearFloatMinBuildATree) {
  // Triangles 1e-37 apart: bins / extent is past float's range.
  const GpuBvh bvh = build(rowOfTriangles(40, 1e-37f, 1.0f));
  expectSoundTree(bvh, 40);
  EXPECT_LE(bvh.stats.maxDepth, 6);
}

TEST(GpuBvh, TreeShapeDoesNotDependOnTheSceneScale) {
  // The same 2000 triangles at scale 1 and 1e25 (areas near 1e50 in float are
  // inf): the SAH must make the same splits, so the same tree.
  Pcg32 rng(5, 1);
  std::vector<Vec3> unit;
  for (int t = 0; t < 2000; ++t) {
    const Vec3 c(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
    for (int k = 0; k < 3; ++k) unit.push_back(c + 0.01f * Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()));
  }
  std::vector<Vec3> huge = unit;
  for (Vec3& p : huge) p *= 1.0e25f;  // a power of ten, not of two: rounding may move a centroid across a bin edge
  const GpuBvh a = build(unit), b = build(huge);
  EXPECT_NEAR(double(b.stats.nodes), double(a.stats.nodes), 0.02 * double(a.stats.nodes));
  EXPECT_LE(b.stats.maxDepth, a.stats.maxDepth + 2);
  EXPECT_NEAR(b.stats.sahCost, a.stats.sahCost, 0.02 * a.stats.sahCost);
}

TEST(GpuBvh, RaysThroughASharedEdgeOrVertexAlwaysHit) {
  // A fan of 8 triangles around the origin in the plane z = 0: every ray
  // straight down through a point of a shared edge (or the shared vertex)
  // must hit one of them, at t = 1 exactly.
  std::vector<Vec3> vertices;
  constexpr int kFan = 8;
  for (int k = 0; k < kFan; ++k) {
    const float a0 = 6.2831853f * float(k) / kFan, a1 = 6.2831853f * float(k + 1) / kFan;
    vertices.insert(vertices.end(), {Vec3(0.0f), Vec3(std::cos(a0), std::sin(a0), 0.0f), Vec3(std::cos(a1), std::sin(a1), 0.0f)});
  }
  const GpuBvh bvh = build(vertices);
  std::vector<Ray> rays;
  for (int k = 0; k < kFan; ++k) {
    for (int s = 0; s <= 16; ++s) {
      const Vec3 onEdge = (float(s) / 17.0f) * vertices[std::size_t(3 * k + 1)];
      rays.push_back({onEdge + Vec3(0.0f, 0.0f, 1.0f), 0.0f, Vec3(0.0f, 0.0f, -1.0f)});
      rays.push_back({onEdge + Vec3(0.3f, -0.2f, 1.0f), 0.0f, Vec3(-0.3f, 0.2f, -1.0f)});  // oblique, same point
    }
  }
  const std::vector<GpuHit> hits = traceClosestOnHost(bvh, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_NE(hits[i].triangle, GpuHit::kNoHit) << "ray " << i << " fell through a shared edge";
    EXPECT_NEAR(hits[i].t, 1.0f, 1e-6f);
  }
}

/// Closest hits of `rays`: Embree's against the GPU layout's (on the host),
/// every mismatch (up to `cap`) re-decided in double precision.
HitComparison closestAgainstEmbree(const EmbreeScene& embree, const TriangleSoup& soup, const GpuBvh& bvh,
                                   const std::vector<Ray>& rays, std::size_t cap = 1000) {
  const std::vector<ReferenceHit> reference = embreeClosest(embree, soup, rays);
  const std::vector<GpuHit> hits = traceClosestOnHost(bvh, rays);
  HitComparison c = compareClosestHits(reference, hits);
  arbitrateClosestHits(c, soup.vertices, rays, reference, hits, cap);
  return c;
}

HitComparison occlusionAgainstEmbree(const EmbreeScene& embree, const TriangleSoup& soup, const GpuBvh& bvh,
                                     const std::vector<Ray>& rays, std::size_t cap = 1000) {
  const std::vector<std::uint8_t> reference = embreeOccluded(embree, rays);
  const std::vector<std::uint8_t> occluded = traceAnyOnHost(bvh, rays);
  HitComparison c = compareOcclusion(reference, occluded);
  arbitrateOcclusion(c, soup.vertices, rays, reference, occluded, cap);
  return c;
}

/// Primary, shadow, diffuse and hard rays on `scene`, GPU layout against
/// Embree. Every mismatch must be a tie, a rounding tie or Embree's error as
/// the double-precision arbiter (validation/exact_reference.h) decides it.
void expectAgreesWithEmbree(const Scene& scene, int imageSize, std::size_t hardCount) {
  const TriangleSoup soup = flattenScene(scene);
  ASSERT_EQ(soup.size(), scene.uniqueTriangleCount());
  const GpuBvh bvh = build(soup.vertices);
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  ASSERT_TRUE(built.ok()) << built.error().message;
  const EmbreeScene& embree = *built.value();

  const std::vector<Ray> primary = primaryRays(scene.camera, imageSize, imageSize);
  const std::vector<ReferenceHit> primaryHits = embreeClosest(embree, soup, primary);
  const HitComparison p = closestAgainstEmbree(embree, soup, bvh, primary);
  EXPECT_TRUE(p.acceptable()) << "primary: " << p.summary();

  const HitComparison d = closestAgainstEmbree(embree, soup, bvh, diffuseRays(soup, primary, primaryHits, 5));
  EXPECT_TRUE(d.acceptable()) << "diffuse: " << d.summary();

  const std::vector<Ray> shadow = shadowRays(soup, primary, primaryHits, scene.bounds(), 6);
  const HitComparison s = occlusionAgainstEmbree(embree, soup, bvh, shadow);
  EXPECT_TRUE(s.acceptable()) << "shadow: " << s.summary();
  // Any-hit and closest-hit must agree on whether something is there.
  const std::vector<GpuHit> shadowClosest = traceClosestOnHost(bvh, shadow);
  const std::vector<std::uint8_t> shadowAny = traceAnyOnHost(bvh, shadow);
  for (std::size_t i = 0; i < shadow.size(); ++i)
    ASSERT_EQ(shadowAny[i] != 0, shadowClosest[i].triangle != GpuHit::kNoHit) << "shadow ray " << i;

  // Rays leaving a surface (the renderer's secondary rays) and grazing rays.
  const HitComparison l =
      closestAgainstEmbree(embree, soup, bvh, hardRays(soup, HardRayKind::StartOnSurface, hardCount, 9));
  EXPECT_TRUE(l.acceptable()) << "rays leaving a surface: " << l.summary();
  const HitComparison g = closestAgainstEmbree(embree, soup, bvh, hardRays(soup, HardRayKind::Grazing, hardCount, 9));
  std::printf("  grazing rays: %s\n", g.summary().c_str());
  // Grazing a bumpy closed mesh, many rays pass two triangles at nearly one
  // distance, so fewer than 99.99% name the same one; every difference must
  // still be a tie, a rounding tie or Embree's error.
  EXPECT_EQ(g.candidateErrors + g.undecided, 0u) << "grazing: " << g.summary();
  EXPECT_GE(g.sameFraction() + double(g.ties) / double(g.rays), 0.998) << "grazing: " << g.summary();

  // At edges and vertices the two tests part ways on many rays (Embree's is
  // not watertight): too many to arbitrate every one by brute force here, so
  // the first few hundred are, and none of those may be our error.
  const HitComparison e =
      closestAgainstEmbree(embree, soup, bvh, hardRays(soup, HardRayKind::AtEdgeOrVertex, hardCount, 9), 300);
  std::printf("  rays at edges and vertices: %s\n", e.summary().c_str());
  EXPECT_EQ(e.candidateErrors, 0u) << "at edges and vertices: " << e.summary();
  const HitComparison a =
      occlusionAgainstEmbree(embree, soup, bvh, hardRays(soup, HardRayKind::AlongEdge, hardCount, 9), 300);
  std::printf("  along-edge rays, any hit: %s\n", a.summary().c_str());
  EXPECT_EQ(a.candidateErrors, 0u) << "along edges: " << a.summary();
}

TEST(GpuBvh, ClosedMeshIsWatertight) {
  // The bumpy sphere is star-shaped about its centre: a ray from outside
  // straight towards the centre crosses the surface exactly once. Aimed
  // through a point of an edge (and, every fourth ray, through a vertex) it
  // crosses there, between triangles, where a test that is not watertight
  // can slip through. (Rays from random origins at edges may merely touch a
  // silhouette edge; those are legitimately missed, so they are not used here.)
  const Scene scene = makeBumpySphereScene(100000);
  const TriangleSoup soup = flattenScene(scene);
  const GpuBvh bvh = build(soup.vertices);
  Pcg32 rng(12, 3);
  std::vector<Ray> rays;
  for (int i = 0; i < 20000; ++i) {
    const std::size_t t = rng.nextU32() % soup.size();
    const Vec3 a = soup.vertices[3 * t + rng.nextU32() % 3];
    const Vec3 b = soup.vertices[3 * t + (rng.nextU32() % 3)];
    const Vec3 p = i % 4 == 0 ? a : a + rng.nextFloat() * (b - a);
    rays.push_back({3.0f * p, 0.0f, -p, kInfinity});  // crosses near t = 2: (3p - 2p) = p
  }
  const std::vector<std::uint8_t> occluded = traceAnyOnHost(bvh, rays);
  const std::vector<GpuHit> hits = traceClosestOnHost(bvh, rays);
  std::size_t leaks = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    leaks += (occluded[i] == 0) + (hits[i].triangle == GpuHit::kNoHit);
    if (hits[i].triangle != GpuHit::kNoHit) {
      EXPECT_NEAR(hits[i].t, 2.0f, 2e-3f) << "ray " << i;
    }
  }
  EXPECT_EQ(leaks, 0u);
}

TEST(GpuBvhVsEmbree, RandomTriangleSoup) { expectAgreesWithEmbree(makeTriangleSoupScene(100000, 1), 256, 20000); }

TEST(GpuBvhVsEmbree, ClosedMeshOf100kTriangles) { expectAgreesWithEmbree(makeBumpySphereScene(100000), 256, 20000); }

TEST(GpuBvhVsEmbree, CornellBox) {
  Diagnostics diagnostics;
  // The environment may name the checkout, for binaries built elsewhere (tools/gpu_validate.sh --prebuilt).
  const char* root = std::getenv("PENUMBRA_SOURCE_DIR");
  Result<Scene> scene = loadScene(std::string(root ? root : PENUMBRA_SOURCE_DIR) + "/scenes/cornell-box.json", diagnostics);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  expectAgreesWithEmbree(scene.value(), 256, 20000);
}

}  // namespace
}  // namespace penumbra::cuda
