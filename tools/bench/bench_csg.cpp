// The cost of CSG ray casting per ray, single-threaded, on the evaluator the
// tracer calls (csg/csg_intersect.h): a plain sphere's closest hit against
// the same sphere as a one-leaf CSG tree, a lens (two spheres intersected),
// the box with a spherical cavity, and a chain of differences of growing
// depth (a box minus 1, 2, 4, ... spheres, nested left-deep so each level
// adds one leaf and one level), and the box with a cavity again with the box
// as a 12-triangle mesh leaf, and a sphere as a mesh leaf of ~2000 triangles
// (csg/mesh_leaf.h: all crossings of the line through the leaf's BVH). Rays: 4096 from random points on a sphere
// around the solid towards random points inside its box, about half hitting.
//
//   bench_csg [Google Benchmark flags], e.g. bench_csg --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <vector>

#include "csg/csg_intersect.h"
#include "csg/csg_mesh.h"
#include "engine/rng.h"

namespace penumbra {
namespace {

std::vector<Ray> raysTowards(const Bounds3& box, int count) {
  Pcg32 rng(1, 2);
  std::vector<Ray> rays;
  const Vec3 c = box.center();
  const float r = glm::length(box.diagonal());
  for (int i = 0; i < count; ++i) {
    const Vec3 from = c + 2.0f * r * glm::normalize(Vec3(rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f,
                                                         rng.nextFloat() - 0.5f) + Vec3(1e-6f));
    const Vec3 to = box.lower + Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * box.diagonal() * 1.5f -
                    0.25f * box.diagonal();
    rays.push_back(Ray{from, 0.0f, to - from, kInfinity});
  }
  return rays;
}

CsgSolid compiled(const CsgTree& t) { return std::move(compileCsg(t)).value(); }

/// Times hitsRay over every ray, the loop both the plain shape and the CSG
/// solids are measured with, so that their difference is the evaluator's.
template <class HitsRay>
void timeRays(benchmark::State& state, const std::vector<Ray>& rays, HitsRay hitsRay) {
  int hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (const Ray& r : rays) hits += hitsRay(r) ? 1 : 0;
    benchmark::DoNotOptimize(hits);
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(rays.size()));
  state.counters["hit%"] = 100.0 * hits / double(rays.size());
}

void BM_PlainSphere(benchmark::State& state) {
  const Shape sphere = Sphere{Vec3(0.0f), 1.0f};
  timeRays(state, raysTowards(shapeBounds(sphere), 4096), [&](const Ray& r) {
    SpanPoint hit;
    return closestHit(sphere, r, hit);
  });
}
BENCHMARK(BM_PlainSphere);

void traceSolid(benchmark::State& state, const CsgSolid& solid) {
  timeRays(state, raysTowards(solid.bounds, 4096), [&](const Ray& r) {
    CsgHit hit;
    return intersectCsg(solid, r, hit);
  });
}

void BM_CsgOneSphere(benchmark::State& state) {
  CsgTree t;
  t.addOperation(CsgOp::Union, {t.addShape(Sphere{Vec3(0.0f), 1.0f}, {}, 0)});
  traceSolid(state, compiled(t));
}
BENCHMARK(BM_CsgOneSphere);

void BM_CsgLens(benchmark::State& state) {
  CsgTree t;
  t.addOperation(CsgOp::Intersection,
                 {t.addShape(Sphere{Vec3(0.0f), 1.0f}, {}, 0), t.addShape(Sphere{Vec3(1.5f, 0, 0), 1.0f}, {}, 0)});
  traceSolid(state, compiled(t));
}
BENCHMARK(BM_CsgLens);

void BM_CsgBoxWithCavity(benchmark::State& state) {
  CsgTree t;
  t.addOperation(CsgOp::Difference,
                 {t.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, 0), t.addShape(Sphere{Vec3(0.0f), 0.7f}, {}, 0)});
  traceSolid(state, compiled(t));
}
BENCHMARK(BM_CsgBoxWithCavity);

/// The cube [-1, 1]^3 as 12 triangles over 8 corners, counter-clockwise seen from outside.
TriangleMesh cubeMesh() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back(Vec3((i & 1) ? 1.0f : -1.0f, (i & 2) ? 1.0f : -1.0f, (i & 4) ? 1.0f : -1.0f));
  m.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3};
  return m;
}

void BM_CsgMeshBoxWithCavity(benchmark::State& state) {
  CsgTree t;
  t.addOperation(CsgOp::Difference, {t.addMesh(cubeMesh(), {}, 0), t.addShape(Sphere{Vec3(0.0f), 0.7f}, {}, 0)});
  traceSolid(state, compiled(t));
}
BENCHMARK(BM_CsgMeshBoxWithCavity);

void BM_CsgMeshSphere(benchmark::State& state) {
  CsgTree sphere;
  sphere.addOperation(CsgOp::Union, {sphere.addShape(Sphere{Vec3(0.0f), 1.0f}, {}, 0)});
  TriangleMesh mesh = std::move(csgMesh(sphere, 2e-3)).value();
  state.counters["triangles"] = double(mesh.triangleCount());
  CsgTree t;
  t.addOperation(CsgOp::Union, {t.addMesh(std::move(mesh), {}, 0)});
  traceSolid(state, compiled(t));
}
BENCHMARK(BM_CsgMeshSphere);

/// A box minus `depth` small spheres along its diagonal, one difference per level.
void BM_CsgDifferenceChain(benchmark::State& state) {
  const int depth = int(state.range(0));
  CsgTree t;
  std::uint32_t node = t.addShape(Box{Vec3(-1.0f), Vec3(1.0f)}, {}, 0);
  for (int i = 0; i < depth; ++i) {
    const float s = -0.9f + 1.8f * (i + 0.5f) / depth;
    node = t.addOperation(CsgOp::Difference, {node, t.addShape(Sphere{Vec3(s, s, 1.0f), 0.6f / depth + 0.1f}, {}, 0)});
  }
  state.counters["leaves"] = depth + 1;
  traceSolid(state, compiled(t));
}
BENCHMARK(BM_CsgDifferenceChain)->RangeMultiplier(2)->Range(1, 16);

}  // namespace
}  // namespace penumbra

BENCHMARK_MAIN();
