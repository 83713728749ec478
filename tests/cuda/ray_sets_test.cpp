#include "validation/ray_sets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

namespace penumbra::cuda {
namespace {

auto key(const Ray& r) {
  return std::make_tuple(r.direction.x, r.direction.y, r.direction.z, r.origin.x, r.origin.y, r.origin.z);
}

Camera testCamera() {
  Camera camera;
  camera.eye = Vec3(0.0f, 0.0f, 5.0f);
  camera.lookAt = Vec3(0.0f);
  return camera;
}

TEST(TiledPrimaryRays, SameRaysAsScanlineOrder) {
  // 21 x 10: neither side a multiple of the 8 x 4 tile, so edge tiles are clipped.
  std::vector<Ray> scanline = primaryRays(testCamera(), 21, 10), tiled = tiledPrimaryRays(testCamera(), 21, 10);
  ASSERT_EQ(tiled.size(), scanline.size());
  auto less = [](const Ray& a, const Ray& b) { return key(a) < key(b); };
  std::sort(scanline.begin(), scanline.end(), less);
  std::sort(tiled.begin(), tiled.end(), less);
  for (std::size_t i = 0; i < tiled.size(); ++i) EXPECT_EQ(key(tiled[i]), key(scanline[i])) << i;
}

TEST(TiledPrimaryRays, FirstWarpIsTheTopLeftTile) {
  const int width = 21;
  const std::vector<Ray> scanline = primaryRays(testCamera(), width, 10), tiled = tiledPrimaryRays(testCamera(), width, 10);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      EXPECT_EQ(key(tiled[std::size_t(8 * y + x)]), key(scanline[std::size_t(width * y + x)])) << x << "," << y;
  // The third tile of the first row is clipped to 5 columns: its first ray is pixel (16, 0), its sixth (16, 1).
  EXPECT_EQ(key(tiled[64]), key(scanline[16]));
  EXPECT_EQ(key(tiled[69]), key(scanline[std::size_t(width + 16)]));
}

}  // namespace
}  // namespace penumbra::cuda
