// Render a scene file into memory and print the mean colour.
#include <penumbra/penumbra.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  auto scene = penumbra::api::Scene::load(argv[1], {"camera.resolution=[64,64]", "render.integrator=path"});
  if (!scene) {
    std::fprintf(stderr, "%s\n", scene.message().c_str());
    return 1;
  }
  penumbra::api::RenderOptions options;
  options.spp = 4;
  options.aovs = "albedo";
  auto image = penumbra::api::render(scene.value(), options);
  if (!image) {
    std::fprintf(stderr, "%s\n", image.message().c_str());
    return 1;
  }
  double sum[3] = {0, 0, 0};
  for (std::size_t i = 0; i < image->rgb.size(); ++i) sum[i % 3] += image->rgb[i];
  const double pixels = double(image->width) * image->height;
  std::printf("penumbra %s: %d x %d, mean %.4f %.4f %.4f\n", penumbra::api::version(), image->width, image->height,
              sum[0] / pixels, sum[1] / pixels, sum[2] / pixels);
  return 0;
}
