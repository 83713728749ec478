#pragma once
// Traversal of the 8-wide GpuWideBvh layout, written once for the host and
// the kernels (PN_HOST_DEVICE), with the box and triangle tests of
// cuda/bvh_traverse.h: the two layouts differ only in how a node names and
// bounds its children, so their answers can be compared ray by ray.
//
// One stack of child references (inner node index, or ~first triangle of a
// leaf), as in traverseBvh. A node's hit children are sorted near to far by
// their entry distance with an 8-input sorting network; the nearest is taken
// next and the others are pushed far to near. Sorting rather than Ylitie's
// octant-ordered slots: the order is the exact near-to-far order of the
// boxes this ray enters, it needs nothing from the builder, and 19
// compare-exchanges are cheap next to the 8 box tests they order.
//
// Stack bound: a node pushes at most (children - 1) entries, which stay on
// the stack only while the traversal is inside that node's subtree, so the
// entries on the stack at any time are at most the sum of (children - 1)
// over the nodes on one root-to-leaf path, plus the sentinel. The collapse
// (bvh_wide.cpp) gives every path at most kWideStackSize - 1 such pushes.
#include <cstdint>
#include <cstring>
#include <vector>

#include "cuda/bvh_traverse.h"
#include "cuda/bvh_wide.h"
#include "engine/hostdevice.h"
#include "engine/ray.h"

