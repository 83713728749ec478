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

/// A product the compiler may not fuse into an FMA (float or double): the
/// edge functions below must be exact negations of each other for two
/// triangles sharing an edge, which two roundings give and one fused rounding does not.
template <typename Real>
PN_HOST_DEVICE inline Real productNoContract(Real a, Real b) {
#if defined(__CUDA_ARCH__)
  if constexpr (sizeof(Real) == sizeof(float)) return __fmul_rn(a, b);
  else return __dmul_rn(a, b);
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
/// distances are widened by 2 gamma(3) so that rounding never loses a box the ray touches.
PN_HOST_DEVICE inline bool slabTest(const PreparedRay& r, float loX, float hiX, float loY, float hiY, float loZ,
                                    float hiZ, float tFar, float& tEnter) {
  const float x0 = (loX - r.ox) * r.idx, x1 = (hiX - r.ox) * r.idx;
  const float y0 = (loY - r.oy) * r.idy, y1 = (hiY - r.oy) * r.idy;
  const float z0 = (loZ - r.oz) * r.idz, z1 = (hiZ - r.oz) * r.idz;
  const float enter = maxf(maxf(minf(x0, x1), minf(y0, y1)), maxf(minf(z0, z1), r.tMin));
  // The box's own exit is widened, so that a hit on the box's face, the
  // usual place of a triangle's edge, is not culled by rounding; so is the
  // ray's tFar, since the entry distance is rounded too: a box entered within
  // rounding of the nearest hit so far may hold a hit an ulp nearer (two
  // triangles at a shared vertex), and whether such a box is opened must not
  // depend on how the layout boxes the triangles, or the closest hit would.
  constexpr float kWiden = 1.0f + 2.0f * gammaBound(3);
  const float boxExit = minf(minf(maxf(x0, x1), maxf(y0, y1)), maxf(z0, z1)) * kWiden;
  const float exit = minf(boxExit, tFar * kWiden);
  tEnter = enter;
  return enter <= exit;
}

PN_HOST_DEVICE inline double pickDouble(float x, float y, float z, int k) {
  return double(k == 0 ? x : (k == 1 ? y : z));
}

/// One vertex translated to the ray's origin and sheared, in double.
struct ShearedVertex {
  double x, y, z;
};

PN_HOST_DEVICE inline ShearedVertex shearInDouble(const Ray& ray, int kx, int ky, int kz, double sx, double sy,
                                                 double sz, const Float4& p) {
  const Vec3& o = ray.origin;
  const double tz = pickDouble(p.x, p.y, p.z, kz) - pickDouble(o.x, o.y, o.z, kz);
  return {(pickDouble(p.x, p.y, p.z, kx) - pickDouble(o.x, o.y, o.z, kx)) - productNoContract(sx, tz),
          (pickDouble(p.x, p.y, p.z, ky) - pickDouble(o.x, o.y, o.z, ky)) - productNoContract(sy, tz),
          productNoContract(sz, tz)};
}

/// A bound on the rounding of an edge function x1 y2 - y1 x2 over sheared
/// coordinates of size <= `sheared`, from translated coordinates of size <=
/// `translated`, in Real arithmetic with unit roundoff u: a sheared
/// coordinate (translation, the rounded shear coefficient |s| <= 1, its
/// product, the subtraction) is off by at most 6 u T, the edge function then
/// by 4 M (6 u T) + 2 (6 u T)^2 from its inputs and 4 u M^2 from its own
/// three roundings. Doubled, for the second-order terms.
template <typename Real>
PN_HOST_DEVICE inline Real edgeFunctionErrorBound(Real translated, Real sheared) {
  const Real u = gammaBound<Real>(1);
  const Real coordinateError = Real(6) * u * translated;
  return Real(2) * (Real(4) * sheared * coordinateError + Real(2) * coordinateError * coordinateError +
                    Real(4) * u * sheared * sheared);
}

/// pbrt-v4's bound on the rounding of t = (eu az + ev bz + ew cz) / det
/// (Physically Based Rendering, 4th ed., section 6.8.4), from the largest
/// sheared coordinates, the largest edge function and |1 / det|.
template <typename Real>
PN_HOST_DEVICE inline Real distanceErrorBound(Real maxX, Real maxY, Real maxZ, Real maxE, Real absInverseDet) {
  const Real deltaZ = gammaBound<Real>(3) * maxZ;
  const Real deltaX = gammaBound<Real>(5) * (maxX + maxZ);
  const Real deltaY = gammaBound<Real>(5) * (maxY + maxZ);
  const Real deltaE = Real(2) * (gammaBound<Real>(2) * maxX * maxY + deltaY * maxX + deltaX * maxY);
  return Real(3) * (gammaBound<Real>(3) * maxE * maxZ + deltaE * maxZ + deltaZ * maxE) * absInverseDet;
}

/// triangleTest's decision again, every step in double from the float
/// inputs: translation exact, the shear's coefficients and the products
/// rounded at 2^-53 instead of 2^-24. Each vertex is sheared by the same
/// operations in every triangle that holds it and the products are not
/// fused, so the edge function of a shared edge is still the exact negation
/// of its neighbour's: the test stays watertight. A ray in the triangle's
/// plane sees it as a segment, all three edge functions zero in exact
/// arithmetic and the triangle missed; in double they are noise of random
/// signs, so where all three lie within double rounding of zero it is a miss.
/// `translated` and `sheared` are the float test's sizes for the bound: the
/// doubles differ from them by float rounding, which the factor 2 covers
/// (and passing them keeps the double path's registers to what the float
/// test already holds).
template <bool RejectNearOrigin>
PN_HOST_DEVICE inline bool triangleTestInDouble(const Ray& ray, int kx, int ky, int kz, const Float4& v0,
                                                const Float4& v1, const Float4& v2, float translated, float sheared,
                                                float tFar, float& t, float& u, float& v) {
  const Vec3& d = ray.direction;
  const double dz = pickDouble(d.x, d.y, d.z, kz);
  const double sx = pickDouble(d.x, d.y, d.z, kx) / dz, sy = pickDouble(d.x, d.y, d.z, ky) / dz, sz = 1.0 / dz;
  const ShearedVertex a = shearInDouble(ray, kx, ky, kz, sx, sy, sz, v0);
  const ShearedVertex b = shearInDouble(ray, kx, ky, kz, sx, sy, sz, v1);
  const ShearedVertex c = shearInDouble(ray, kx, ky, kz, sx, sy, sz, v2);
  auto edge = [](const ShearedVertex& p, const ShearedVertex& q) {
    return productNoContract(p.x, q.y) - productNoContract(p.y, q.x);
  };
  const double eu = edge(c, b), ev = edge(a, c), ew = edge(b, a);
  if ((eu < 0.0 || ev < 0.0 || ew < 0.0) && (eu > 0.0 || ev > 0.0 || ew > 0.0)) return false;
  const double maxE = fmax(fmax(fabs(eu), fabs(ev)), fabs(ew));
  if (maxE <= 2.0 * edgeFunctionErrorBound(double(translated), double(sheared))) return false;  // in the plane
  const double det = eu + ev + ew;
  const double inv = 1.0 / det;
  const double hitT =
      (productNoContract(eu, a.z) + productNoContract(ev, b.z) + productNoContract(ew, c.z)) * inv;
  if (!(hitT > double(ray.tMin) && hitT < double(tFar))) return false;
  if constexpr (RejectNearOrigin) {
    const double maxX = fmax(fmax(fabs(a.x), fabs(b.x)), fabs(c.x));
    const double maxY = fmax(fmax(fabs(a.y), fabs(b.y)), fabs(c.y));
    const double maxZ = fmax(fmax(fabs(a.z), fabs(b.z)), fabs(c.z));
    if (hitT <= distanceErrorBound(maxX, maxY, maxZ, maxE, fabs(inv))) return false;
  }
  // A distance within half a float step above tMin rounds onto it: at tMin, so outside (tMin, tFar).
  t = float(hitT);
  if (!(t > ray.tMin && t < tFar)) return false;
  u = float(ev * inv);
  v = float(ew * inv);
  return true;
}

/// Woop, Benthin & Wald's watertight ray/triangle test, with a filter: where
/// float rounding cannot decide, the triangle is decided again in double
/// (triangleTestInDouble), so that such rays get the answer exact arithmetic
/// gives for these float inputs rather than whichever way the shear happened
/// to round. Two places need it: an edge function too close to zero for its
/// sign to be certain (the ray passes within rounding of an edge or a
/// vertex), and a distance too close to tMin for its side to be certain (a
/// ray leaving a surface: the true distance to that surface's plane is about
/// zero, which the float sum rounds to a tiny t of either sign, a hit or not
/// by chance, and by a different chance under a looser box). The double path
/// is one call site, entered once the float values are dead, so it costs the
/// common path no registers beyond what the float test holds. On a hit in
/// (tMin, tFar) sets t, u, v. `ray` is the ray `r` was prepared from.
/// With RejectNearOrigin, hits within pbrt-v4's rounding bound of t = 0 are
/// misses (see below); off by default, so the test matches Embree's raw
/// behaviour that the validation compares against.
template <bool RejectNearOrigin = false>
PN_HOST_DEVICE inline bool triangleTest(const PreparedRay& r, const Ray& ray, const Float4& v0, const Float4& v1,
                                        const Float4& v2, float tFar, float& t, float& u, float& v) {
  const float a0 = v0.x - r.ox, a1 = v0.y - r.oy, a2 = v0.z - r.oz;
  const float b0 = v1.x - r.ox, b1 = v1.y - r.oy, b2 = v1.z - r.oz;
  const float c0 = v2.x - r.ox, c1 = v2.y - r.oy, c2 = v2.z - r.oz;
  const float akz = pick(a0, a1, a2, r.kz), bkz = pick(b0, b1, b2, r.kz), ckz = pick(c0, c1, c2, r.kz);
  const float ax = pick(a0, a1, a2, r.kx) - r.sx * akz, ay = pick(a0, a1, a2, r.ky) - r.sy * akz;
  const float bx = pick(b0, b1, b2, r.kx) - r.sx * bkz, by = pick(b0, b1, b2, r.ky) - r.sy * bkz;
  const float cx = pick(c0, c1, c2, r.kx) - r.sx * ckz, cy = pick(c0, c1, c2, r.ky) - r.sy * ckz;
  const float eu = productNoContract(cx, by) - productNoContract(cy, bx);
  const float ev = productNoContract(ax, cy) - productNoContract(ay, cx);
  const float ew = productNoContract(bx, ay) - productNoContract(by, ax);
  const float translated = maxf(maxf(maxf(std::fabs(a0), std::fabs(a1)), maxf(std::fabs(a2), std::fabs(b0))),
                                maxf(maxf(std::fabs(b1), std::fabs(b2)),
                                     maxf(maxf(std::fabs(c0), std::fabs(c1)), std::fabs(c2))));
  const float maxX = maxf(maxf(std::fabs(ax), std::fabs(bx)), std::fabs(cx));
  const float maxY = maxf(maxf(std::fabs(ay), std::fabs(by)), std::fabs(cy));
  const float sheared = maxf(maxX, maxY);
  if (minf(minf(std::fabs(eu), std::fabs(ev)), std::fabs(ew)) > edgeFunctionErrorBound(translated, sheared)) {
    // Every sign certain.
    if ((eu < 0.0f || ev < 0.0f || ew < 0.0f) && (eu > 0.0f || ev > 0.0f || ew > 0.0f)) return false;
    const float det = eu + ev + ew;
    const float az = r.sz * akz, bz = r.sz * bkz, cz = r.sz * ckz;
    const float inv = 1.0f / det;
    const float hitT = (eu * az + ev * bz + ew * cz) * inv;
    if (!(hitT < tFar)) return false;
    const float maxZ = maxf(maxf(std::fabs(az), std::fabs(bz)), std::fabs(cz));
    const float maxE = maxf(maxf(std::fabs(eu), std::fabs(ev)), std::fabs(ew));
    const float deltaT = distanceErrorBound(maxX, maxY, maxZ, maxE, std::fabs(inv));
    if (std::fabs(hitT - r.tMin) > deltaT) {
      // The side of tMin certain too.
      if (!(hitT > r.tMin)) return false;
      // A ray that starts exactly on the triangle's plane (a shadow ray
      // leaving an axis-aligned wall, whose error bound and so its origin
      // offset are zero) has t = 0 exactly; such hits are the surface the
      // ray leaves. Embree's test computes that t exactly for axis-aligned
      // planes and misses them; the wavefront renderer turns this on so
      // that its shadow rays agree (cuda/wavefront_view.h). Only a negative
      // tMin gets here with such a hit.
      if constexpr (RejectNearOrigin) {
        if (hitT <= deltaT) return false;
      }
      t = hitT;
      u = ev * inv;
      v = ew * inv;
      return true;
    }
  }
  return triangleTestInDouble<RejectNearOrigin>(ray, r.kx, r.ky, r.kz, v0, v1, v2, translated, sheared, tFar, t, u, v);
}

}  // namespace detail

