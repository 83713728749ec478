#pragma once
// Span lists, the currency of Roth's ray casting of CSG trees ("Ray Casting
// for Modeling Solids", 1982): the sorted, disjoint stretches of a ray's line
// that lie inside a solid, combined by the set operations. Fixed capacity,
// no allocation, so the same code runs per ray in Embree callbacks and CUDA.
//
// Tie rules. Crossings closer together than eps (in ray-parameter units, from
// the tree's size and the ray's origin; see csg_intersect.h) are one crossing,
// so that coincident surfaces computed with different roundings agree:
//  - a union merges spans that touch or overlap within eps, so two touching
//    solids have no face between them;
//  - an intersection or difference keeps only pieces longer than eps, so
//    A minus A is empty and a coplanar face leaves no sliver (speckle);
//  - where two operands' crossings tie within eps, the earlier operand's
//    surface (and so its material) is the one kept.
#include <cstdint>

#include "engine/csg_tree.h"

namespace penumbra {

/// Where the ray crosses a leaf's boundary. The normal is not kept: the
/// crossing that wins is reprojected onto its leaf afterwards (surfacePoint),
/// which gives the normal there and keeps the lists small.
struct CsgCrossing {  // 8 bytes
  float t;
  std::uint16_t leaf;
  std::uint8_t flipped;  // 1 when the surface bounds the result from outside the leaf (a subtracted solid's)
  std::uint8_t unused;
};

struct CsgSpan {  // 16 bytes
  CsgCrossing enter;
  CsgCrossing exit;
};

/// Trivially constructible on purpose: evaluation keeps several on the stack
/// per ray, and zeroing their storage would cost more than the casting.
struct CsgSpanList {
  int count;
  CsgSpan spans[kCsgMaxSpans];

  /// Guarded although csgTreeProblem() already refuses trees that could
  /// overflow, so that a corrupted tree can not write past the buffer.
  PN_HOST_DEVICE void push(const CsgSpan& s) {
    if (count < kCsgMaxSpans) spans[count++] = s;
  }
};

PN_HOST_DEVICE inline CsgCrossing flipped(CsgCrossing c) {
  c.flipped ^= 1u;
  return c;
}

PN_HOST_DEVICE inline void unionSpans(const CsgSpanList& a, const CsgSpanList& b, float eps, CsgSpanList& out) {
  out.count = 0;
  int i = 0, j = 0;
  while (i < a.count || j < b.count) {
    const bool takeA = j >= b.count || (i < a.count && a.spans[i].enter.t <= b.spans[j].enter.t + eps);
    const CsgSpan& next = takeA ? a.spans[i++] : b.spans[j++];
    if (out.count > 0 && next.enter.t <= out.spans[out.count - 1].exit.t + eps) {
      CsgCrossing& exit = out.spans[out.count - 1].exit;
      if (next.exit.t > exit.t + eps) exit = next.exit;
    } else {
      out.push(next);
    }
  }
}

PN_HOST_DEVICE inline void intersectSpans(const CsgSpanList& a, const CsgSpanList& b, float eps, CsgSpanList& out) {
  out.count = 0;
  int i = 0, j = 0;
  while (i < a.count && j < b.count) {
    const CsgSpan& sa = a.spans[i];
    const CsgSpan& sb = b.spans[j];
    const CsgCrossing& enter = sb.enter.t > sa.enter.t + eps ? sb.enter : sa.enter;
    const CsgCrossing& exit = sb.exit.t < sa.exit.t - eps ? sb.exit : sa.exit;
    // Written so that a NaN length (inf - inf: both ends at the same infinity) drops the piece.
    if (exit.t - enter.t > eps) out.push({enter, exit});
    if (sa.exit.t < sb.exit.t) ++i;
    else ++j;
  }
}

/// a minus b. Boundaries that come from b bound the result from b's outside,
/// so they are marked flipped.
PN_HOST_DEVICE inline void subtractSpans(const CsgSpanList& a, const CsgSpanList& b, float eps, CsgSpanList& out) {
  out.count = 0;
  int j = 0;
  for (int i = 0; i < a.count; ++i) {
    const CsgSpan& s = a.spans[i];
    CsgCrossing start = s.enter;
    // b's spans that end before this one starts can not touch it or any later one.
    while (j < b.count && b.spans[j].exit.t <= start.t + eps) ++j;
    bool alive = true;
    for (int k = j; alive && k < b.count && b.spans[k].enter.t < s.exit.t - eps; ++k) {
      const CsgSpan& cut = b.spans[k];
      if (cut.enter.t - start.t > eps) out.push({start, flipped(cut.enter)});
      if (cut.exit.t >= s.exit.t - eps) alive = false;
      else start = flipped(cut.exit);
    }
    if (alive && s.exit.t - start.t > eps) out.push({start, s.exit});
  }
}

}  // namespace penumbra
