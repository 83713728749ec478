#include "radiosity/zbuffer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace penumbra {
namespace {

/// A clipping plane as a linear function of camera-space points: inside where >= 0.
struct ClipPlane {
  DVec3 normal;
  double offset;
  double distance(const DVec3& p) const { return glm::dot(normal, p) + offset; }
};

bool lexicographicallyLess(const DVec3& a, const DVec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

/// Sutherland-Hodgman. The crossing point of an edge is computed from its
/// lexicographically smaller end, so two polygons sharing the edge get the
/// same point whichever way round they list it.
void clip(std::vector<DVec3>& polygon, const ClipPlane& plane, std::vector<DVec3>& scratch) {
  scratch.clear();
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const DVec3& a = polygon[k];
    const DVec3& b = polygon[(k + 1) % n];
    const double da = plane.distance(a);
    const double db = plane.distance(b);
    if (da >= 0.0) scratch.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) {
      if (lexicographicallyLess(a, b)) scratch.push_back(a + (da / (da - db)) * (b - a));
      else scratch.push_back(b + (db / (db - da)) * (a - b));
    }
  }
  polygon.swap(scratch);
}

/// Twice the signed area of (a, b, p) as an affine function of p: positive
/// when p is left of a->b. Its coefficients always come from the
/// lexicographically smaller end, so two triangles sharing an edge evaluate
/// exactly opposite values at every pixel and no pixel centre on the edge
/// falls outside both.
struct EdgeFunction {
  double a, b, c;
  bool ownsTies;

  EdgeFunction(double ax, double ay, double bx, double by) {
    const bool swapped = ax > bx || (ax == bx && ay > by);
    if (swapped) {
      std::swap(ax, bx);
      std::swap(ay, by);
    }
    a = -(by - ay);
    b = bx - ax;
    c = (by - ay) * ax - (bx - ax) * ay;
    if (swapped) {
      a = -a;
      b = -b;
      c = -c;
    }
    // Antisymmetric in the edge's direction, so of two triangles sharing an
    // edge exactly one owns the pixel centres lying on it.
    const double dx = swapped ? -(bx - ax) : bx - ax, dy = swapped ? -(by - ay) : by - ay;
    ownsTies = dy > 0.0 || (dy == 0.0 && dx < 0.0);
  }
  double operator()(double px, double py) const { return a * px + b * py + c; }
  bool inside(double value) const { return value > 0.0 || (value == 0.0 && ownsTies); }
};

}  // namespace

ZBuffer::ZBuffer(int width, int height, const Frustum& frustum)
    : width_(width),
      height_(height),
      frustum_(frustum),
      inverseDepth_(std::size_t(width) * height, 0.0f),
      ids_(std::size_t(width) * height, kEmpty) {}

void ZBuffer::clear() {
  std::fill(inverseDepth_.begin(), inverseDepth_.end(), 0.0f);
  std::fill(ids_.begin(), ids_.end(), kEmpty);
}

double ZBuffer::depth(int x, int y) const {
  const float w = inverseDepth_[std::size_t(y) * width_ + x];
  return w > 0.0f ? 1.0 / w : std::numeric_limits<double>::infinity();
}

