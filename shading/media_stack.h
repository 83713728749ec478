#pragma once
// The media a ray is inside, innermost on top, so that a ray crossing a
// boundary knows both indices: entering glass from water it goes from 1.33 to
// 1.5, and leaving the glass it returns to the water, not to air. A boundary
// is entered through its front face and left through its back face; leaving
// removes the topmost entry of that material, so overlapping solids that are
// not properly nested still leave a consistent stack.
//
// Fixed size and trivially copyable: every node of a ray tree carries its own
// copy, with no heap. Deeper nesting than kCapacity keeps the outer media.
#include <cstdint>

#include "engine/hostdevice.h"
#include "engine/math.h"

namespace penumbra {

struct Medium {
  std::uint32_t material;
  float ior;
  Rgb absorption;  // Beer-Lambert sigma_a, per scene unit
};

class MediaStack {
 public:
  static constexpr int kCapacity = 8;

  /// The medium the ray travels in: the top entry, or vacuum (index 1, clear).
  PN_HOST_DEVICE float ior() const { return count_ > 0 ? media_[count_ - 1].ior : 1.0f; }
  PN_HOST_DEVICE Rgb absorption() const { return count_ > 0 ? media_[count_ - 1].absorption : Rgb(0.0f); }
  PN_HOST_DEVICE int size() const { return count_; }

  /// The index on the far side of a boundary of material `m` (index `mIor`)
  /// crossed through its front face (entering) or back face (leaving).
  PN_HOST_DEVICE float iorBeyond(std::uint32_t m, float mIor, bool entering) const {
    if (entering) return mIor;
    const int i = find(m);
    if (i < 0) return count_ > 0 ? media_[count_ - 1].ior : 1.0f;  // leaving a medium we never entered
    for (int j = count_ - 1; j >= 0; --j)
      if (j != i) return media_[j].ior;
    return 1.0f;
  }
  /// The index on this side: the medium the ray is in, or, leaving `m`, m itself.
  PN_HOST_DEVICE float iorHere(float mIor, bool entering) const { return entering ? ior() : mIor; }

  /// The stack after crossing the boundary.
  PN_HOST_DEVICE void cross(const Medium& medium, bool entering) {
    if (entering) {
      if (count_ < kCapacity) media_[count_++] = medium;
      return;
    }
    const int i = find(medium.material);
    if (i < 0) return;
    for (int j = i; j + 1 < count_; ++j) media_[j] = media_[j + 1];
    --count_;
  }

 private:
  PN_HOST_DEVICE int find(std::uint32_t m) const {
    for (int j = count_ - 1; j >= 0; --j)
      if (media_[j].material == m) return j;
    return -1;
  }

  Medium media_[kCapacity];
  int count_ = 0;
};

}  // namespace penumbra
