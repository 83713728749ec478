#pragma once
// An 8-wide compressed BVH for the CUDA traversal kernels, collapsed from the
// binary SAH tree of bvh_build.h (Ylitie, Karras & Laine 2017, "Efficient
// incoherent ray traversal on GPUs through compressed wide BVHs"). Each node
// holds the boxes of up to 8 children quantised to 8 bits per plane: 80 bytes
// for 8 children where the 2-wide layout spends 64 bytes for 2, so a ray
// fetches about a third of the node bytes and about half as many nodes.
// Plain C++: built, inspected and traversed on the host without a GPU.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cuda/bvh_build.h"
#include "engine/status.h"

namespace penumbra::cuda {

inline constexpr int kWideArity = 8;
/// A wide node's leaf children's triangle offsets fit its 8-bit meta bytes
/// when no leaf holds more than this (7 * 32 = 224 < 255); larger binary
/// leaves (only buildGpuBvh's depth cap makes them) are split in halves first.
inline constexpr int kMaxWideLeafTriangles = 32;
/// Entries of the wide traversal's stack, the bottom sentinel included. The
/// collapse gives every node a push budget so that no root-to-leaf path can
/// push more than kWideStackSize - 1 entries (bvh_wide.cpp).
inline constexpr int kWideStackSize = 96;
inline constexpr std::uint8_t kWideEmptySlot = 0xFF;

/// One 8-wide node, 80 bytes = five 16-byte loads:
///   bytes  0..11  origin x, y, z (float): the lower corner of the node's box
///   bytes 12..14  exponent x, y, z (uint8): plane scale 2^(e - 127), the float whose exponent bits are e
///   byte  15      innerMask (bit i: slot i is an inner node)
///   bytes 16..19  childBase (uint32): the node index of the first inner child; inner children are
///                 stored consecutively in slot order
///   bytes 20..23  triangleBase (uint32): the first triangle of the first leaf child; leaf children's
///                 triangles are stored consecutively in slot order, each leaf ending at a triangle
///                 whose last-of-leaf flag is set (GpuTriangle)
///   bytes 24..31  meta[8]: kWideEmptySlot for an unused slot (used slots come first, so the
///                 traversal stops at the first unused one); an inner child's index - childBase;
///                 a leaf child's first triangle - triangleBase
///   bytes 32..79  planes[6][8] (uint8): lo.x, hi.x, lo.y, hi.y, lo.z, hi.z of slots 0..7
/// A plane decodes as origin + scale * q (decodeWidePlane): scale is a power
/// of two and q < 256, so the product is exact and the one rounding of the
/// sum is the same on the host and in a kernel, fused or not. The builder
/// picks q by floor/ceil and then steps it outward until the decoded lower
/// plane is <= the exact child box's and the upper one >= it, so the box the
/// traversal tests always contains the exact box, bit for bit.
/// Why this rather than CWBVH's octant-ordered slots: the traversal sorts the
/// hit children by entry distance (bvh_wide_traverse.h), so slot order is
/// free and the meta byte needs no unary triangle count (the last-of-leaf
/// flag ends a leaf); the innerMask byte takes the place of CWBVH's imask.
struct alignas(16) GpuWideNode {
  float origin[3];
  std::uint8_t exponent[3];
  std::uint8_t innerMask;
  std::uint32_t childBase;
  std::uint32_t triangleBase;
  std::uint8_t meta[kWideArity];
  std::uint8_t planes[6][kWideArity];
};
static_assert(sizeof(GpuWideNode) == 80);

struct WideBvhBuildStats {
  double buildSeconds = 0.0;  // the collapse and quantisation only (not the binary build), wall clock
  std::size_t nodes = 0;
  std::size_t innerChildren = 0;
  std::size_t leaves = 0;
  std::size_t triangles = 0;   // the input's; GpuWideBvh::triangles may hold one more (empty input)
  int maxDepth = 0;            // wide levels below the root
  int worstCaseStack = 0;      // the most stack entries any traversal can need, sentinel included
  double averageChildren() const { return nodes ? double(innerChildren + leaves) / double(nodes) : 0.0; }
  std::size_t deviceBytes(std::size_t storedTriangles) const {
    return nodes * sizeof(GpuWideNode) + storedTriangles * sizeof(GpuTriangle);
  }
};

struct GpuWideBvh {
  std::vector<GpuWideNode> nodes;        // the root is node 0, always an inner node
  std::vector<GpuTriangle> triangles;    // reordered for the wide leaves; ids and leaf-end flags as in GpuBvh
  WideBvhBuildStats stats;
  std::size_t deviceBytes() const { return stats.deviceBytes(triangles.size()); }
  double bytesPerTriangle() const {
    return stats.triangles ? double(deviceBytes()) / double(stats.triangles) : 0.0;
  }
};

struct WideBvhOptions {
  /// 0: the wide leaves are the binary tree's leaves. n > 0: a subtree of at
  /// most n triangles becomes one leaf (CWBVH merges leaves the same way; its
  /// DP collapse decides by SAH, this by count). With n = the binary leaf size
  /// (4) the leaves still hold no more than the binary tree's do, but the
  /// collapse's bottom nodes of two leaves mostly disappear. Capped at
  /// kMaxWideLeafTriangles.
  int mergeLeavesUpTo = 0;
};

/// Collapses a binary GpuBvh (as buildGpuBvh makes it) into 8-wide nodes:
/// each node starts from a binary node's two children and repeatedly opens
/// the inner child of largest surface area until it has 8 children, as
/// Ylitie et al. and Embree's BVH8 collapse do, within a per-path stack
/// budget. Leaves stay the binary tree's leaves (split only above
/// kMaxWideLeafTriangles, or merged: options). An Error for a tree too deep
/// for the stack bound (buildGpuBvh's depth cap keeps it well inside) or a
/// malformed input.
Result<GpuWideBvh> buildGpuWideBvh(const GpuBvh& binary, const WideBvhOptions& options = {});

}  // namespace penumbra::cuda