namespace penumbra::cuda {

namespace detail {

PN_HOST_DEVICE inline float floatFromBits(std::uint32_t bits) {
#if defined(__CUDA_ARCH__)
  return __uint_as_float(bits);
#else
  float f;
  std::memcpy(&f, &bits, sizeof(f));
  return f;
#endif
}

/// 2^(e - 127): the float whose exponent field is e (1..254 as the builder writes it).
PN_HOST_DEVICE inline float wideScale(std::uint32_t exponentByte) { return floatFromBits(exponentByte << 23); }

/// One quantised plane. scale * q is exact (a power of two times an 8-bit
/// integer, or +inf past the float range), so this is one rounding however
/// it is compiled; the builder checks its bounds with this very function.
PN_HOST_DEVICE inline float decodeWidePlane(float origin, float scale, std::uint32_t q) {
  return origin + productNoContract(float(q), scale);
}

/// A node as 20 little-endian words, loaded with five 16-byte loads.
struct WideNodeWords {
  std::uint32_t w[20];
};

PN_HOST_DEVICE inline WideNodeWords loadWideNode(const GpuWideNode& node) {
  WideNodeWords n;
#if defined(__CUDA_ARCH__)
  const uint4* p = reinterpret_cast<const uint4*>(&node);
#pragma unroll
  for (int k = 0; k < 5; ++k) {
    const uint4 v = __ldg(p + k);
    n.w[4 * k] = v.x, n.w[4 * k + 1] = v.y, n.w[4 * k + 2] = v.z, n.w[4 * k + 3] = v.w;
  }
#else
  static_assert(sizeof(n.w) == sizeof(GpuWideNode));
  std::memcpy(n.w, &node, sizeof(n.w));
#endif
  return n;
}

/// Byte `offset` of the node (GpuWideNode's layout); offsets are compile-time
/// constants once the child loop is unrolled, so the words stay in registers.
PN_HOST_DEVICE inline std::uint32_t wideByte(const WideNodeWords& n, int offset) {
  return (n.w[offset >> 2] >> (8 * (offset & 3))) & 0xFFu;
}

PN_HOST_DEVICE inline void compareExchange(float& keyA, std::int32_t& refA, float& keyB, std::int32_t& refB) {
  if (keyB < keyA) {
    const float k = keyA;
    keyA = keyB;
    keyB = k;
    const std::int32_t r = refA;
    refA = refB;
    refB = r;
  }
}

/// Batcher's odd-even merge sort of 8 keys (19 comparators), ascending; the
/// references travel with their keys.
PN_HOST_DEVICE inline void sortEight(float (&key)[8], std::int32_t (&ref)[8]) {
  auto cx = [&](int a, int b) { compareExchange(key[a], ref[a], key[b], ref[b]); };
  cx(0, 1), cx(2, 3), cx(4, 5), cx(6, 7);
  cx(0, 2), cx(1, 3), cx(4, 6), cx(5, 7);
  cx(1, 2), cx(5, 6);
  cx(0, 4), cx(1, 5), cx(2, 6), cx(3, 7);
  cx(2, 4), cx(3, 5);
  cx(1, 2), cx(3, 4), cx(5, 6);
}

/// The decoded box of one slot, as the traversal tests it.
struct WideChildBox {
  float lo[3], hi[3];
};

PN_HOST_DEVICE inline WideChildBox decodeWideChild(const WideNodeWords& n, int slot) {
  WideChildBox b;
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
  for (int axis = 0; axis < 3; ++axis) {
    const float origin = floatFromBits(n.w[axis]);
    const float scale = wideScale(wideByte(n, 12 + axis));
    b.lo[axis] = decodeWidePlane(origin, scale, wideByte(n, 32 + 16 * axis + slot));
    b.hi[axis] = decodeWidePlane(origin, scale, wideByte(n, 40 + 16 * axis + slot));
  }
  return b;
}

}  // namespace detail

/// Closest hit (AnyHit false) or the first hit found (AnyHit true) in
/// (ray.tMin, ray.tMax) over a GpuWideBvh: traverseBvh's contract. Returns
/// whether anything was hit; hit is written either way (t = +inf, triangle =
/// kNoHit on a miss). RejectNearOrigin: see detail::triangleTest.
template <bool AnyHit, bool RejectNearOrigin = false>
PN_HOST_DEVICE inline bool traverseWideBvh(const GpuWideNode* nodes, const GpuTriangle* triangles, const Ray& ray,
                                           GpuHit& hit) {
  constexpr std::int32_t kDone = 0x76543210;  // bottom of the stack; larger than any node index
  const detail::PreparedRay r = detail::prepare(ray);
  hit = {kInfinity, GpuHit::kNoHit, 0.0f, 0.0f};
  float tFar = ray.tMax;
  std::int32_t stack[kWideStackSize];
  int sp = 0;
  stack[0] = kDone;
  auto pop = [&] {
    const std::int32_t top = stack[sp];
    sp = sp > 0 ? sp - 1 : 0;
    return top;
  };
  auto testLeaf = [&](std::int32_t leaf) {
    return detail::testLeaf<AnyHit, RejectNearOrigin>(triangles, leaf, r, ray, tFar, hit);
  };
  std::int32_t item = 0;
  while (item != kDone) {
    while (item >= 0 && item != kDone) {
      const detail::WideNodeWords n = detail::loadWideNode(nodes[item]);
      const std::uint32_t innerMask = detail::wideByte(n, 15);
      const std::int32_t childBase = std::int32_t(n.w[4]), triangleBase = std::int32_t(n.w[5]);
      float key[kWideArity];
      std::int32_t ref[kWideArity];
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
      for (int slot = 0; slot < kWideArity; ++slot) key[slot] = kInfinity, ref[slot] = 0;
      int hits = 0;
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
      for (int slot = 0; slot < kWideArity; ++slot) {
        // Used slots come first (GpuWideNode): a node of k children tests k boxes, not 8.
        const std::uint32_t meta = detail::wideByte(n, 24 + slot);
        if (meta == kWideEmptySlot) break;
        const detail::WideChildBox b = detail::decodeWideChild(n, slot);
        float enter = 0.0f;
        const bool entered = detail::slabTest(r, b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2], tFar, enter);
        // Hit children sort before every missed one (+inf), even one entered at +inf.
        constexpr float kLargest = 3.40282347e38f;
        key[slot] = entered ? detail::minf(enter, kLargest) : kInfinity;
        ref[slot] = (innerMask >> slot) & 1u ? childBase + std::int32_t(meta) : ~(triangleBase + std::int32_t(meta));
        hits += entered ? 1 : 0;
      }
      if (hits == 0) {
        item = pop();
        continue;
      }
      detail::sortEight(key, ref);
#if defined(__CUDA_ARCH__)
#pragma unroll
#endif
      for (int k = kWideArity - 1; k > 0; --k)
        if (k < hits) stack[++sp] = ref[k];
      item = ref[0];
    }
    while (item < 0) {
      if (testLeaf(item)) return true;
      item = pop();
    }
  }
  return hit.triangle != GpuHit::kNoHit;
}

/// traverseWideBvh over every ray on the CPU, one thread: the kernels' code
/// path, for validating the layout where there is no GPU.
std::vector<GpuHit> traceClosestWideOnHost(const GpuWideBvh& bvh, const std::vector<Ray>& rays);
std::vector<std::uint8_t> traceAnyWideOnHost(const GpuWideBvh& bvh, const std::vector<Ray>& rays);

}  // namespace penumbra::cuda
