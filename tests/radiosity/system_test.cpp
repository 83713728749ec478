// radiosity/system.cpp: what each element reflects and emits.
#include <gtest/gtest.h>

#include "engine/scene_loader.h"
#include "radiosity/mesher.h"
#include "radiosity/system.h"

namespace penumbra {
namespace {

Scene loadOrDie(const std::string& json) {
  Diagnostics d;
  Result<Scene> scene = parseScene(json, "system_test.json", d);
  EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().message);
  return scene.ok() ? std::move(scene.value()) : Scene{};
}

TEST(RadiositySystem, ACheckerboardReflectsTheMeanOfItsColours) {
  const Scene scene = loadOrDie(R"({"format": "penumbra/1",
    "camera": {"eye": [0, 1, 5], "look_at": [0, 0, 0]},
    "materials": {"floor": {"checker": {"colors": [[0.8, 0.6, 0.1], [0.2, 0.0, 0.5]], "scale": 0.25}},
                  "lamp": {"emission": [1, 1, 1]}},
    "objects": [
      {"type": "quad", "material": "floor", "vertices": [[-1, 0, 1], [1, 0, 1], [1, 0, -1], [-1, 0, -1]]},
      {"type": "quad", "material": "lamp", "vertices": [[-0.1, 1, -0.1], [0.1, 1, -0.1], [0.1, 1, 0.1], [-0.1, 1, 0.1]]}
    ]})");
  Diagnostics diagnostics;
  const RadiosityMesh mesh = buildRadiosityMesh(scene, MeshingLimits{}, diagnostics);
  const RadiositySystem system = makeSystem(mesh, scene);
  ASSERT_EQ(system.size(), mesh.size());
  const DVec3 mean(0.5, 0.3, 0.3);
  bool sawFloor = false;
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    if (scene.materialNames[mesh.elements[i].material] != "floor") continue;
    sawFloor = true;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(system.reflectance[i][c], mean[c], 1e-6) << c;
    EXPECT_EQ(system.emission[i], DVec3(0.0));
  }
  EXPECT_TRUE(sawFloor);
}

}  // namespace
}  // namespace penumbra
