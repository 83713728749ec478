// The camera, render, radiosity and lights sections. Their parameters,
// units and defaults are tabled in docs/scene-format.md; the defaults
// themselves live in engine/camera.h and engine/settings.h.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "engine/scene_loader_parts.h"

namespace penumbra::scene_detail {
namespace {

constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
constexpr std::int64_t kMaxPixels = std::int64_t(1) << 31;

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
  const ObjectReader r(node, "camera",
                       {"eye", "look_at", "up", "fov_y", "resolution", "lens_radius", "focus_distance"});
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
    camera.width = int(readInteger(res->element(0), 1, kIntMax));
    camera.height = int(readInteger(res->element(1), 1, kIntMax));
    if (std::int64_t(camera.width) * camera.height > kMaxPixels)
      res->fail(fmt::format("{} x {} is {} pixels, more than the 2^31 an image can hold", camera.width,
                            camera.height, std::int64_t(camera.width) * camera.height),
                "render a smaller image (or tiles of it)");
  }
  camera.lensRadius = 0.0f;
  if (const auto lens = r.get("lens_radius")) camera.lensRadius = nonNegativeFloat(*lens, "lens_radius");
  camera.focusDistance = glm::length(camera.lookAt - camera.eye);  // look_at is in focus unless told otherwise
  if (const auto focus = r.get("focus_distance")) camera.focusDistance = positiveFloat(*focus, "focus_distance");
}

void readRenderSettings(const Node& node, RenderSettings& s) {
  const ObjectReader r(node, "render",
                       {"spp", "max_depth", "seed", "integrator", "min_weight", "light_samples", "filter", "exposure",
                        "tone_map", "ambient", "fresnel", "adaptive"});
  if (const auto n = r.get("spp")) s.spp = int(readInteger(*n, 1, kIntMax));
  if (const auto n = r.get("max_depth")) s.maxDepth = int(readInteger(*n, 0, 10000));
  if (const auto n = r.get("seed")) s.seed = std::uint64_t(readInteger(*n, 0, std::numeric_limits<std::int64_t>::max()));
  if (const auto n = r.get("integrator")) s.integrator = readChoice(*n, {"raycast", "whitted", "path", "radiosity", "hybrid"});
  if (const auto n = r.get("min_weight")) {
    s.minWeight = readFloat(*n);
    if (!(s.minWeight >= 0.0f && s.minWeight < 1.0f))
      n->fail(fmt::format("min_weight is {}, outside [0, 1)", number(s.minWeight)),
              "it is the throughput below which a ray-tree branch is cut, e.g. 0.001");
  }
  if (const auto n = r.get("light_samples")) s.lightSamples = int(readInteger(*n, 1, 1 << 16));
  if (const auto f = r.get("filter")) {
    const ObjectReader fr(*f, "filter", {"type", "radius"});
    if (const auto t = fr.get("type")) {
      const std::string type = readChoice(*t, {"box", "tent", "gaussian", "mitchell"});
      s.filter = type == "box"    ? FilterKind::Box
                 : type == "tent" ? FilterKind::Tent
                 : type == "gaussian" ? FilterKind::Gaussian
                                      : FilterKind::Mitchell;
    }
    if (const auto radius = fr.get("radius")) {
      s.filterRadius = positiveFloat(*radius, "the filter radius");
      if (s.filterRadius > 64.0f) radius->fail("the filter radius is over 64 pixels", "use a radius of a few pixels");
    }
  }
  if (const auto n = r.get("exposure")) s.exposure = readFloat(*n);
  if (const auto n = r.get("tone_map")) s.toneMap = readChoice(*n, {"clamp", "reinhard", "aces"});
  if (const auto n = r.get("ambient")) s.ambient = nonNegativeFloat(*n, "ambient");
  if (const auto n = r.get("fresnel")) s.fresnel = readChoice(*n, {"exact", "schlick"});
  if (const auto n = r.get("adaptive")) s.adaptiveThreshold = nonNegativeFloat(*n, "adaptive");
}

void readRadiositySettings(const Node& node, RadiositySettings& s) {
  const ObjectReader r(node, "radiosity",
                       {"max_element_area", "max_element_edge", "tessellation_tolerance", "form_factors", "hemicube_resolution",
                        "raycast_samples", "solver", "tolerance", "max_iterations", "adaptive_threshold",
                        "adaptive_passes", "max_elements"});
  if (const auto n = r.get("max_element_area")) s.maxElementArea = nonNegativeFloat(*n, "max_element_area");
  if (const auto n = r.get("max_element_edge")) s.maxElementEdge = nonNegativeFloat(*n, "max_element_edge");
  if (const auto n = r.get("tessellation_tolerance"))
    s.tessellationTolerance = nonNegativeFloat(*n, "tessellation_tolerance");
  if (const auto n = r.get("form_factors")) s.formFactors = readChoice(*n, {"hemicube", "raycast", "analytic"});
  if (const auto n = r.get("hemicube_resolution")) s.hemicubeResolution = int(readInteger(*n, 1, 16384));
  if (const auto n = r.get("raycast_samples")) s.raycastSamples = int(readInteger(*n, 1, 1 << 20));
  if (const auto n = r.get("solver")) s.solver = readChoice(*n, {"jacobi", "gauss-seidel", "southwell"});
  if (const auto n = r.get("tolerance")) {
    s.tolerance = readNumber(*n);
    if (!(s.tolerance > 0.0 && s.tolerance < 1.0))
      n->fail(fmt::format("tolerance is {}, outside (0, 1)", number(s.tolerance)),
              "it is the relative residual at which the solver stops, e.g. 1e-4");
  }
  if (const auto n = r.get("max_iterations")) s.maxIterations = int(readInteger(*n, 1, kIntMax));
  if (const auto n = r.get("adaptive_threshold")) s.adaptiveThreshold = nonNegativeFloat(*n, "adaptive_threshold");
  if (const auto n = r.get("adaptive_passes")) s.adaptivePasses = int(readInteger(*n, 0, 64));
  if (const auto n = r.get("max_elements")) s.maxElements = int(readInteger(*n, 1, kIntMax));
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
