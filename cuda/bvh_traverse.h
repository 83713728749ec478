#pragma once
// Traversal of the GpuBvh layout, written once for the host and the kernels
// (PN_HOST_DEVICE): the CPU runs exactly the code the GPU runs, so the layout
// and the triangle test are validated against Embree on machines without a
// GPU, and the kernels in traverse.cu only add the thread scheduling.
//
// Aila & Laine's while-while loop: an inner loop steps through inner nodes
// until it reaches a leaf or the stack empties, then a second loop tests the
// leaf's triangles; grouping the two kinds of step keeps a warp's lanes doing
// the same kind of work. The triangle test is Woop, Benthin & Wald's (2013)
// watertight test: a ray through a shared edge or vertex hits at least one of
// the triangles there.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "cuda/bvh_build.h"
#include "engine/hostdevice.h"
#include "engine/ray.h"

namespace penumbra::cuda {

/// One query's answer, 16 bytes. triangle is the build-order id (an index
/// into TriangleSoup::sources), kNoHit on a miss; u and v weigh vertices 1
/// and 2 as Embree's barycentrics do.
struct GpuHit {
  static constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;
  float t;
  std::uint32_t triangle;
  float u, v;
};

namespace detail {

/// A product the compiler may not fuse into an FMA: the edge functions below
/// must be exact negations of each other for two triangles sharing an edge,
/// which two roundings give and one fused rounding does not.
PN_HOST_DEVICE inline float productNoContract(float a, float b) {
#if defined(__CUDA_ARCH__)
  return __fmul_rn(a, b);
#else
  return a * b;
#endif
}

PN_HOST_DEVICE inline Float4 load(const Float4& p) {
#if defined(__CUDA_ARCH__)
  const float4 v = __ldg(reinterpret_cast<const float4*>(&p));
  return {v.x, v.y, v.z, v.w};
#else
  return p;
#endif
}

PN_HOST_DEVICE inline std::int32_t asInt(float f) {
#if defined(__CUDA_ARCH__)
  return __float_as_int(f);
#else
  std::int32_t i;
  std::memcpy(&i, &f, sizeof(i));
  return i;
#endif
}

PN_HOST_DEVICE inline float minf(float a, float b) { return a < b ? a : b; }
PN_HOST_DEVICE inline float maxf(float a, float b) { return a > b ? a : b; }

/// Component k (0, 1, 2) of (x, y, z) by selects: a run-time index into a
/// register array would send the array to local memory in the kernels.
PN_HOST_DEVICE inline float pick(float x, float y, float z, int k) { return k == 0 ? x : (k == 1 ? y : z); }

/// What every box and triangle test of one ray shares.
struct PreparedRay {
  float ox, oy, oz;
  float idx, idy, idz;   // 1 / direction, a zero component replaced by a tiny one of the same sign
  float tMin;
  int kx, ky, kz;        // the watertight test's axes: kz the direction's dominant axis
  float sx, sy, sz;      // its shear
};

PN_HOST_DEVICE inline float safeInverse(float d) {
  constexpr float kTiny = 1e-20f;  // 1 / kTiny stays finite, so (lo - o) * inv is never 0 * inf
  return 1.0f / (std::fabs(d) > kTiny ? d : std::copysign(kTiny, d));
}

PN_HOST_DEVICE inline PreparedRay prepare(const Ray& ray) {
  PreparedRay p;
  p.ox = ray.origin.x; p.oy = ray.origin.y; p.oz = ray.origin.z;
  p.idx = safeInverse(ray.direction.x);
  p.idy = safeInverse(ray.direction.y);
  p.idz = safeInverse(ray.direction.z);
  p.tMin = ray.tMin;
  const float dx = ray.direction.x, dy = ray.direction.y, dz = ray.direction.z;
  const float ax = std::fabs(dx), ay = std::fabs(dy), az = std::fabs(dz);
  p.kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
  p.kx = p.kz == 2 ? 0 : p.kz + 1;
  p.ky = p.kx == 2 ? 0 : p.kx + 1;
  const float dkz = pick(dx, dy, dz, p.kz);
  if (dkz < 0.0f) { const int s = p.kx; p.kx = p.ky; p.ky = s; }  // keeps the winding
  p.sx = pick(dx, dy, dz, p.kx) / dkz;
  p.sy = pick(dx, dy, dz, p.ky) / dkz;
  p.sz = 1.0f / dkz;
  return p;
}

/// Entry and exit of one child box, pbrt's conservative slab test: the far
/// distance is widened by 2 gamma(3) so that rounding never loses a box the ray touches.
PN_HOST_DEVICE inline bool slabTest(const PreparedRay& r, float loX, float hiX, float loY, float hiY, float loZ,
                                    float hiZ, float tFar, float& tEnter) {
  const float x0 = (loX - r.ox) * r.idx, x1 = (hiX - r.ox) * r.idx;
  const float y0 = (loY - r.oy) * r.idy, y1 = (hiY - r.oy) * r.idy;
  const float z0 = (loZ - r.oz) * r.idz, z1 = (hiZ - r.oz) * r.idz;
  const float enter = maxf(maxf(minf(x0, x1), minf(y0, y1)), maxf(minf(z0, z1), r.tMin));
  // The box's own exit is widened (not the ray's tFar): a hit on the box's
  // face, the usual place of a triangle's edge, must not be culled by rounding.
  const float boxExit = minf(minf(maxf(x0, x1), maxf(y0, y1)), maxf(z0, z1)) * (1.0f + 2.0f * gammaBound(3));
  const float exit = minf(boxExit, tFar);
  tEnter = enter;
  return enter <= exit;
}

/// Woop, Benthin & Wald's watertight ray/triangle test; on a hit in (tMin, tFar) sets t, u, v.
/// With RejectNearOrigin, hits within pbrt-v4's rounding bound of t = 0 are
/// misses (see below); off by default, so the test matches Embree's raw
/// behaviour that the validation compares against.
template <bool RejectNearOrigin = false>
PN_HOST_DEVICE inline bool triangleTest(const PreparedRay& r, const Float4& v0, const Float4& v1, const Float4& v2,
                                        float tFar, float& t, float& u, float& v) {
  const float a0 = v0.x - r.ox, a1 = v0.y - r.oy, a2 = v0.z - r.oz;
  const float b0 = v1.x - r.ox, b1 = v1.y - r.oy, b2 = v1.z - r.oz;
  const float c0 = v2.x - r.ox, c1 = v2.y - r.oy, c2 = v2.z - r.oz;
  const float akz = pick(a0, a1, a2, r.kz), bkz = pick(b0, b1, b2, r.kz), ckz = pick(c0, c1, c2, r.kz);
  const float ax = pick(a0, a1, a2, r.kx) - r.sx * akz, ay = pick(a0, a1, a2, r.ky) - r.sy * akz;
  const float bx = pick(b0, b1, b2, r.kx) - r.sx * bkz, by = pick(b0, b1, b2, r.ky) - r.sy * bkz;
  const float cx = pick(c0, c1, c2, r.kx) - r.sx * ckz, cy = pick(c0, c1, c2, r.ky) - r.sy * ckz;
  float eu = productNoContract(cx, by) - productNoContract(cy, bx);
  float ev = productNoContract(ax, cy) - productNoContract(ay, cx);
  float ew = productNoContract(bx, ay) - productNoContract(by, ax);
  if (eu == 0.0f || ev == 0.0f || ew == 0.0f) {
    // On an edge in float: decide in double, where these products are exact.
    eu = float(double(cx) * double(by) - double(cy) * double(bx));
    ev = float(double(ax) * double(cy) - double(ay) * double(cx));
    ew = float(double(bx) * double(ay) - double(by) * double(ax));
  }
  if ((eu < 0.0f || ev < 0.0f || ew < 0.0f) && (eu > 0.0f || ev > 0.0f || ew > 0.0f)) return false;
  const float det = eu + ev + ew;
  if (det == 0.0f) return false;
  const float tScaled = eu * (r.sz * akz) + ev * (r.sz * bkz) + ew * (r.sz * ckz);
  const float inv = 1.0f / det;
  const float hitT = tScaled * inv;
  if (!(hitT > r.tMin && hitT < tFar)) return false;
  if constexpr (RejectNearOrigin) {
    // pbrt-v4's bound on the rounding of t: a ray that starts exactly on the
    // triangle's plane (a shadow ray leaving an axis-aligned wall, whose
    // error bound and so its origin offset are zero) has t = 0 exactly, but
    // the sheared sum above rounds to a tiny t of either sign; such hits are
    // the surface the ray leaves. Embree's test computes that t exactly for
    // axis-aligned planes and misses them; the wavefront renderer turns this
    // on so that its shadow rays agree (cuda/wavefront_view.h).
    const float maxZ = maxf(maxf(std::fabs(r.sz * akz), std::fabs(r.sz * bkz)), std::fabs(r.sz * ckz));
    const float maxX = maxf(maxf(std::fabs(ax), std::fabs(bx)), std::fabs(cx));
    const float maxY = maxf(maxf(std::fabs(ay), std::fabs(by)), std::fabs(cy));
    const float deltaZ = gammaBound(3) * maxZ;
    const float deltaX = gammaBound(5) * (maxX + maxZ);
    const float deltaY = gammaBound(5) * (maxY + maxZ);
    const float deltaE = 2.0f * (gammaBound(2) * maxX * maxY + deltaY * maxX + deltaX * maxY);
    const float maxE = maxf(maxf(std::fabs(eu), std::fabs(ev)), std::fabs(ew));
    const float deltaT = 3.0f * (gammaBound(3) * maxE * maxZ + deltaE * maxZ + deltaZ * maxE) * std::fabs(inv);
    if (hitT <= deltaT) return false;
  }
  t = hitT;
  u = ev * inv;
  v = ew * inv;
  return true;
}

}  // namespace detail

inline constexpr int kTraversalStackSize = 64;

/// Closest hit (AnyHit false) or the first hit found (AnyHit true) in
/// (ray.tMin, ray.tMax). Returns whether anything was hit; hit is written
/// either way (t = +inf, triangle = kNoHit on a miss). RejectNearOrigin: see triangleTest.
template <bool AnyHit, bool RejectNearOrigin = false>
PN_HOST_DEVICE inline bool traverseBvh(const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray& ray,
                                       GpuHit& hit) {
  constexpr std::int32_t kDone = 0x76543210;  // bottom of the stack; larger than any node index
  const detail::PreparedRay r = detail::prepare(ray);
  hit = {kInfinity, GpuHit::kNoHit, 0.0f, 0.0f};
  float tFar = ray.tMax;
  std::int32_t stack[kTraversalStackSize];
  int sp = 0;
  stack[0] = kDone;
  std::int32_t node = 0;
  while (node != kDone) {
    while (node >= 0 && node != kDone) {
      const GpuBvhNode& n = nodes[node];
      const Float4 xy0 = detail::load(n.xy0), xy1 = detail::load(n.xy1);
      const Float4 z01 = detail::load(n.z01), links = detail::load(n.children);
      float enter0 = 0.0f, enter1 = 0.0f;
      const bool hit0 = detail::slabTest(r, xy0.x, xy0.y, xy0.z, xy0.w, z01.x, z01.y, tFar, enter0);
      const bool hit1 = detail::slabTest(r, xy1.x, xy1.y, xy1.z, xy1.w, z01.z, z01.w, tFar, enter1);
      if (!hit0 && !hit1) {
        node = stack[sp];
        sp = sp > 0 ? sp - 1 : 0;
        continue;
      }
      std::int32_t next = detail::asInt(hit0 ? links.x : links.y);
      if (hit0 && hit1) {
        std::int32_t far = detail::asInt(links.y);
        if (enter1 < enter0) { const std::int32_t s = next; next = far; far = s; }
        stack[++sp] = far;
      }
      node = next;
    }
    while (node < 0) {
      for (std::int32_t i = ~node;; ++i) {
        const GpuTriangle& tri = triangles[i];
        const Float4 v0 = detail::load(tri.v0), v1 = detail::load(tri.v1), v2 = detail::load(tri.v2);
        float t, u, v;
        if (detail::triangleTest<RejectNearOrigin>(r, v0, v1, v2, tFar, t, u, v)) {
          tFar = t;
          hit = {t, std::uint32_t(detail::asInt(v0.w)), u, v};
          if constexpr (AnyHit) return true;
        }
        if (detail::asInt(v1.w) != 0) break;
      }
      node = stack[sp];
      sp = sp > 0 ? sp - 1 : 0;
    }
  }
  return hit.triangle != GpuHit::kNoHit;
}

}  // namespace penumbra::cuda

namespace penumbra::cuda {

/// traverseBvh over every ray on the CPU (TBB-free, one thread): the kernels'
/// code path, for validating the layout where there is no GPU.
std::vector<GpuHit> traceClosestOnHost(const GpuBvh& bvh, const std::vector<Ray>& rays);
std::vector<std::uint8_t> traceAnyOnHost(const GpuBvh& bvh, const std::vector<Ray>& rays);

}  // namespace penumbra::cuda
