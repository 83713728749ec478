#pragma once
// Delta lights. Area lights are not here: any geometry whose material emits
// is an area light, found by the ray tracer when it builds its light list.
#include <vector>

#include "engine/math.h"

namespace penumbra {

struct PointLight {
  Vec3 position;
  Rgb intensity;  // radiant intensity, W/sr
};

struct SpotLight {
  Vec3 position;
  Vec3 direction;         // unit, the cone's axis
  Rgb intensity;          // W/sr on the axis
  float cosCutoff;        // cosine of the cone's half angle: no light outside
  float cosFalloffStart;  // cosine of the half angle where the smooth falloff starts
};

struct DirectionalLight {
  Vec3 direction;  // unit, the direction the light travels
  Rgb irradiance;  // W/m^2 on a surface facing the light
};

struct Lights {
  std::vector<PointLight> points;
  std::vector<SpotLight> spots;
  std::vector<DirectionalLight> directionals;

  std::size_t count() const { return points.size() + spots.size() + directionals.size(); }
};

}  // namespace penumbra