bool ZBuffer::drawPolygon(std::span<const DVec3> cameraSpace, std::uint32_t id, CullMode cull) {
  if (cameraSpace.size() < 3) return false;
  const Frustum& f = frustum_;
  // With d = -z the distance in front: d >= near, x >= left d, x <= right d, y >= bottom d, y <= top d.
  const std::array<ClipPlane, 5> planes{{
      {DVec3(0, 0, -1), -f.nearDistance},
      {DVec3(1, 0, f.left), 0.0},
      {DVec3(-1, 0, -f.right), 0.0},
      {DVec3(0, 1, f.bottom), 0.0},
      {DVec3(0, -1, -f.top), 0.0},
  }};
  // Most polygons lie wholly outside one plane of a face: reject them before clipping.
  for (const ClipPlane& plane : planes) {
    bool allOutside = true;
    for (const DVec3& p : cameraSpace) allOutside &= plane.distance(p) < 0.0;
    if (allOutside) return false;
  }
  std::vector<DVec3>& polygon = clipped_;
  polygon.assign(cameraSpace.begin(), cameraSpace.end());
  for (const ClipPlane& plane : planes) {
    clip(polygon, plane, scratch_);
    if (polygon.size() < 3) return false;
  }

  std::vector<ScreenVertex>& screen = screen_;
  screen.clear();
  const double sx = width_ / (f.right - f.left), sy = height_ / (f.top - f.bottom);
  for (const DVec3& p : polygon) {
    const double d = -p.z;
    screen.push_back({(p.x / d - f.left) * sx, (p.y / d - f.bottom) * sy, 1.0 / d});
  }
  double twiceArea = 0.0;
  for (std::size_t k = 0; k < screen.size(); ++k) {
    const ScreenVertex& a = screen[k];
    const ScreenVertex& b = screen[(k + 1) % screen.size()];
    twiceArea += a.x * b.y - b.x * a.y;
  }
  if (twiceArea == 0.0) return false;
  if (twiceArea < 0.0) {
    if (cull == CullMode::Back) return false;
    std::reverse(screen.begin(), screen.end());
  }
  bool wrote = false;
  for (std::size_t k = 1; k + 1 < screen.size(); ++k)
    wrote |= drawTriangle(screen[0], screen[k], screen[k + 1], id);
  return wrote;
}

bool ZBuffer::drawTriangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, std::uint32_t id) {
  const EdgeFunction ea(b.x, b.y, c.x, c.y);  // opposite a: a's barycentric weight
  const EdgeFunction eb(c.x, c.y, a.x, a.y);
  const EdgeFunction ec(a.x, a.y, b.x, b.y);
  const double area = ec(c.x, c.y);
  if (area <= 0.0) return false;  // degenerate after clipping and fanning
  const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}) - 0.5)));
  const int x1 = std::min(width_ - 1, int(std::ceil(std::max({a.x, b.x, c.x}) - 0.5)));
  const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}) - 0.5)));
  const int y1 = std::min(height_ - 1, int(std::ceil(std::max({a.y, b.y, c.y}) - 0.5)));
  const double invArea = 1.0 / area;
  bool wrote = false;
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    // The span of the row inside all three edges, widened by a pixel so that
    // rounding here never drops a pixel; the exact test below decides.
    double left = x0, right = x1;
    for (const EdgeFunction* e : {&ea, &eb, &ec}) {
      if (e->a == 0.0) continue;
      const double crossing = -(e->b * py + e->c) / e->a - 0.5;  // pixel index whose centre is on the edge
      if (e->a > 0.0) left = std::max(left, std::floor(crossing) - 1.0);
      else right = std::min(right, std::ceil(crossing) + 1.0);
    }
    const int spanBegin = int(std::clamp(left, double(x0), double(x1) + 1.0));
    const int spanEnd = int(std::clamp(right, double(x0) - 1.0, double(x1)));
    for (int x = spanBegin; x <= spanEnd; ++x) {
      const double px = x + 0.5;
      const double wa = ea(px, py), wb = eb(px, py), wc = ec(px, py);
      if (!ea.inside(wa) || !eb.inside(wb) || !ec.inside(wc)) continue;
      const float inverseDepth = float((wa * a.inverseDepth + wb * b.inverseDepth + wc * c.inverseDepth) * invArea);
      const std::size_t pixel = std::size_t(y) * width_ + x;
      if (inverseDepth <= inverseDepth_[pixel]) continue;
      inverseDepth_[pixel] = inverseDepth;
      ids_[pixel] = id;
      wrote = true;
    }
  }
  return wrote;
}

}  // namespace penumbra