inline constexpr int kTraversalStackSize = 64;

namespace detail {

/// Tests the triangles of one leaf (~leaf is its first; the last carries the
/// end flag in v1.w), shrinking tFar and writing `hit` at each nearer hit.
/// True when an any-hit query is answered. Shared by every node layout.
template <bool AnyHit, bool RejectNearOrigin>
PN_HOST_DEVICE inline bool testLeaf(const GpuTriangle* triangles, std::int32_t leaf, const PreparedRay& r,
                                    const Ray& ray, float& tFar, GpuHit& hit) {
  for (std::int32_t i = ~leaf;; ++i) {
    const GpuTriangle& tri = triangles[i];
    const Float4 v0 = load(tri.v0), v1 = load(tri.v1), v2 = load(tri.v2);
    float t, u, v;
    if (triangleTest<RejectNearOrigin>(r, ray, v0, v1, v2, tFar, t, u, v)) {
      tFar = t;
      hit = {t, std::uint32_t(asInt(v0.w)), u, v};
      if constexpr (AnyHit) return true;
    }
    if (asInt(v1.w) != 0) return false;
  }
}

/// Whether any lane of the warp still running this code has `condition`; on
/// the host, where a "warp" is the one ray, just `condition`.
PN_HOST_DEVICE inline bool anyLane(bool condition) {
#if defined(__CUDA_ARCH__)
  return __any_sync(__activemask(), condition);
#else
  return condition;
#endif
}

}  // namespace detail

