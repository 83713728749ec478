// Mrays/s of the Whitted integrator (every ray kind: camera, shadow,
// reflection, refraction) against the bare Embree loop of the foundation
// benchmark (camera rays at pixel centres through rtcIntersect1 and coherent
// rtcIntersect16, no shading) on the same RTCScene, in the same run. Two
// scenes: cornell-glass (the shipped file) and a height field of about a
// million triangles with a mirror and a glass sphere under an area light.
//
//   bench_whitted [--threads=N] [--spp=N] [--scene=scenes/cornell-glass.json]
//
// The bare loop is the ceiling: coherent primary rays with nothing to shade.
// Whitted's rays are mostly incoherent shadow and secondary rays, each with a
// shading record, so the ratio is the price of the rendering around Embree.
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "engine/camera.h"
#include "engine/diagnostics.h"
#include "engine/scene_loader.h"
#include "raytrace/embree_scene.h"
#include "tools/bench/height_field.h"
#include "raytrace/renderer.h"

namespace penumbra {
namespace {

using Clock = std::chrono::steady_clock;

Scene heightFieldWithBalls(int n) {
  Scene s;
  Material white, mirror, glass, lamp;
  white.diffuse = Rgb(0.5f);
  mirror.mirror = Rgb(0.9f);
  glass.transmission = Rgb(1.0f);
  glass.ior = 1.5f;
  lamp.emission = Rgb(30.0f);
  const MaterialId w = s.addMaterial("white", white);
  const MaterialId m = s.addMaterial("mirror", mirror), g = s.addMaterial("glass", glass), l = s.addMaterial("lamp", lamp);
  s.meshes.push_back(bench::bumpyHeightField(n));
  s.meshInstances.push_back({0, Transform{}, w, "terrain"});
  s.shapes.push_back({Sphere{Vec3(-0.5f, 0.0f, -2.4f), 0.35f}, Transform{}, m, "mirror ball"});
  s.shapes.push_back({Sphere{Vec3(0.5f, -0.2f, -2.3f), 0.35f}, Transform{}, g, "glass ball"});
  s.polygons.push_back({{{-0.3f, 0.8f, -1.0f}, {0.3f, 0.8f, -1.0f}, {0.3f, 0.8f, -1.6f}, {-0.3f, 0.8f, -1.6f}}, l, "lamp"});
  s.camera.eye = {0, 0, 0};
  s.camera.lookAt = {0, 0, -1};
  s.camera.fovY = radians(45.0f);
  s.camera.width = s.camera.height = 512;
  s.render.lightSamples = 4;
  return s;
}

/// Camera rays at pixel centres, spp passes, through bare Embree; returns Mrays/s.
double bareLoop(const Scene& scene, const EmbreeScene& embree, int spp, bool packets, int threads) {
  const CameraFrame camera(scene.camera);
  const Camera& c = scene.camera;
  RTCScene rtc = embree.rtcScene();
  std::atomic<std::uint64_t> hits{0};
  tbb::task_arena arena(threads);
  const Clock::time_point start = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, (c.height + 3) / 4), [&](const tbb::blocked_range<int>& rows) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      if (packets) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      std::uint64_t n = 0;
      for (int pass = 0; pass < spp; ++pass)
        for (int r = rows.begin(); r != rows.end(); ++r)
          for (int bx = 0; bx < c.width; bx += 4) {
            alignas(64) int valid[16];
            alignas(64) RTCRayHit16 packet;
            for (int i = 0; i < 16; ++i) {
              const int x = bx + (i & 3), y = 4 * r + (i >> 2);
              const Ray ray = camera.generate(float(x) + 0.5f, float(y) + 0.5f);
              valid[i] = x < c.width && y < c.height ? -1 : 0;
              if (!packets) {
                if (!valid[i]) continue;
                RTCRayHit rh;
                rh.ray.org_x = ray.origin.x, rh.ray.org_y = ray.origin.y, rh.ray.org_z = ray.origin.z;
                rh.ray.dir_x = ray.direction.x, rh.ray.dir_y = ray.direction.y, rh.ray.dir_z = ray.direction.z;
                rh.ray.tnear = 0.0f, rh.ray.tfar = kInfinity, rh.ray.time = 0.0f, rh.ray.mask = ~0u;
                rh.ray.id = 0, rh.ray.flags = 0;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(rtc, &context, &rh);
                n += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? 1 : 0;
                continue;
              }
              packet.ray.org_x[i] = ray.origin.x, packet.ray.org_y[i] = ray.origin.y, packet.ray.org_z[i] = ray.origin.z;
              packet.ray.dir_x[i] = ray.direction.x, packet.ray.dir_y[i] = ray.direction.y;
              packet.ray.dir_z[i] = ray.direction.z;
              packet.ray.tnear[i] = 0.0f, packet.ray.tfar[i] = kInfinity, packet.ray.time[i] = 0.0f;
              packet.ray.mask[i] = ~0u, packet.ray.id[i] = 0, packet.ray.flags[i] = 0;
              packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
              packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
            }
            if (!packets) continue;
            rtcIntersect16(valid, rtc, &context, &packet);
            for (int i = 0; i < 16; ++i) n += valid[i] && packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? 1 : 0;
          }
      hits.fetch_add(n, std::memory_order_relaxed);
    });
  });
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return double(c.width) * double(c.height) * double(spp) / seconds * 1e-6;
}

