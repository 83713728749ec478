// The 8-wide compressed BVH on the host: its quantised boxes against the
// exact boxes of the triangles beneath them, its structure, and its traversal
// against the binary layout's (same code for the tests, another tree) and Embree.
#include "cuda/bvh_wide.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "cuda/bvh_wide_traverse.h"
#include "cuda/hit_compare.h"
#include "cuda/ray_sets.h"
#include "cuda/test_scenes.h"
#include "embree_reference.h"
#include "gpu_test_support.h"
#include "engine/rng.h"

namespace penumbra::cuda {
namespace {

GpuBvh buildBinary(const std::vector<Vec3>& vertices) {
  Result<GpuBvh> bvh = buildGpuBvh(vertices);
  EXPECT_TRUE(bvh.ok());
  return std::move(bvh).value();
}

/// Both ways of making the wide leaves: the binary tree's, and subtrees of up to 4 triangles merged.
constexpr int kMergeVariants[] = {0, 4};

GpuWideBvh buildWide(const GpuBvh& binary, int mergeLeavesUpTo = 0) {
  Result<GpuWideBvh> wide = buildGpuWideBvh(binary, {mergeLeavesUpTo});
  EXPECT_TRUE(wide.ok()) << (wide.ok() ? "" : wide.error().message);
  return std::move(wide).value();
}

TriangleSoup soupOf(const std::vector<Vec3>& vertices) {
  TriangleSoup soup;
  soup.vertices = vertices;
  for (std::uint32_t t = 0; t < vertices.size() / 3; ++t) soup.sources.push_back({TriangleOrigin::MeshInstance, 0, t});
  soup.firstTriangleOfGeometry = {0};
  return soup;
}

/// Triangles of every scale at once: ordinary ones in [-1, 1]^3, huge ones
/// (`huge` across and away), tiny ones (1e-30 across, and some near the subnormal range), flat
/// ones in axis planes, lines and points; `extremes` adds a few near FLT_MAX.
/// Traversal tests use a milder `huge` and `nearZero`: buildGpuBvh divides by
/// centroid extents (which must stay above 16 / FLT_MAX, else it crashes) and
/// its float surface areas overflow past about 1e19 (its tree then halves lists
/// in input order, correct but spatially useless, walked by brute force).
std::vector<Vec3> extremeSoup(std::size_t count, std::uint64_t seed, bool extremes, float huge = 1e30f,
                              float nearZero = 1e-36f) {
  Pcg32 rng(seed, 5);
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * rng.nextFloat(); };
  auto point = [&](float scale) { return scale * Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)); };
  std::vector<Vec3> v;
  for (std::size_t t = 0; t < count; ++t) {
    const Vec3 c = point(1.0f);
    switch (t % 7) {
      case 0: case 1: {
        const float size = 0.002f * std::pow(250.0f, rng.nextFloat());
        v.insert(v.end(), {c + point(size), c + point(size), c + point(size)});
        break;
      }
      case 2: {
        const Vec3 h = point(huge);
        v.insert(v.end(), {h + point(0.1f * huge), h + point(0.1f * huge), h + point(0.1f * huge)});
        break;
      }
      case 3: {
        const Vec3 s = t % 2 ? c : point(nearZero);  // near 0 the offsets may be subnormal
        const float size = t % 2 ? 1e-30f : 0.01f * nearZero;
        v.insert(v.end(), {s + point(size), s + point(size), s + point(size)});
        break;
      }
      case 4: {  // flat in z, then in x
        const float size = 0.2f * rng.nextFloat();
        Vec3 a = c + point(size), b = c + point(size), d = c + point(size);
        if (t % 2) a.z = b.z = d.z = c.z;
        else a.x = b.x = d.x = c.x;
        v.insert(v.end(), {a, b, d});
        break;
      }
      case 5: {  // a segment along y: a box flat in two axes
        v.insert(v.end(), {c, c + Vec3(0, 0.1f, 0), c + Vec3(0, 0.05f, 0)});
        break;
      }
      default: v.insert(v.end(), {c, c, c});  // a point
    }
  }
  if (extremes) {
    // Boxes 4e38 across, past FLT_MAX: the top planes decode to +inf. (No
    // triangle's lo + hi overflows, which buildGpuBvh's centroids need.)
    const float big = 2.0e38f;
    v.insert(v.end(), {Vec3(-big, 0, 0), Vec3(big, 1, 0), Vec3(0, -big, big)});
    v.insert(v.end(), {Vec3(big, 0.5f * big, 0), Vec3(-0.5f * big, big, -big), Vec3(0, 0, 1)});
    v.insert(v.end(), {Vec3(1e38f, 1e38f, 1e38f), Vec3(1e38f, 1e38f, -1e38f), Vec3(-1e38f, 1e38f, 1e38f)});
  }
  return v;
}

