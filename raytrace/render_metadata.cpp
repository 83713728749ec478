#include "raytrace/render_metadata.h"

#include <fmt/format.h>

#include "engine/render_checks.h"
#include "engine/setting_names.h"

namespace penumbra {

std::array<float, 16> cameraToWorld(const Camera& camera) {
  const CameraFrame f(camera);
  return {f.right.x, f.upward.x, f.back.x, f.eye.x,  //
          f.right.y, f.upward.y, f.back.y, f.eye.y,  //
          f.right.z, f.upward.z, f.back.z, f.eye.z,  //
          0.0f,      0.0f,       0.0f,     1.0f};
}

ImageMetadata renderMetadata(const Scene& scene, const RenderOptions& options, const RenderOutput& output) {
  const RenderSettings& s = options.settings;
  ImageMetadata meta;
  meta.spp = s.spp;
  meta.renderSeconds = output.stats.number("render.seconds");
  meta.seed = s.seed;
  meta.scene = scene.sourcePath.filename().string();
  meta.integrator = s.integrator;
  meta.cameraToWorld = cameraToWorld(scene.camera);
  const auto add = [&](const char* key, std::string value) { meta.attributes.emplace_back(key, std::move(value)); };
  add("penumbra:spp_rendered", std::to_string(squareSampleCount(s.spp)));
  add("penumbra:max_depth", std::to_string(s.maxDepth));
  add("penumbra:light_samples", std::to_string(s.lightSamples));
  add("penumbra:sampler", std::string(settingName(samplerOf(s))));
  add("penumbra:min_weight", fmt::format("{:g}", s.minWeight));
  add("penumbra:filter", fmt::format("{} {:g}", settingName(s.filter), s.filterRadius));
  add("penumbra:fov_y_degrees", fmt::format("{:g}", scene.camera.fovY * 180.0f / kPi));
  add("penumbra:resolution", fmt::format("{}x{}", scene.camera.width, scene.camera.height));
  if (s.integrator == "whitted" || s.integrator == "hybrid") {
    add("penumbra:fresnel", std::string(settingName(s.fresnel)));
    add("penumbra:ambient", fmt::format("{:g}", s.ambient));
    add("penumbra:adaptive", fmt::format("{:g}", s.adaptiveThreshold));
  }
  if (options.crop)
    add("penumbra:crop", fmt::format("{},{},{},{}", options.crop->x0, options.crop->y0, options.crop->x1, options.crop->y1));
  add("penumbra:exposure", fmt::format("{:g}", s.exposure));
  add("penumbra:tone_map", std::string(settingName(s.toneMap)));
  if (output.partial()) {
    add("penumbra:partial", output.completion == Completion::Cancelled ? "interrupted" : "time limit");
    add("penumbra:samples_done",
        output.samplesMost > output.samplesAll ? fmt::format("{} to {}", output.samplesAll, output.samplesMost)
                                               : std::to_string(output.samplesAll));
  }
  return meta;
}

}  // namespace penumbra
