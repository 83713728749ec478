#include "csg/bsp.h"

#include <algorithm>
#include <utility>

namespace penumbra {

namespace {

enum Side : int { kCoplanar = 0, kFront = 1, kBack = 2, kSpanning = 3 };

struct BspPlane {
  DVec3 normal;
  double offset;
};

/// Lexicographic order, to compute every edge's split point from the same end.
bool before(const DVec3& a, const DVec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

class BspNode {
 public:
  explicit BspNode(double epsilon) : epsilon_(epsilon) {}

  void build(std::vector<BspPolygon> polygons) {
    if (polygons.empty()) return;
    if (!hasPlane_) {
      plane_ = {polygons[0].normal, polygons[0].offset};
      hasPlane_ = true;
    }
    std::vector<BspPolygon> front, back;
    for (BspPolygon& p : polygons) split(std::move(p), polygons_, polygons_, front, back);
    if (!front.empty()) {
      if (!front_) front_ = std::make_unique<BspNode>(epsilon_);
      front_->build(std::move(front));
    }
    if (!back.empty()) {
      if (!back_) back_ = std::make_unique<BspNode>(epsilon_);
      back_->build(std::move(back));
    }
  }

  /// The parts of the polygons outside this tree's solid.
  std::vector<BspPolygon> clip(std::vector<BspPolygon> polygons) const {
    if (!hasPlane_) return polygons;
    std::vector<BspPolygon> front, back;
    for (BspPolygon& p : polygons) split(std::move(p), front, back, front, back);
    if (front_) front = front_->clip(std::move(front));
    if (back_) back = back_->clip(std::move(back));
    else back.clear();  // behind a leaf plane is inside the solid
    for (BspPolygon& p : back) front.push_back(std::move(p));
    return front;
  }

  void clipTo(const BspNode& other) {
    polygons_ = other.clip(std::move(polygons_));
    if (front_) front_->clipTo(other);
    if (back_) back_->clipTo(other);
  }

  /// The complement: every polygon and plane turned around.
  void invert() {
    for (BspPolygon& p : polygons_) flip(p);
    plane_.normal = -plane_.normal;
    plane_.offset = -plane_.offset;
    if (front_) front_->invert();
    if (back_) back_->invert();
    std::swap(front_, back_);
  }

  void collect(std::vector<BspPolygon>& out) const {
    out.insert(out.end(), polygons_.begin(), polygons_.end());
    if (front_) front_->collect(out);
    if (back_) back_->collect(out);
  }

 private:
  static void flip(BspPolygon& p) {
    std::reverse(p.vertices.begin(), p.vertices.end());
    p.normal = -p.normal;
    p.offset = -p.offset;
  }

  void split(BspPolygon polygon, std::vector<BspPolygon>& coplanarFront, std::vector<BspPolygon>& coplanarBack,
             std::vector<BspPolygon>& front, std::vector<BspPolygon>& back) const {
    const std::size_t n = polygon.vertices.size();
    int polygonSide = kCoplanar;
    std::vector<int> sides(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = glm::dot(plane_.normal, polygon.vertices[i]) - plane_.offset;
      sides[i] = d < -epsilon_ ? kBack : d > epsilon_ ? kFront : kCoplanar;
      polygonSide |= sides[i];
    }
    switch (polygonSide) {
      case kCoplanar:
        (glm::dot(plane_.normal, polygon.normal) > 0.0 ? coplanarFront : coplanarBack).push_back(std::move(polygon));
        return;
      case kFront: front.push_back(std::move(polygon)); return;
      case kBack: back.push_back(std::move(polygon)); return;
      default: break;
    }
    BspPolygon f{{}, polygon.normal, polygon.offset, polygon.material};
    BspPolygon b{{}, polygon.normal, polygon.offset, polygon.material};
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const DVec3& vi = polygon.vertices[i];
      const DVec3& vj = polygon.vertices[j];
      if (sides[i] != kBack) f.vertices.push_back(vi);
      if (sides[i] != kFront) b.vertices.push_back(vi);
      if ((sides[i] | sides[j]) == kSpanning) {
        const DVec3& p = before(vi, vj) ? vi : vj;
        const DVec3& q = before(vi, vj) ? vj : vi;
        const double t = (plane_.offset - glm::dot(plane_.normal, p)) / glm::dot(plane_.normal, q - p);
        const DVec3 cut = p + t * (q - p);
        f.vertices.push_back(cut);
        b.vertices.push_back(cut);
      }
    }
    if (f.vertices.size() >= 3) front.push_back(std::move(f));
    if (b.vertices.size() >= 3) back.push_back(std::move(b));
  }

  double epsilon_;
  BspPlane plane_{};
  bool hasPlane_ = false;
  std::vector<BspPolygon> polygons_;  // on this node's plane
  std::unique_ptr<BspNode> front_, back_;
};

std::vector<BspPolygon> all(const BspNode& node) {
  std::vector<BspPolygon> out;
  node.collect(out);
  return out;
}

}  // namespace

bool setPlaneFromVertices(BspPolygon& polygon) {
  DVec3 n(0.0);
  const std::size_t count = polygon.vertices.size();
  for (std::size_t i = 0; i < count; ++i) {
    const DVec3& a = polygon.vertices[i];
    const DVec3& b = polygon.vertices[(i + 1) % count];
    n += DVec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const double length = glm::length(n);
  if (!(length > 0.0)) return false;
  polygon.normal = n / length;
  DVec3 centroid(0.0);
  for (const DVec3& v : polygon.vertices) centroid += v;
  polygon.offset = glm::dot(polygon.normal, centroid / double(count));
  return true;
}

namespace {

/// Leaves the union of the two trees' solids in ta (csg.js's order of clips).
void uniteInto(BspNode& ta, BspNode& tb) {
  ta.clipTo(tb);
  tb.clipTo(ta);
  // b's faces coplanar with a's (touching or shared) were kept by both; drop b's copy.
  tb.invert();
  tb.clipTo(ta);
  tb.invert();
  ta.build(all(tb));
}

}  // namespace

std::vector<BspPolygon> bspUnion(std::vector<BspPolygon> a, std::vector<BspPolygon> b, double epsilon) {
  BspNode ta(epsilon), tb(epsilon);
  ta.build(std::move(a));
  tb.build(std::move(b));
  uniteInto(ta, tb);
  return all(ta);
}

std::vector<BspPolygon> bspIntersection(std::vector<BspPolygon> a, std::vector<BspPolygon> b, double epsilon) {
  BspNode ta(epsilon), tb(epsilon);
  ta.build(std::move(a));
  tb.build(std::move(b));
  ta.invert();
  tb.clipTo(ta);
  tb.invert();
  ta.clipTo(tb);
  tb.clipTo(ta);
  ta.build(all(tb));
  ta.invert();
  return all(ta);
}

std::vector<BspPolygon> bspDifference(std::vector<BspPolygon> a, std::vector<BspPolygon> b, double epsilon) {
  // A - B = not (not A or B).
  BspNode ta(epsilon), tb(epsilon);
  ta.build(std::move(a));
  tb.build(std::move(b));
  ta.invert();
  uniteInto(ta, tb);
  ta.invert();
  return all(ta);
}

}  // namespace penumbra