TEST(GpuWideBvh, SortingNetworkSortsEveryZeroOneInput) {
  // By the 0-1 principle a comparator network that sorts all 256 0-1 inputs sorts every input.
  for (int bits = 0; bits < 256; ++bits) {
    float key[8];
    std::int32_t ref[8];
    for (int i = 0; i < 8; ++i) key[i] = float((bits >> i) & 1), ref[i] = i;
    detail::sortEight(key, ref);
    for (int i = 0; i < 7; ++i) ASSERT_LE(key[i], key[i + 1]) << "input " << bits;
    for (int i = 0; i < 8; ++i) ASSERT_EQ(key[i], float((bits >> ref[i]) & 1)) << "a reference left its key";
  }
  float key[8] = {5, 3, 7, 1, 0, 6, 2, 4};
  std::int32_t ref[8] = {50, 30, 70, 10, 0, 60, 20, 40};
  detail::sortEight(key, ref);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(ref[i], 10 * i);
}

TEST(GpuWideBvh, SingleTriangleHitHasClosedFormDistanceAndBarycentrics) {
  const GpuWideBvh wide = buildWide(buildBinary({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}));
  ASSERT_EQ(wide.nodes.size(), 1u);
  ASSERT_EQ(wide.triangles.size(), 1u);
  const std::vector<GpuHit> hits = traceClosestWideOnHost(
      wide, {Ray{Vec3(0.25f, 0.5f, 2.0f), 0.0f, Vec3(0, 0, -1)}, Ray{Vec3(0.6f, 0.6f, 2.0f), 0.0f, Vec3(0, 0, -1)},
             Ray{Vec3(0.2f, 0.2f, 2.0f), 0.0f, Vec3(0, 0, -1), 1.5f}});
  ASSERT_EQ(hits[0].triangle, 0u);
  EXPECT_FLOAT_EQ(hits[0].t, 2.0f);
  EXPECT_FLOAT_EQ(hits[0].u, 0.25f);
  EXPECT_FLOAT_EQ(hits[0].v, 0.5f);
  EXPECT_EQ(hits[1].triangle, GpuHit::kNoHit);  // outside x + y = 1
  EXPECT_EQ(hits[2].triangle, GpuHit::kNoHit);  // beyond tMax
  EXPECT_EQ(traceAnyWideOnHost(wide, {Ray{Vec3(0.25f, 0.5f, 2.0f), 0.0f, Vec3(0, 0, -1)}})[0], 1);
}

TEST(GpuWideBvh, EmptyInputBuildsARootThatEveryRayMisses) {
  const GpuWideBvh wide = buildWide(buildBinary({}));
  ASSERT_EQ(wide.nodes.size(), 1u);
  EXPECT_EQ(traceClosestWideOnHost(wide, {Ray{Vec3(0.0f), 0.0f, Vec3(0, 0, 1)}})[0].triangle, GpuHit::kNoHit);
  EXPECT_EQ(traceAnyWideOnHost(wide, {Ray{Vec3(0.0f), 0.0f, Vec3(0, 0, 1)}})[0], 0);
}

