// wavefront_bench: the GPU renderer against raytrace's render() on the
// shipped scenes, at their own resolution and spp (or --width / --spp), in
// one table: wall times, kernel time per stage, Mrays/s per ray kind and the
// PSNR of the GPU image against the CPU's. Exit status 1 when a PSNR is
// below 40 dB or a render fails. Runs on the device machine.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cuda/device.h"
#include "cuda/wavefront.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"
#include "raytrace/renderer.h"

namespace penumbra::cuda {
namespace {

/// PSNR over every channel clamped to [0, 1] (tests/cuda/wavefront_reference.h's definition).
double psnr(const Image& reference, const Image& test) {
  double sum = 0.0;
  for (std::size_t i = 0; i < reference.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double a = std::fmin(std::fmax(double(reference.pixels[i][c]), 0.0), 1.0);
      const double b = std::fmin(std::fmax(double(test.pixels[i][c]), 0.0), 1.0);
      sum += (a - b) * (a - b);
    }
  const double mse = sum / (3.0 * double(reference.pixels.size()));
  return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : INFINITY;
}

struct Case {
  const char* file;
  const char* integrator;
};

int run(int width, int spp) {
  std::printf("device: %s\n", deviceDescription(0).c_str());
  std::printf("%-18s %-8s %9s %4s %8s %8s %9s %8s %8s %8s %8s %8s\n", "scene", "integr", "size", "spp", "cpu_s",
              "gpu_s", "kernel_ms", "prim_Mr", "sec_Mr", "shad_Mr", "all_Mr", "psnr_dB");
  const Case cases[] = {{"cornell-box.json", "raycast"}, {"cornell-box.json", "whitted"},
                        {"whitted.json", "whitted"},     {"cornell-glass.json", "whitted"}};
  bool ok = true;
  for (const Case& c : cases) {
    Diagnostics diagnostics;
    Result<Scene> loaded = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/" + c.file, diagnostics);
    if (!loaded) {
      std::printf("error: %s\n", loaded.error().message.c_str());
      ok = false;
      continue;
    }
    Scene& scene = loaded.value();
    if (width > 0) {
      const float aspect = scene.camera.aspect();
      scene.camera.width = width;
      scene.camera.height = std::max(1, int(std::lround(float(width) / aspect)));
    }
    RenderOptions cpuOptions;
    cpuOptions.settings = scene.render;
    cpuOptions.settings.integrator = c.integrator;
    if (spp > 0) cpuOptions.settings.spp = spp;
    cpuOptions.showProgress = false;
    const Result<RenderOutput> cpu = render(scene, cpuOptions);
    // Twice: the first run pays for the context and the module load.
    Result<GpuRenderOutput> gpu = renderOnGpu(scene, cpuOptions.settings);
    if (gpu) gpu = renderOnGpu(scene, cpuOptions.settings);
    if (!cpu || !gpu) {
      std::printf("error: %s: %s\n", c.file, (!cpu ? cpu.error().message : gpu.error().message).c_str());
      ok = false;
      continue;
    }
    const Stats& s = gpu.value().stats;
    const double db = psnr(cpu.value().image, gpu.value().image);
    ok = ok && db >= 40.0;
    const std::string size = std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height);
    std::printf("%-18s %-8s %9s %4d %8.3f %8.3f %9.2f %8.0f %8.0f %8.0f %8.0f %8.1f\n", c.file, c.integrator,
                size.c_str(), int(s.number("render.spp")), cpu.value().stats.number("render.seconds"),
                s.number("render.seconds"), s.number("gpu.kernel_ms_total"),
                s.number("rays.primary_mrays_per_second"), s.number("rays.secondary_mrays_per_second"),
                s.number("rays.shadow_mrays_per_second"), s.number("rays.mrays_per_second"), db);
    std::printf("  kernel ms:");
    for (const auto& [key, value] : s.entries())
      if (key.rfind("gpu.kernel_ms.", 0) == 0) std::printf(" %s %.2f", key.c_str() + 14, std::get<double>(value));
    std::printf("\n  rays: primary %lld secondary %lld shadow %lld (CPU: %lld %lld %lld)\n",
                (long long)s.number("rays.primary"), (long long)s.number("rays.secondary"),
                (long long)s.number("rays.shadow"), (long long)cpu.value().stats.number("rays.primary"),
                (long long)cpu.value().stats.number("rays.secondary"),
                (long long)cpu.value().stats.number("rays.shadow"));
  }
  std::printf("%s\n", ok ? "wavefront_bench: all PSNR >= 40 dB" : "wavefront_bench: FAILED");
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace penumbra::cuda

int main(int argc, char** argv) {
  int width = 0, spp = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--width") == 0) width = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--spp") == 0) spp = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: wavefront_bench [--width W] [--spp N]\n");
      return 2;
    }
  }
  if (penumbra::cuda::deviceCount() == 0) {
    std::fprintf(stderr, "wavefront_bench: %s\n", penumbra::cuda::deviceDescription(0).c_str());
    return 1;
  }
  return penumbra::cuda::run(width, spp);
}