/// Closest hit (AnyHit false) or the first hit found (AnyHit true) in
/// (ray.tMin, ray.tMax). Returns whether anything was hit; hit is written
/// either way (t = +inf, triangle = kNoHit on a miss). RejectNearOrigin: see triangleTest.
///
/// Speculative (any-hit only): Aila & Laine's speculative traversal (2009,
/// section 3): a lane that reaches a leaf while others in its warp are still
/// among inner nodes postpones it and walks on, so that the warp tests leaves
/// together instead of idling half its lanes. That reorders the leaves, which
/// changes nothing for an any-hit answer; a closest hit could name the other
/// of two triangles at exactly one distance, and the host, whose "warp" is
/// one ray, would then disagree with the kernel, so closest-hit queries may
/// not. Off by default: measured slower on every scene of gpu_validate on
/// Hopper (bench/gpu.md); TraceScheduling::PersistentSpeculative times it.
template <bool AnyHit, bool RejectNearOrigin = false, bool Speculative = false>
PN_HOST_DEVICE inline bool traverseBvh(const GpuBvhNode* nodes, const GpuTriangle* triangles, const Ray& ray,
                                       GpuHit& hit) {
  static_assert(AnyHit || !Speculative, "closest-hit traversal must visit leaves in the host's order");
  constexpr bool kSpeculative = Speculative;
  constexpr std::int32_t kDone = 0x76543210;  // bottom of the stack; larger than any node index
  const detail::PreparedRay r = detail::prepare(ray);
  hit = {kInfinity, GpuHit::kNoHit, 0.0f, 0.0f};
  float tFar = ray.tMax;
  std::int32_t stack[kTraversalStackSize];
  int sp = 0;
  stack[0] = kDone;
  auto pop = [&] {
    const std::int32_t top = stack[sp];
    sp = sp > 0 ? sp - 1 : 0;
    return top;
  };
  std::int32_t node = 0;
  std::int32_t postponed = 0;  // a leaf (negative) waiting for the warp; 0: none
  auto testLeaf = [&](std::int32_t leaf) {
    return detail::testLeaf<AnyHit, RejectNearOrigin>(triangles, leaf, r, ray, tFar, hit);
  };
  while (node != kDone) {
    while (node >= 0 && node != kDone) {
      const GpuBvhNode& n = nodes[node];
      const Float4 xy0 = detail::load(n.xy0), xy1 = detail::load(n.xy1);
      const Float4 z01 = detail::load(n.z01), links = detail::load(n.children);
      float enter0 = 0.0f, enter1 = 0.0f;
      const bool hit0 = detail::slabTest(r, xy0.x, xy0.y, xy0.z, xy0.w, z01.x, z01.y, tFar, enter0);
      const bool hit1 = detail::slabTest(r, xy1.x, xy1.y, xy1.z, xy1.w, z01.z, z01.w, tFar, enter1);
      if (!hit0 && !hit1) {
        node = pop();
      } else {
        std::int32_t next = detail::asInt(hit0 ? links.x : links.y);
        if (hit0 && hit1) {
          std::int32_t far = detail::asInt(links.y);
          if (enter1 < enter0) { const std::int32_t s = next; next = far; far = s; }
          stack[++sp] = far;
        }
        node = next;
      }
      if constexpr (kSpeculative) {
        if (node < 0 && postponed == 0) {
          postponed = node;
          node = pop();
        }
        if (!detail::anyLane(postponed == 0)) break;
      }
    }
    if constexpr (kSpeculative) {
      while (postponed < 0) {
        if (testLeaf(postponed)) return true;
        postponed = 0;
        if (node < 0) {
          postponed = node;
          node = pop();
        }
      }
    } else {
      while (node < 0) {
        if (testLeaf(node)) return true;
        node = pop();
      }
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