/// Every structural promise of the layout, and the boxes: each slot's decoded
/// box (decoded here with ldexp, independently of the traversal's decoder,
/// and compared with it bit for bit) contains every vertex beneath the slot.
void expectSoundLayout(const std::vector<Vec3>& vertices, const GpuWideBvh& wide, int maxLeaf);

void expectSoundLayout(const std::vector<Vec3>& vertices, int maxLeaf = BvhBuildOptions{}.maxLeafTriangles) {
  const GpuBvh binary = buildBinary(vertices);
  for (int merge : kMergeVariants) {
    SCOPED_TRACE(merge ? "leaves merged up to 4 triangles" : "binary leaves");
    expectSoundLayout(vertices, buildWide(binary, merge), std::max(maxLeaf, merge));
  }
}

void expectSoundLayout(const std::vector<Vec3>& vertices, const GpuWideBvh& wide, int maxLeaf) {
  const std::size_t n = vertices.size() / 3;
  ASSERT_EQ(wide.triangles.size(), n);
  EXPECT_LE(wide.stats.worstCaseStack, kWideStackSize);
  std::vector<int> seenTriangle(n, 0), seenNode(wide.nodes.size(), 0);
  struct Extent {
    float lo[3] = {kInfinity, kInfinity, kInfinity}, hi[3] = {-kInfinity, -kInfinity, -kInfinity};
    void add(const Float4& p) {
      const float c[3] = {p.x, p.y, p.z};
      for (int a = 0; a < 3; ++a) lo[a] = std::fmin(lo[a], c[a]), hi[a] = std::fmax(hi[a], c[a]);
    }
    void add(const Extent& e) {
      for (int a = 0; a < 3; ++a) lo[a] = std::fmin(lo[a], e.lo[a]), hi[a] = std::fmax(hi[a], e.hi[a]);
    }
  };
  std::size_t checkedSlots = 0, checkedLeaves = 0, uncovered = 0, loose = 0;
  // Post-order walk: the exact extent of each subtree, checked against the parent's planes.
  std::function<Extent(std::uint32_t, int)> visit = [&](std::uint32_t index, int depth) -> Extent {
    EXPECT_LE(depth, wide.stats.maxDepth);
    ++seenNode[index];
    const GpuWideNode& node = wide.nodes[index];
    const detail::WideNodeWords words = detail::loadWideNode(node);
    Extent all;
    int used = 0;
    for (int s = 0; s < kWideArity; ++s) {
      if (node.meta[s] == kWideEmptySlot) {
        EXPECT_EQ((node.innerMask >> s) & 1, 0);
        continue;
      }
      EXPECT_EQ(used, s) << "a used slot after an unused one: the traversal stops at the first unused slot";
      ++used;
      Extent exact;
      if ((node.innerMask >> s) & 1) {
        exact = visit(node.childBase + node.meta[s], depth + 1);
      } else {
        ++checkedLeaves;
        int size = 0;
        for (std::uint32_t i = node.triangleBase + node.meta[s];; ++i) {
          const GpuTriangle& t = wide.triangles[i];
          const std::uint32_t id = std::bit_cast<std::uint32_t>(t.v0.w);
          ++seenTriangle[id];
          // The stored triangle is the input's triangle of that id.
          EXPECT_EQ(t.v0.x, vertices[3 * id].x);
          EXPECT_EQ(t.v2.z, vertices[3 * id + 2].z);
          exact.add(t.v0), exact.add(t.v1), exact.add(t.v2);
          ++size;
          if (std::bit_cast<std::uint32_t>(t.v1.w) != 0) break;
        }
        EXPECT_LE(size, maxLeaf);
      }
      const detail::WideChildBox decoded = detail::decodeWideChild(words, s);
      for (int a = 0; a < 3; ++a) {
        const int e = int(node.exponent[a]) - 127;
        const float lo = node.origin[a] + std::ldexp(float(node.planes[2 * a][s]), e);
        const float hi = node.origin[a] + std::ldexp(float(node.planes[2 * a + 1][s]), e);
        EXPECT_EQ(std::bit_cast<std::uint32_t>(lo), std::bit_cast<std::uint32_t>(decoded.lo[a]));
        EXPECT_EQ(std::bit_cast<std::uint32_t>(hi), std::bit_cast<std::uint32_t>(decoded.hi[a]));
        uncovered += !(lo <= exact.lo[a]) + !(hi >= exact.hi[a]);
        // And not loose by more than rounding: within two steps of the exact planes where the steps are finite.
        const float step = std::ldexp(1.0f, e);
        if (std::isfinite(255.0f * step) && std::isfinite(exact.hi[a]) && std::fabs(exact.hi[a]) < 1e37f) {
          loose += !(lo >= exact.lo[a] - 2.0f * step - std::fabs(exact.lo[a]) * 1e-6f);
          loose += !(hi <= exact.hi[a] + 2.0f * step + std::fabs(exact.hi[a]) * 1e-6f);
        }
      }
      ++checkedSlots;
      all.add(exact);
    }
    EXPECT_GE(used, index == 0 ? 1 : 2) << "node " << index;
    return all;
  };
  visit(0, 0);
  EXPECT_EQ(uncovered, 0u) << "decoded planes inside the exact box";
  EXPECT_EQ(loose, 0u) << "decoded planes more than two steps outside the exact box";
  for (std::size_t t = 0; t < n; ++t) ASSERT_EQ(seenTriangle[t], 1) << "triangle " << t;
  for (std::size_t i = 0; i < seenNode.size(); ++i) ASSERT_EQ(seenNode[i], 1) << "node " << i;
  EXPECT_EQ(checkedLeaves, wide.stats.leaves);
  EXPECT_EQ(checkedSlots, wide.stats.leaves + wide.stats.innerChildren);
  EXPECT_EQ(wide.stats.innerChildren + 1, wide.nodes.size());
  EXPECT_EQ(wide.deviceBytes(), wide.nodes.size() * 80 + n * 48);
}

