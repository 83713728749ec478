// Tracing rays through the EmbreeScene: single rays and 16-ray packets, with
// every ray checked before Embree sees it.
#include <embree3/rtcore.h>

#include <algorithm>
#include <cstddef>

#include "raytrace/embree_scene.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace penumbra {

static_assert(sizeof(Ray) == 32 && offsetof(Ray, tMin) == 12 && offsetof(Ray, direction) == 16 &&
                  offsetof(Ray, tMax) == 28,
              "loadPacket reads a Ray as two rows of four floats");
static_assert(sizeof(RayHit) == 36 && offsetof(RayHit, geomId) == 4 && offsetof(RayHit, instId) == 12 &&
                  offsetof(RayHit, u) == 16 && offsetof(RayHit, ng) == 24,
              "storeHits writes a RayHit as two rows of four and one float");

namespace {

/// Embree asks for |origin|, |direction| below 1.8e18 and 0 <= tnear <= tfar.
constexpr float kEmbreeLargest = 1.0e18f;

/// isValid (engine/ray.h) and Embree's own limits in one pass: |c| < 1e18
/// is false for NaN and infinities, so six compares check all of them.
inline bool embreeAccepts(const Ray& ray) {
  const Vec3 o = glm::abs(ray.origin), d = glm::abs(ray.direction);
  const bool bounded = (o.x < kEmbreeLargest) & (o.y < kEmbreeLargest) & (o.z < kEmbreeLargest) &
                       (d.x < kEmbreeLargest) & (d.y < kEmbreeLargest) & (d.z < kEmbreeLargest);
  const bool hasDirection = (d.x > 0.0f) | (d.y > 0.0f) | (d.z > 0.0f);
  return bounded & hasDirection & (ray.tMin <= ray.tMax);  // false when either is NaN
}

void toEmbree(const Ray& r, RTCRay& out) {
  out.org_x = r.origin.x;
  out.org_y = r.origin.y;
  out.org_z = r.origin.z;
  out.tnear = std::max(r.tMin, 0.0f);
  out.dir_x = r.direction.x;
  out.dir_y = r.direction.y;
  out.dir_z = r.direction.z;
  out.time = 0.0f;
  out.tfar = r.tMax;
  out.mask = 0xFFFFFFFFu;
  out.id = 0;
  out.flags = 0;
}

RTCIntersectContext makeContext(Coherence coherence) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherence == Coherence::Coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                                   : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  return context;
}

}  // namespace

