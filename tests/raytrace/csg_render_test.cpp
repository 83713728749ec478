// Coincident CSG surfaces through the whole renderer: every surface emits a
// colour that names it (red: the first operand, green: the subtracted one),
// so a speckle or a stray internal face shows as a pixel of the wrong colour.
#include <gtest/gtest.h>

#include <cmath>

#include "raytrace/csg_mesh_scenes.h"
#include "raytrace/renderer.h"
#include "raytrace/test_scenes.h"

namespace penumbra::test {
namespace {

constexpr int kSize = 64;

Image renderFromAbove(const CsgTree& tree, Scene& scene) {
  scene.csgs.push_back(tree);
  // Looking straight down on the unit square [0,1] x [0,1] from far away, narrow field: nearly parallel rays.
  scene.camera = lookingAt(Vec3(0.5f, 50.0f, 0.5f), Vec3(0.5f, 0.0f, 0.5f), Vec3(0, 0, -1), 1.3f, kSize, kSize);
  scene.render.spp = 1;
  scene.render.filter = FilterKind::Box;
  scene.render.filterRadius = 1e-3f;
  RenderOptions o;
  o.settings = scene.render;
  o.showProgress = false;
  Result<RenderOutput> out = render(scene, o);
  EXPECT_TRUE(out.ok()) << (out.ok() ? "" : out.error().message);
  return out.ok() ? out.value().image : Image();
}

TEST(CsgRender, CoplanarDifferenceShowsNoSpeckle) {
  Scene scene;
  const MaterialId red = addEmitter(scene, "red", Rgb(1, 0, 0));
  const MaterialId green = addEmitter(scene, "green", Rgb(0, 1, 0));
  // The unit cube minus a box sharing its top and bottom faces that removes
  // x > 0.5; the cutter is given at half size and scaled by 2, so the ray
  // parameters of the shared faces round differently in the two leaves.
  CsgTree t;
  t.addOperation(CsgOp::Difference,
                 {t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, red),
                  t.addShape(Box{Vec3(0.25f, 0, -0.25f), Vec3(0.75f, 0.5f, 0.75f)}, Transform::scale(Vec3(2.0f)), green)});
  const Image image = renderFromAbove(t, scene);
  ASSERT_EQ(image.width, kSize);
  int speckles = 0, top = 0;
  for (int y = 2; y < kSize - 2; ++y)
    for (int x = 2; x < kSize - 2; ++x) {
      // Image x runs along world +x; the field of view spans about [-0.07, 1.07].
      const bool removed = x > kSize / 2 + 2;
      const bool kept = x < kSize / 2 - 2;
      if (removed && image.at(x, y).x > 0.0f) ++speckles;
      if (kept && image.at(x, y).x > 0.5f) ++top;
    }
  EXPECT_EQ(speckles, 0);
  EXPECT_GT(top, (kSize / 2 - 6) * (kSize - 10));  // the remaining top face, seen everywhere over it
}

TEST(CsgRender, SolidMinusItselfRendersNothing) {
  Scene scene;
  const MaterialId red = addEmitter(scene, "red", Rgb(1, 0, 0));
  CsgTree t;
  t.addOperation(CsgOp::Difference, {t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, red),
                                     t.addShape(Box{Vec3(0.0f), Vec3(1.0f)}, {}, red)});
  const Image image = renderFromAbove(t, scene);
  ASSERT_EQ(image.width, kSize);
  float brightest = 0.0f;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) brightest = std::max(brightest, maxComponent(image.at(x, y)));
  EXPECT_EQ(brightest, 0.0f);
}

TEST(CsgRender, MeshLeafDimpleShowsWhereItsRimIs) {
  // A closed mesh as a CSG leaf (the dimpled mesh cube, csg_mesh_scenes.h):
  // the dimple must show exactly inside the circle of its rim, computed by hand.
  Scene scene = dimpledCube();
  const CsgTree tree = scene.csgs.front();
  scene.csgs.clear();
  const Image image = renderFromAbove(tree, scene);
  ASSERT_EQ(image.width, kSize);
  // The view spans 2 * 50 * tan(0.65 deg) = 1.1346 units across 64 pixels, centred on x = z = 0.5.
  const float span = 2.0f * 50.0f * std::tan(0.65f * 3.14159265f / 180.0f);
  int wrong = 0, dimple = 0, top = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const float wx = 0.5f + ((x + 0.5f) / kSize - 0.5f) * span, wz = 0.5f + ((y + 0.5f) / kSize - 0.5f) * span;
      if (wx < 0.02f || wx > 0.98f || wz < 0.02f || wz > 0.98f) continue;  // near the cube's outline
      const float r = std::hypot(wx - 0.5f, wz - 0.5f);
      const Rgb c = image.at(x, y);
      if (r < kDimpleRadius - 0.02f) {
        ++dimple;
        wrong += c.y > 0.5f && c.x == 0.0f ? 0 : 1;
      } else if (r > kDimpleRadius + 0.02f) {
        ++top;
        wrong += c.x > 0.5f && c.y == 0.0f ? 0 : 1;
      }
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(dimple, 700);  // pi 0.28^2 / (span / 64)^2 = 784 pixels
  EXPECT_GT(top, 1500);
}

}  // namespace
}  // namespace penumbra::test
