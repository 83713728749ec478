#pragma once
// A small, general z-buffer rasteriser: the depth-buffer visible-surface
// method. Convex polygons given in camera space (the camera looks down its -z)
// are clipped against the near plane and the four side planes of the view
// frustum, projected in perspective, optionally back-face culled, and scan-
// converted with a depth test; each pixel keeps the id of the nearest polygon.
// The hemicube uses it for its five faces; a preview renderer can reuse it.
//
// Pixel (x, y) covers image-plane coordinates left + (x, x+1) * (right-left)/width
// and bottom + (y, y+1) * (top-bottom)/height, y growing upwards; a polygon
// covers a pixel when it covers the pixel's centre. A top-left style tie rule
// makes polygons that share an edge cover each pixel on it exactly once.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/math.h"

namespace penumbra {

/// The image plane at distance 1 in front of the camera: a point p in camera
/// space appears at (p.x / -p.z, p.y / -p.z). Everything nearer than
/// nearDistance along -z is clipped away.
struct Frustum {
  double left = -1.0, right = 1.0, bottom = -1.0, top = 1.0;
  double nearDistance = 1e-6;
};

enum class CullMode : std::uint8_t {
  None,  // both sides drawn
  Back,  // polygons that run clockwise on screen (seen from behind) are dropped
};

class ZBuffer {
 public:
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;

  ZBuffer(int width, int height, const Frustum& frustum);

  void clear();
  /// Draws one planar convex polygon; returns whether it touched a pixel (won the depth test somewhere).
  bool drawPolygon(std::span<const DVec3> cameraSpace, std::uint32_t id, CullMode cull = CullMode::None);

  int width() const { return width_; }
  int height() const { return height_; }
  const Frustum& frustum() const { return frustum_; }
  std::uint32_t id(int x, int y) const { return ids_[std::size_t(y) * width_ + x]; }
  /// Distance along -z of what the pixel shows; infinite where it is empty.
  double depth(int x, int y) const;
  std::span<const std::uint32_t> ids() const { return ids_; }

 private:
  struct ScreenVertex {
    double x, y;        // pixels
    double inverseDepth;  // 1 / distance: linear in screen space, so it interpolates exactly
  };
  bool drawTriangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, std::uint32_t id);

  int width_, height_;
  Frustum frustum_;
  std::vector<float> inverseDepth_;  // 0 = empty (infinitely far)
  std::vector<std::uint32_t> ids_;
  // Scratch space reused by every draw, so drawing allocates nothing.
  std::vector<DVec3> clipped_, scratch_;
  std::vector<ScreenVertex> screen_;
};

}  // namespace penumbra
