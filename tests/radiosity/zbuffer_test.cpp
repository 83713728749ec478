#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "radiosity/zbuffer.h"

namespace penumbra {
namespace {

std::size_t count(const ZBuffer& z, std::uint32_t id) {
  std::size_t n = 0;
  for (std::uint32_t v : z.ids()) n += v == id;
  return n;
}

/// A square of side 2s at distance d in front of the camera, counter-clockwise seen from the camera.
std::vector<DVec3> facingSquare(double s, double d, double cx = 0.0, double cy = 0.0) {
  return {{cx - s, cy - s, -d}, {cx + s, cy - s, -d}, {cx + s, cy + s, -d}, {cx - s, cy + s, -d}};
}

TEST(ZBuffer, PerspectiveCoverage) {
  ZBuffer z(64, 64, Frustum{});
  // Half-width 1 at distance 2 spans [-0.5, 0.5] of the image plane: the middle 32 x 32 pixels.
  EXPECT_TRUE(z.drawPolygon(facingSquare(1.0, 2.0), 7));
  EXPECT_EQ(count(z, 7), 32u * 32u);
  EXPECT_EQ(z.id(16, 16), 7u);
  EXPECT_EQ(z.id(15, 16), ZBuffer::kEmpty);
  EXPECT_NEAR(z.depth(32, 32), 2.0, 1e-6);
}

TEST(ZBuffer, DepthTestKeepsNearest) {
  ZBuffer z(32, 32, Frustum{});
  z.drawPolygon(facingSquare(10.0, 5.0), 1);
  z.drawPolygon(facingSquare(0.5, 1.0), 2);   // nearer, drawn after
  z.drawPolygon(facingSquare(10.0, 9.0), 3);  // farther, drawn last: hidden
  EXPECT_EQ(z.id(16, 16), 2u);
  EXPECT_EQ(z.id(1, 1), 1u);
  EXPECT_EQ(count(z, 3), 0u);
  EXPECT_EQ(count(z, 2), 16u * 16u);
}

TEST(ZBuffer, BackFaceCulling) {
  ZBuffer z(16, 16, Frustum{});
  std::vector<DVec3> back = facingSquare(1.0, 1.0);
  std::reverse(back.begin(), back.end());
  EXPECT_FALSE(z.drawPolygon(back, 1, CullMode::Back));
  EXPECT_EQ(count(z, 1), 0u);
  EXPECT_TRUE(z.drawPolygon(back, 1, CullMode::None));
  EXPECT_EQ(count(z, 1), 16u * 16u);
}

TEST(ZBuffer, NearPlaneClipping) {
  Frustum f;
  f.nearDistance = 1.0;
  ZBuffer z(16, 16, f);
  EXPECT_FALSE(z.drawPolygon(facingSquare(0.1, 0.5), 1));  // wholly nearer than the near plane
  // A floor-like polygon crossing the near plane and reaching behind the camera: only its far part is drawn.
  const std::vector<DVec3> floor{{-1, -1, 2}, {1, -1, 2}, {1, -1, -4}, {-1, -1, -4}};
  EXPECT_TRUE(z.drawPolygon(floor, 2));
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      if (z.id(x, y) == 2u) {
        EXPECT_GE(z.depth(x, y), 1.0 - 1e-6);
      }
  EXPECT_EQ(z.id(8, 15), ZBuffer::kEmpty);  // the top half sees nothing of a floor below the eye
}

TEST(ZBuffer, SharedEdgesLeaveNoCracks) {
  // A square split into a fan of triangles around an off-centre point, many of
  // whose edges pass through pixel centres: no pixel falls between two of them.
  ZBuffer z(32, 32, Frustum{});
  const DVec3 c(0.0625, 0.0, -1.0);
  const std::vector<DVec3> ring{{-1, -1, -1}, {0, -1, -1}, {1, -1, -1}, {1, 0, -1}, {1, 1, -1}, {0, 1, -1}, {-1, 1, -1}, {-1, 0, -1}};
  std::size_t drawn = 0;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const std::vector<DVec3> t{c, ring[k], ring[(k + 1) % ring.size()]};
    z.drawPolygon(t, std::uint32_t(k));
  }
  for (std::uint32_t v : z.ids()) drawn += v != ZBuffer::kEmpty;
  EXPECT_EQ(drawn, 32u * 32u);
}

TEST(ZBuffer, OffCentreFrustum) {
  Frustum f;
  f.bottom = 0.0;  // a hemicube side face: only the upper half
  ZBuffer z(16, 8, f);
  z.drawPolygon(facingSquare(1.0, 1.0), 1);
  EXPECT_EQ(count(z, 1), 16u * 8u);
  ZBuffer below(16, 8, f);
  EXPECT_FALSE(below.drawPolygon(facingSquare(0.5, 1.0, 0.0, -0.6), 1));
}

}  // namespace
}  // namespace penumbra
