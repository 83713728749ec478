// Build a scene in memory: a floor quad, a triangle mesh, a sphere and a point light.
#include <penumbra/penumbra.h>

#include <cstdio>
#include <vector>

int main() {
  penumbra::api::SceneBuilder builder;
  builder.camera({0, 1, -4}, {0, 0.5, 0}, {0, 1, 0}, 40, 48, 32)
      .set("render.integrator", "whitted")
      .material("grey", {0.6, 0.6, 0.6})
      .material("orange", {0.8, 0.4, 0.1});
  const std::vector<double> floor = {-2, 0, -2, -2, 0, 2, 2, 0, 2, 2, 0, -2};
  builder.polygon("floor", "grey", floor);
  const std::vector<float> positions = {-1.5f, 0, 0, -0.5f, 0, 0, -1, 1, 0};
  const std::vector<std::uint32_t> indices = {0, 2, 1};
  builder.mesh("triangle", "orange", positions, indices)
      .sphere("ball", "orange", {0.8, 0.5, 0}, 0.5)
      .pointLight("lamp", {0, 3, -2}, {20, 20, 20});
  auto scene = builder.build();
  if (!scene) {
    std::fprintf(stderr, "%s\n", scene.message().c_str());
    return 1;
  }
  auto image = penumbra::api::render(scene.value());
  if (!image) {
    std::fprintf(stderr, "%s\n", image.message().c_str());
    return 1;
  }
  std::printf("built and rendered %d x %d\n", image->width, image->height);
  // A mistake is reported by build() with the loader's message.
  builder.sphere("bad", "no-such-material", {0, 0, 0}, 1);
  auto bad = builder.build();
  std::printf("expected error: %s\n", bad.message().c_str());
  return bad ? 1 : 0;
}