TEST(GpuWideBvh, DecodedBoxesContainTheExactBoxesOfARandomSoup) { expectSoundLayout(extremeSoup(30000, 1, false)); }

TEST(GpuWideBvh, DecodedBoxesContainTheExactBoxesNearTheFloatRange) { expectSoundLayout(extremeSoup(3000, 2, true)); }

TEST(GpuWideBvh, DecodedBoxesContainTheExactBoxesOfAClosedMesh) {
  expectSoundLayout(flattenScene(makeBumpySphereScene(20000)).vertices);
}

TEST(GpuWideBvh, FlatAndCoincidentTriangles) {
  // All in the plane z = 0, many at one spot: every box is flat in z, and
  // the builder splits coincident centroids by halves.
  std::vector<Vec3> v;
  for (int i = 0; i < 200; ++i) v.insert(v.end(), {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  for (int i = 0; i < 200; ++i) v.insert(v.end(), {Vec3(i, 0, 0), Vec3(i + 1, 0, 0), Vec3(i, 1, 0)});
  expectSoundLayout(v);
  const GpuWideBvh wide = buildWide(buildBinary(v));
  const std::vector<GpuHit> hits = traceClosestWideOnHost(wide, {Ray{Vec3(150.25f, 0.5f, 1.0f), 0.0f, Vec3(0, 0, -1)}});
  EXPECT_EQ(hits[0].triangle, 350u);
  EXPECT_EQ(hits[0].t, 1.0f);
}

/// Rays where the wide and the binary traversal differ: another triangle
/// unless at exactly the same distance (closest), or another answer (any).
std::size_t closestDifferences(const std::vector<GpuHit>& binary, const std::vector<GpuHit>& wide, std::size_t& first) {
  std::size_t differences = 0;
  first = std::size_t(-1);
  for (std::size_t i = 0; i < binary.size(); ++i) {
    const GpuHit& a = binary[i];
    const GpuHit& b = wide[i];
    const bool same = a.triangle == b.triangle &&
                      std::bit_cast<std::uint32_t>(a.t) == std::bit_cast<std::uint32_t>(b.t) && a.u == b.u && a.v == b.v;
    const bool exactTie = a.triangle != GpuHit::kNoHit && b.triangle != GpuHit::kNoHit && a.t == b.t;
    if (!same && !exactTie && differences++ == 0) first = i;
  }
  return differences;
}

void expectSameAnswersAsBinary(const TriangleSoup& soup, const Camera& camera, const Bounds3& bounds,
                               int mergeLeavesUpTo) {
  const GpuBvh binary = buildBinary(soup.vertices);
  const GpuWideBvh wide = buildWide(binary, mergeLeavesUpTo);
  const std::vector<Ray> primary = primaryRays(camera, 192, 192);
  const std::vector<GpuHit> primaryHits = traceClosestOnHost(binary, primary);
  const std::vector<ReferenceHit> reference = asReferenceHits(primaryHits);
  struct Batch {
    const char* name;
    std::vector<Ray> rays;
    bool alongEdge = false;
  };
  const std::vector<Batch> batches = {
      {"primary", primary},
      {"shadow", shadowRays(soup, primary, reference, bounds, 3)},
      {"diffuse", diffuseRays(soup, primary, reference, 4)},
      {"start on surface", hardRays(soup, HardRayKind::StartOnSurface, 10000, 5)},
      {"grazing", hardRays(soup, HardRayKind::Grazing, 10000, 5)},
      {"at edge or vertex", hardRays(soup, HardRayKind::AtEdgeOrVertex, 10000, 5)},
      {"along edge", hardRays(soup, HardRayKind::AlongEdge, 10000, 5), true},
  };
  for (const Batch& b : batches) {
    std::size_t first = 0;
    const std::vector<GpuHit> hb = traceClosestOnHost(binary, b.rays), hw = traceClosestWideOnHost(wide, b.rays);
    const std::size_t closest = closestDifferences(hb, hw, first);
    const std::vector<std::uint8_t> anyBinary = traceAnyOnHost(binary, b.rays), anyWide = traceAnyWideOnHost(wide, b.rays);
    if (b.alongEdge) {
      // In the triangle's plane t is not defined on that triangle: its test
      // returns some t along the edge, which need not lie in the triangle's
      // box (and the slab test of a box flat in that plane is entered at
      // t <= 0 only), so whether and where such a triangle is hit depends on
      // the boxes around it, which differ between the layouts. As in
      // bvh_build_test.cpp only the any-hit answers are held to a rule: every
      // difference is re-decided in double precision (cuda/exact_reference.h),
      // and none may be the wide layout's error. The closest hits are printed.
      HitComparison c = compareClosestHits(asReferenceHits(hb), hw);
      // Every difference is arbitrated (no cap): on the Cornell box's shared
      // edges of perpendicular walls they are many, and cheap to decide.
      arbitrateClosestHits(c, soup.vertices, b.rays, asReferenceHits(hb), hw, b.rays.size());
      HitComparison a = compareOcclusion(anyBinary, anyWide);
      arbitrateOcclusion(a, soup.vertices, b.rays, anyBinary, anyWide, b.rays.size());
      EXPECT_EQ(a.candidateErrors + a.undecided, 0u) << "along edge, any hit: " << a.summary();
      std::printf("  along edge, merge %d: closest %s\n    any hit %s\n", mergeLeavesUpTo, c.summary().c_str(),
                  a.summary().c_str());
      continue;
    } else {
      EXPECT_EQ(closest, 0u) << b.name << ": closest hits differ on " << closest << " of " << b.rays.size()
                             << " rays, first ray " << first;
    }
    std::size_t any = 0;
    for (std::size_t i = 0; i < b.rays.size(); ++i) any += anyBinary[i] != anyWide[i];
    EXPECT_EQ(any, 0u) << b.name << ": any-hit answers differ on " << any << " of " << b.rays.size() << " rays";
  }
}

TEST(GpuWideBvhVsBinary, ClosedMesh) {
  const Scene scene = makeBumpySphereScene(100000);
  for (int merge : kMergeVariants) expectSameAnswersAsBinary(flattenScene(scene), scene.camera, scene.bounds(), merge);
}

// Few triangles, so the merged collapse makes a root of mixed leaves and inner
// children: the layout the device run found wrong (2 nodes of 6 children).
TEST(GpuWideBvhVsBinary, CornellBox) {
  const Scene scene = test::cornellBox();
  for (int merge : kMergeVariants) expectSameAnswersAsBinary(flattenScene(scene), scene.camera, scene.bounds(), merge);
}

TEST(GpuWideBvhVsBinary, RandomSoup) {
  const Scene scene = makeTriangleSoupScene(50000, 4);
  for (int merge : kMergeVariants) expectSameAnswersAsBinary(flattenScene(scene), scene.camera, scene.bounds(), merge);
}

TEST(GpuWideBvhVsBinary, SoupOfEveryScale) {
  const Scene scene = makeTriangleSoupScene(1, 1);  // for its camera, which looks at [-1, 1]^3
  expectSameAnswersAsBinary(soupOf(extremeSoup(8000, 6, false, 1e12f, 1e-25f)), scene.camera,
                            Bounds3{Vec3(-1.0f), Vec3(1.0f)}, 4);
}

TEST(GpuWideBvhVsEmbree, ClosedMesh) {
  const Scene scene = makeBumpySphereScene(100000);
  const TriangleSoup soup = flattenScene(scene);
  const GpuWideBvh wide = buildWide(buildBinary(soup.vertices));
  Result<std::unique_ptr<EmbreeScene>> built = EmbreeScene::build(scene);
  ASSERT_TRUE(built.ok()) << built.error().message;
  const EmbreeScene& embree = *built.value();
  const std::vector<Ray> primary = primaryRays(scene.camera, 256, 256);
  const std::vector<ReferenceHit> primaryHits = embreeClosest(embree, soup, primary);
  std::vector<Ray> rays = primary;
  const std::vector<Ray> diffuse = diffuseRays(soup, primary, primaryHits, 7);
  rays.insert(rays.end(), diffuse.begin(), diffuse.end());
  const std::vector<ReferenceHit> reference = embreeClosest(embree, soup, rays);
  const std::vector<GpuHit> hits = traceClosestWideOnHost(wide, rays);
  HitComparison c = compareClosestHits(reference, hits);
  arbitrateClosestHits(c, soup.vertices, rays, reference, hits);
  EXPECT_TRUE(c.acceptable()) << "primary and diffuse: " << c.summary();
  const std::vector<Ray> shadow = shadowRays(soup, primary, primaryHits, scene.bounds(), 8);
  const std::vector<std::uint8_t> shadowReference = embreeOccluded(embree, shadow);
  const std::vector<std::uint8_t> occluded = traceAnyWideOnHost(wide, shadow);
  HitComparison s = compareOcclusion(shadowReference, occluded);
  arbitrateOcclusion(s, soup.vertices, shadow, shadowReference, occluded);
  EXPECT_TRUE(s.acceptable()) << "shadow: " << s.summary();
}

TEST(GpuWideBvh, DeepBinaryTreeStaysWithinTheStackBound) {
  // Nested triangles of sizes 2^-k about one corner: centroids crowd towards
  // it, so the SAH peels few triangles per split and the binary tree is deep.
  // (Not below 2^-90: buildGpuBvh's binning divides by the centroids'
  // extent, which must stay above 16 / FLT_MAX.)
  std::vector<Vec3> v;
  for (int k = 0; k < 90; ++k)
    for (int j = 0; j < 3; ++j) {
      const float s = std::ldexp(1.0f, -k) * (1.0f + 0.1f * float(j));
      v.insert(v.end(), {Vec3(0.0f), Vec3(s, 0.0f, 0.01f * s), Vec3(0.0f, s, 0.02f * s)});
    }
  const GpuBvh binary = buildBinary(v);
  const GpuWideBvh wide = buildWide(binary);
  std::printf("  binary depth %d, wide depth %d, worst-case stack %d of %d\n", binary.stats.maxDepth,
              wide.stats.maxDepth, wide.stats.worstCaseStack, kWideStackSize);
  EXPECT_LE(wide.stats.worstCaseStack, kWideStackSize);
  expectSoundLayout(v, kMaxWideLeafTriangles);
  Pcg32 rng(3, 1);
  std::vector<Ray> rays;
  for (int i = 0; i < 2000; ++i) {
    const float s = std::ldexp(1.0f, -int(rng.nextU32() % 90));
    rays.push_back({Vec3(0.3f * s * rng.nextFloat(), 0.3f * s * rng.nextFloat(), 1.0f), 0.0f, Vec3(0, 0, -1)});
  }
  std::size_t first = 0;
  EXPECT_EQ(closestDifferences(traceClosestOnHost(binary, rays), traceClosestWideOnHost(wide, rays), first), 0u);
}

TEST(GpuWideBvh, MillionTriangleMeshStatsAndHostSpeed) {
  const Scene scene = makeBumpySphereScene(1000000);
  const TriangleSoup soup = flattenScene(scene);
  const GpuBvh binary = buildBinary(soup.vertices);
  std::printf("  binary: %zu nodes, %.1f bytes/triangle (nodes %.1f), depth %d, built in %.2f s\n", binary.stats.nodes,
              binary.stats.bytesPerTriangle(), double(binary.nodes.size() * sizeof(GpuBvhNode)) / double(soup.size()),
              binary.stats.maxDepth, binary.stats.buildSeconds);
  const std::vector<Ray> primary = primaryRays(scene.camera, 256, 256);
  const std::vector<ReferenceHit> reference = asReferenceHits(traceClosestOnHost(binary, primary));
  const std::vector<Ray> shadow = shadowRays(soup, primary, reference, scene.bounds(), 3);
  const std::vector<Ray> diffuse = diffuseRays(soup, primary, reference, 4);
  auto mrays = [](std::size_t n, auto&& trace) {
    const auto start = std::chrono::steady_clock::now();
    trace();
    return double(n) / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() * 1e-6;
  };
  std::printf("  host, one thread, binary: primary %.2f, shadow %.2f, diffuse %.2f Mrays/s\n",
              mrays(primary.size(), [&] { (void)traceClosestOnHost(binary, primary); }),
              mrays(shadow.size(), [&] { (void)traceAnyOnHost(binary, shadow); }),
              mrays(diffuse.size(), [&] { (void)traceClosestOnHost(binary, diffuse); }));
  for (int merge : kMergeVariants) {
    const GpuWideBvh wide = buildWide(binary, merge);
    std::printf("  wide, merge %d: %zu nodes, %.2f children/node, %zu leaves, %.1f bytes/triangle (nodes %.1f), "
                "depth %d, worst-case stack %d, collapsed in %.2f s\n",
                merge, wide.stats.nodes, wide.stats.averageChildren(), wide.stats.leaves, wide.bytesPerTriangle(),
                double(wide.nodes.size() * sizeof(GpuWideNode)) / double(soup.size()), wide.stats.maxDepth,
                wide.stats.worstCaseStack, wide.stats.buildSeconds);
    // Fewer node bytes than the binary layout's: 80 per wide node against 64 per binary node.
    EXPECT_LT(double(wide.nodes.size() * 80), 0.5 * double(binary.nodes.size() * 64));
    EXPECT_LT(wide.bytesPerTriangle(), binary.stats.bytesPerTriangle());
    std::printf("  host, one thread, wide, merge %d: primary %.2f, shadow %.2f, diffuse %.2f Mrays/s\n", merge,
                mrays(primary.size(), [&] { (void)traceClosestWideOnHost(wide, primary); }),
                mrays(shadow.size(), [&] { (void)traceAnyWideOnHost(wide, shadow); }),
                mrays(diffuse.size(), [&] { (void)traceClosestWideOnHost(wide, diffuse); }));
  }
}

}  // namespace
}  // namespace penumbra::cuda