void measure(const char* label, Scene& scene, int spp, int threads) {
  scene.render.integrator = "whitted";
  scene.render.spp = spp;
  RenderOptions options;
  options.settings = scene.render;
  options.threads = threads;
  options.showProgress = false;
  Result<RenderOutput> out = render(scene, options);
  if (!out) {
    std::fprintf(stderr, "%s: %s\n", label, out.error().message.c_str());
    return;
  }
  const Stats& stats = out.value().stats;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  Result<std::unique_ptr<EmbreeScene>> embree = EmbreeScene::build(scene);
  if (!embree) return;
  const double bare1 = bareLoop(scene, *embree.value(), spp, false, threads);
  const double bare16 = bareLoop(scene, *embree.value(), spp, true, threads);
  std::printf("| %s | %.0f | %.2f | %.1f | %.2f | %.2f | %.2f | %.3f |\n", label, stats.number("scene.triangles"),
              stats.number("render.seconds"), stats.number("rays.total") * 1e-6, stats.number("rays.mrays_per_second"),
              bare1, bare16, stats.number("rays.mrays_per_second") / std::max(bare1, bare16));
}

}  // namespace
}  // namespace penumbra

int main(int argc, char** argv) {
  using namespace penumbra;
  int threads = 2, spp = 4;
  std::string scenePath = "scenes/cornell-glass.json";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--threads=", 10) == 0) threads = std::atoi(argv[i] + 10);
    else if (std::strncmp(argv[i], "--spp=", 6) == 0) spp = std::atoi(argv[i] + 6);
    else if (std::strncmp(argv[i], "--scene=", 8) == 0) scenePath = argv[i] + 8;
    else {
      std::fprintf(stderr, "usage: bench_whitted [--threads=N] [--spp=N] [--scene=FILE]\n");
      return 2;
    }
  }
  std::printf("| scene | triangles | whitted seconds | whitted Mrays | whitted Mrays/s | bare rtcIntersect1 Mrays/s | "
              "bare rtcIntersect16 Mrays/s | whitted / fastest bare |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
  Diagnostics diagnostics;
  Result<Scene> cornell = loadScene(scenePath, diagnostics);
  if (!cornell) {
    std::fprintf(stderr, "%s\n", cornell.error().message.c_str());
    return 1;
  }
  measure("cornell-glass", cornell.value(), spp, threads);
  Scene field = heightFieldWithBalls(708);
  measure("height field + balls", field, spp, threads);
  return 0;
}