bool EmbreeScene::intersect(const Ray& ray, RayHit& hit) const {
  hit = RayHit::miss();
  if (!embreeAccepts(ray)) {
    invalidRays_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  RTCIntersectContext context = makeContext(Coherence::Incoherent);
  RTCRayHit rh;
  toEmbree(ray, rh.ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(top_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  hit.geomId = rh.hit.geomID;
  hit.primId = rh.hit.primID;
  hit.instId = rh.hit.instID[0];
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  hit.ng = Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  return true;
}

bool EmbreeScene::occluded(const Ray& ray) const {
  if (!embreeAccepts(ray)) {
    invalidRays_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  RTCIntersectContext context = makeContext(Coherence::Incoherent);
  RTCRay r;
  toEmbree(ray, r);
  rtcOccluded1(top_, &context, &r);
  return r.tfar == -kInfinity;
}

void EmbreeScene::intersect16(const Ray* rays, const bool* active, RayHit* hits, Coherence coherence) const {
  alignas(64) int valid[16];
  alignas(64) RTCRayHit16 rh;
  const int traced = loadPacket(rays, active, rh.ray, valid);
  // Embree writes the hit fields of hit lanes only; storeHits masks the
  // rest of a miss's fields rather than paying to clear them here.
  for (int i = 0; i < 16; ++i) {
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  if (traced > 0) {
    RTCIntersectContext context = makeContext(coherence);
    rtcIntersect16(valid, top_, &context, &rh);
  }
  storeHits(rh, hits);
}

void EmbreeScene::occluded16(const Ray* rays, const bool* active, bool* occluded) const {
  alignas(64) int valid[16];
  alignas(64) RTCRay16 r;
  const int traced = loadPacket(rays, active, r, valid);
  if (traced > 0) {
    // Always the incoherent traversal: Embree 3.13.5's coherent occlusion
    // packets never return on scenes holding both instances and user geometry
    // (reproduced without our callbacks; see EmbreeScene.OcclusionPacketsOverInstancesAndShapesReturn).
    RTCIntersectContext context = makeContext(Coherence::Incoherent);
    rtcOccluded16(valid, top_, &context, &r);
  }
  for (int i = 0; i < 16; ++i) occluded[i] = valid[i] && r.tfar[i] == -kInfinity;
}

void EmbreeScene::storeHits(const RTCRayHit16& rh, RayHit* hits) {
#if defined(__SSE2__)
  // The packet's columns back into records, four at a time: (t, geomId,
  // primId, instId) and (u, v, ng.x, ng.y) are each one 4x4 transpose.
  const __m128i none = _mm_set1_epi32(-1);  // RTC_INVALID_GEOMETRY_ID
  const __m128 infinity = _mm_set1_ps(kInfinity);
  for (int q = 0; q < 16; q += 4) {
    const __m128i geom = _mm_load_si128(reinterpret_cast<const __m128i*>(rh.hit.geomID + q));
    const __m128 missed = _mm_castsi128_ps(_mm_cmpeq_epi32(geom, none));
    __m128 t = _mm_or_ps(_mm_andnot_ps(missed, _mm_load_ps(rh.ray.tfar + q)), _mm_and_ps(missed, infinity));
    auto hitOnly = [&](const float* f) { return _mm_andnot_ps(missed, _mm_load_ps(f)); };  // 0 on a miss
    __m128 g = _mm_castsi128_ps(geom);
    __m128 p = _mm_or_ps(missed, _mm_load_ps(reinterpret_cast<const float*>(rh.hit.primID + q)));  // kNone on a miss
    __m128 inst = _mm_load_ps(reinterpret_cast<const float*>(rh.hit.instID[0] + q));
    __m128 u = hitOnly(rh.hit.u + q), v = hitOnly(rh.hit.v + q);
    __m128 nx = hitOnly(rh.hit.Ng_x + q), ny = hitOnly(rh.hit.Ng_y + q);
    alignas(16) float nz[4];
    _mm_store_ps(nz, hitOnly(rh.hit.Ng_z + q));
    _MM_TRANSPOSE4_PS(t, g, p, inst);
    _MM_TRANSPOSE4_PS(u, v, nx, ny);
    const __m128 rows0[4] = {t, g, p, inst}, rows1[4] = {u, v, nx, ny};
    for (int k = 0; k < 4; ++k) {
      RayHit& h = hits[q + k];
      _mm_storeu_ps(&h.t, rows0[k]);
      _mm_storeu_ps(&h.u, rows1[k]);
      h.ng.z = nz[k];
    }
  }
#else
  for (int i = 0; i < 16; ++i) {
    RayHit& h = hits[i];
    if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      h = RayHit::miss();
      continue;
    }
    h.t = rh.ray.tfar[i];
    h.geomId = rh.hit.geomID[i];
    h.primId = rh.hit.primID[i];
    h.instId = rh.hit.instID[0][i];
    h.u = rh.hit.u[i];
    h.v = rh.hit.v[i];
    h.ng = Vec3(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]);
  }
#endif
}

int EmbreeScene::loadPacket(const Ray* rays, const bool* active, RTCRay16& out, int* valid) const {
  // Inactive lanes get a harmless parked ray so that no lane holds garbage.
  static const Ray parked{Vec3(0.0f), 0.0f, Vec3(0.0f, 0.0f, 1.0f), 0.0f};
  int traced = 0, refused = 0;
#if defined(__SSE2__)
  // Four rays at a time: each Ray is two 16-byte rows (origin, tMin) and
  // (direction, tMax), so two 4x4 transposes give the packet's columns, and
  // the checks of embreeAccepts run on four lanes per instruction.
  // Set bits of a 4-bit lane mask; std::popcount would call libgcc without -mpopcnt.
  static constexpr int kBitCount4[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  const __m128 largest = _mm_set1_ps(kEmbreeLargest);
  const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 zero = _mm_setzero_ps();
  for (int q = 0; q < 16; q += 4) {
    const float* r[4];
    for (int k = 0; k < 4; ++k) r[k] = &(active[q + k] ? rays[q + k] : parked).origin.x;
    __m128 ox = _mm_loadu_ps(r[0]), oy = _mm_loadu_ps(r[1]), oz = _mm_loadu_ps(r[2]), tn = _mm_loadu_ps(r[3]);
    __m128 dx = _mm_loadu_ps(r[0] + 4), dy = _mm_loadu_ps(r[1] + 4), dz = _mm_loadu_ps(r[2] + 4),
           tf = _mm_loadu_ps(r[3] + 4);
    _MM_TRANSPOSE4_PS(ox, oy, oz, tn);
    _MM_TRANSPOSE4_PS(dx, dy, dz, tf);
    auto below = [&](__m128 v) { return _mm_cmplt_ps(_mm_and_ps(v, absMask), largest); };
    const __m128 bounded = _mm_and_ps(_mm_and_ps(_mm_and_ps(below(ox), below(oy)), _mm_and_ps(below(oz), below(dx))),
                                      _mm_and_ps(below(dy), below(dz)));
    const __m128 hasDirection =
        _mm_or_ps(_mm_or_ps(_mm_cmpneq_ps(dx, zero), _mm_cmpneq_ps(dy, zero)), _mm_cmpneq_ps(dz, zero));
    const __m128 on = _mm_castsi128_ps(_mm_set_epi32(-int(active[q + 3]), -int(active[q + 2]), -int(active[q + 1]),
                                                     -int(active[q])));
    const __m128 ok = _mm_and_ps(_mm_and_ps(bounded, hasDirection), _mm_and_ps(_mm_cmple_ps(tn, tf), on));
    const unsigned okBits = unsigned(_mm_movemask_ps(ok)), onBits = unsigned(_mm_movemask_ps(on));
    traced += kBitCount4[okBits];
    refused += kBitCount4[onBits & ~okBits];
    _mm_store_si128(reinterpret_cast<__m128i*>(valid + q), _mm_castps_si128(ok));
    _mm_store_ps(out.org_x + q, ox);
    _mm_store_ps(out.org_y + q, oy);
    _mm_store_ps(out.org_z + q, oz);
    _mm_store_ps(out.tnear + q, _mm_max_ps(tn, zero));
    _mm_store_ps(out.dir_x + q, dx);
    _mm_store_ps(out.dir_y + q, dy);
    _mm_store_ps(out.dir_z + q, dz);
    _mm_store_ps(out.time + q, zero);
    _mm_store_ps(out.tfar + q, tf);
    _mm_store_si128(reinterpret_cast<__m128i*>(out.mask + q), _mm_set1_epi32(-1));
    _mm_store_si128(reinterpret_cast<__m128i*>(out.id + q), _mm_setzero_si128());
    _mm_store_si128(reinterpret_cast<__m128i*>(out.flags + q), _mm_setzero_si128());
  }
#else
  for (int i = 0; i < 16; ++i) {
    const Ray& r = active[i] ? rays[i] : parked;
    const bool ok = active[i] && embreeAccepts(r);
    valid[i] = ok ? -1 : 0;
    traced += ok ? 1 : 0;
    refused += active[i] && !ok ? 1 : 0;
    out.org_x[i] = r.origin.x;
    out.org_y[i] = r.origin.y;
    out.org_z[i] = r.origin.z;
    out.tnear[i] = std::max(r.tMin, 0.0f);
    out.dir_x[i] = r.direction.x;
    out.dir_y[i] = r.direction.y;
    out.dir_z[i] = r.direction.z;
    out.time[i] = 0.0f;
    out.tfar[i] = r.tMax;
    out.mask[i] = 0xFFFFFFFFu;
    out.id[i] = 0;
    out.flags[i] = 0;
  }
#endif
  if (refused) invalidRays_.fetch_add(std::uint64_t(refused), std::memory_order_relaxed);
  return traced;
}

}  // namespace penumbra
