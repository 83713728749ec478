// The camera, render, radiosity and lights sections. Their parameters,
// units and defaults are tabled in docs/scene-format.md; the defaults
// themselves live in engine/camera.h and engine/settings.h.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "engine/scene_loader_keys.h"
#include "engine/scene_loader_parts.h"
#include "engine/setting_names.h"
#include "engine/settings_limits.h"

namespace penumbra::scene_detail {
namespace {

/// An integer within its entry of engine/settings_limits.h, or an error here.
std::int64_t readSetting(const Node& node, const IntLimit& limit) {
  const std::int64_t v = readInteger(node, std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
  if (const std::string why = outOfRange(limit, v); !why.empty()) node.fail(fmt::format("{} is out of range", v), why);
  return v;
}

double readSetting(const Node& node, const RealLimit& limit) {
  const double v = readNumber(node);
  if (const std::string why = outOfRange(limit, v); !why.empty())
    node.fail(fmt::format("{} is out of range", number(v)), why);
  return v;
}

/// One of an enumerated setting's names (engine/setting_names.h), as its value.
template <class Enum>
Enum readSettingChoice(const Node& node) {
  static constexpr auto kNames = settingNames<Enum>();
  return *parseSetting<Enum>(readChoice(node, kNames));
}

// Angle between two non-zero directions below which they count as parallel.
constexpr float kParallelSine = 1e-4f;

bool parallel(const Vec3& a, const Vec3& b) {
  return glm::length(glm::cross(glm::normalize(a), glm::normalize(b))) < kParallelSine;
}

float positiveFloat(const Node& node, const char* meaning) {
  const float v = readFloat(node);
  if (!(v > 0.0f)) node.fail(fmt::format("{} is {}, but it must be positive", meaning, number(v)));
  return v;
}

float nonNegativeFloat(const Node& node, const char* meaning) {
  const float v = readFloat(node);
  if (v < 0.0f) node.fail(fmt::format("{} is {}, but it must not be negative", meaning, number(v)));
  return v;
}

Vec3 nonNegativeRgb(const Node& node, const char* meaning) {
  const Vec3 c = readRgb(node);
  if (c.x < 0.0f || c.y < 0.0f || c.z < 0.0f)
    node.fail(fmt::format("{} {} has a negative channel", meaning, vec3Text(c)), "use values of at least 0");
  return c;
}

Vec3 direction(const Node& node, const char* meaning) {
  const Vec3 d = readVec3(node);
  if (d == Vec3(0.0f)) node.fail(fmt::format("{} is the zero vector, which points nowhere", meaning));
  return d;
}

}  // namespace

void readCamera(const Node& node, Camera& camera) {
  const ObjectReader r(node, "camera", keys::kCamera);
  const Node lookAtNode = r.require("look_at");
  camera.eye = readVec3(r.require("eye"));
  camera.lookAt = readVec3(lookAtNode);
  if (camera.eye == camera.lookAt)
    lookAtNode.fail(fmt::format("look_at {} equals eye, so the camera has no viewing direction",
                                vec3Text(camera.lookAt)),
                    "look_at must be a point in front of the camera, away from eye");
  if (const auto up = r.get("up")) {
    camera.up = readVec3(*up);
    if (camera.up == Vec3(0.0f)) up->fail("up is the zero vector", "use a direction such as [0, 1, 0]");
    if (parallel(camera.up, camera.lookAt - camera.eye))
      up->fail(fmt::format("up {} is parallel to the viewing direction look_at - eye = {}", vec3Text(camera.up),
                           vec3Text(camera.lookAt - camera.eye)),
               "choose an up vector across the view, e.g. [0, 1, 0] for a horizontal view");
  } else if (parallel(camera.up, camera.lookAt - camera.eye)) {
    node.fail("the default up [0, 1, 0] is parallel to the viewing direction (the camera looks straight up or down)",
              "give \"up\" explicitly, e.g. [0, 0, 1]");
  }
  if (const auto fov = r.get("fov_y")) {
    const float degrees = readFloat(*fov);
    if (!(degrees > 0.0f && degrees < 180.0f))
      fov->fail(fmt::format("fov_y is {} degrees, outside (0, 180)", number(degrees)),
                "give the full vertical field of view in degrees, e.g. 39.3");
    camera.fovY = radians(degrees);
  }
  if (const auto res = r.get("resolution")) {
    const OrderedJson& j = res->json();
    if (!j.is_array() || j.size() != 2)
      res->fail(fmt::format("expected [width, height] in pixels, got {}", describe(j)));
    // The pixel count first: it is the limit a huge request meets, and says so in pixels.
    const std::int64_t width = readInteger(res->element(0), 1, limits::kMaxPixels);
    const std::int64_t height = readInteger(res->element(1), 1, limits::kMaxPixels);
    if (width * height > limits::kMaxPixels)
      res->fail(fmt::format("{} x {} is {} pixels, more than the 2^31 an image can hold", width, height,
                            width * height),
                "render a smaller image (or tiles of it)");
    camera.width = int(readSetting(res->element(0), limits::kResolution));
    camera.height = int(readSetting(res->element(1), limits::kResolution));
  }
  camera.lensRadius = 0.0f;
  if (const auto lens = r.get("lens_radius")) camera.lensRadius = nonNegativeFloat(*lens, "lens_radius");
  camera.focusDistance = glm::length(camera.lookAt - camera.eye);  // look_at is in focus unless told otherwise
  if (const auto focus = r.get("focus_distance")) camera.focusDistance = positiveFloat(*focus, "focus_distance");
}

void readRenderSettings(const Node& node, RenderSettings& s) {
  using namespace limits;
  const ObjectReader r(node, "render", keys::kRender);
  if (const auto n = r.get("spp")) s.spp = int(readSetting(*n, kSpp));
  if (const auto n = r.get("max_depth")) s.maxDepth = int(readSetting(*n, kMaxDepth));
  if (const auto n = r.get("seed")) s.seed = std::uint64_t(readSetting(*n, kSeed));
  if (const auto n = r.get("integrator")) s.integrator = readChoice(*n, {"raycast", "whitted", "path", "radiosity", "hybrid"});
  if (const auto n = r.get("min_weight")) s.minWeight = float(readSetting(*n, kMinWeight));
  if (const auto n = r.get("light_samples")) s.lightSamples = int(readSetting(*n, kLightSamples));
  if (const auto f = r.get("filter")) {
    const ObjectReader fr(*f, "filter", keys::kFilter);
    if (const auto t = fr.get("type")) s.filter = readSettingChoice<FilterKind>(*t);
    if (const auto radius = fr.get("radius")) s.filterRadius = float(readSetting(*radius, kFilterRadius));
  }
  if (const auto n = r.get("exposure")) s.exposure = float(readSetting(*n, kExposure));
  if (const auto n = r.get("tone_map")) s.toneMap = readSettingChoice<ToneMap>(*n);
  if (const auto n = r.get("ambient")) s.ambient = float(readSetting(*n, kAmbient));
  if (const auto n = r.get("fresnel")) s.fresnel = readSettingChoice<FresnelMode>(*n);
  if (const auto n = r.get("adaptive")) s.adaptiveThreshold = float(readSetting(*n, kAdaptive));
  if (const auto n = r.get("sampler")) s.sampler = readSettingChoice<SamplerKind>(*n);
}

void readRadiositySettings(const Node& node, RadiositySettings& s) {
  using namespace limits;
  const ObjectReader r(node, "radiosity", keys::kRadiosity);
  if (const auto n = r.get("max_element_area")) s.maxElementArea = readSetting(*n, kMaxElementArea);
  if (const auto n = r.get("max_element_edge")) s.maxElementEdge = readSetting(*n, kMaxElementEdge);
  if (const auto n = r.get("tessellation_tolerance")) s.tessellationTolerance = readSetting(*n, kTessellationTolerance);
  if (const auto n = r.get("form_factors")) s.formFactors = readSettingChoice<FormFactorKind>(*n);
  if (const auto n = r.get("hemicube_resolution")) s.hemicubeResolution = int(readSetting(*n, kHemicubeResolution));
  if (const auto n = r.get("hemicube_subdivide")) s.hemicubeSubdivide = readSetting(*n, kHemicubeSubdivide);
  if (const auto n = r.get("raycast_samples")) s.raycastSamples = int(readSetting(*n, kRaycastSamples));
  if (const auto n = r.get("solver")) s.solver = readSettingChoice<SolverKind>(*n);
  if (const auto n = r.get("tolerance")) s.tolerance = readSetting(*n, kTolerance);
  if (const auto n = r.get("max_iterations")) s.maxIterations = int(readSetting(*n, kMaxIterations));
  if (const auto n = r.get("adaptive_threshold")) s.adaptiveThreshold = readSetting(*n, kAdaptiveThreshold);
  if (const auto n = r.get("adaptive_passes")) s.adaptivePasses = int(readSetting(*n, kAdaptivePasses));
  if (const auto n = r.get("max_elements")) s.maxElements = int(readSetting(*n, kMaxElements));
}

void readLights(const Node& node, Lights& lights) {
  const std::size_t count = requireArray(node, 0, "lights");
  for (std::size_t i = 0; i < count; ++i) {
    const Node light = node.element(i);
    if (!light.json().is_object() || !light.json().contains("type"))
      light.fail("a light needs a \"type\": \"point\", \"spot\" or \"directional\"");
    const std::string type = readChoice(light.member("type"), {"point", "spot", "directional"});
    if (type == "point") {
      const ObjectReader r(light, "a point light", {"type", "name", "position", "intensity"});
      if (const auto n = r.get("name")) readString(*n);
      lights.points.push_back({readVec3(r.require("position")), nonNegativeRgb(r.require("intensity"), "intensity")});
    } else if (type == "spot") {
      const ObjectReader r(light, "a spot light",
                           {"type", "name", "position", "look_at", "direction", "intensity", "angle",
                            "falloff_start"});
      if (const auto n = r.get("name")) readString(*n);
      SpotLight spot{};
      spot.position = readVec3(r.require("position"));
      if (r.has("look_at") == r.has("direction"))
        light.fail("a spot light needs exactly one of \"look_at\" (a point) and \"direction\" (a vector)");
      if (const auto at = r.get("look_at")) {
        const Vec3 target = readVec3(*at);
        if (target == spot.position) at->fail("look_at equals position, so the spot light has no direction");
        spot.direction = glm::normalize(target - spot.position);
      } else {
        spot.direction = glm::normalize(direction(r.require("direction"), "direction"));
      }
      spot.intensity = nonNegativeRgb(r.require("intensity"), "intensity");
      float angle = 30.0f;
      if (const auto a = r.get("angle")) {
        angle = readFloat(*a);
        if (!(angle > 0.0f && angle <= 90.0f))
          a->fail(fmt::format("angle is {} degrees, outside (0, 90]", number(angle)),
                  "it is the cone's half-angle in degrees");
      }
      float falloffStart = angle;
      if (const auto f = r.get("falloff_start")) {
        falloffStart = readFloat(*f);
        if (!(falloffStart >= 0.0f && falloffStart <= angle))
          f->fail(fmt::format("falloff_start is {} degrees, outside [0, angle = {}]", number(falloffStart),
                              number(angle)),
                  "it is the half-angle where the smooth falloff to the cone's edge begins");
      }
      spot.cosCutoff = std::cos(radians(angle));
      spot.cosFalloffStart = std::cos(radians(falloffStart));
      lights.spots.push_back(spot);
    } else {
      const ObjectReader r(light, "a directional light", {"type", "name", "direction", "irradiance"});
      if (const auto n = r.get("name")) readString(*n);
      const Vec3 d = glm::normalize(direction(r.require("direction"), "direction"));
      lights.directionals.push_back({d, nonNegativeRgb(r.require("irradiance"), "irradiance")});
    }
  }
}

}  // namespace penumbra::scene_detail
