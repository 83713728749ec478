// The materials section: name -> {diffuse, emission, specular, shininess,
// mirror, transmission, ior, absorption}. Missing fields are zero (ior 1),
// so a material pays only for what it names (design.md).
#include <fmt/format.h>

#include "engine/scene_loader_parts.h"

namespace penumbra::scene_detail {
namespace {

// Reflectances are fractions of the light arriving: outside [0, 1] the
// surface would create or destroy energy per channel.
Rgb reflectance(const Node& node, const char* key) {
  const Rgb c = readRgb(node);
  for (int channel = 0; channel < 3; ++channel) {
    if (c[channel] < 0.0f || c[channel] > 1.0f)
      node.fail(fmt::format("{} {} has {} channel {} outside [0, 1]", key, vec3Text(c),
                            channel == 0 ? "its red" : channel == 1 ? "its green" : "its blue", number(c[channel])),
                "a reflectance is the fraction of light reflected, from 0 to 1 per channel");
  }
  return c;
}

Material readMaterial(const Node& node, const std::string& name, Diagnostics& diagnostics) {
  const ObjectReader r(node, "a material",
                       {"diffuse", "emission", "specular", "shininess", "mirror", "transmission", "ior", "absorption",
                        "texture", "checker"});
  if (const auto t = r.get("texture"))
    t->failAtKey(fmt::format("material \"{}\": \"texture\" is reserved for image textures, which this build does "
                             "not support yet",
                             name),
                 "remove it and give \"diffuse\" a colour");
  Material m;
  if (const auto n = r.get("diffuse")) m.diffuse = reflectance(*n, "diffuse");
  if (const auto n = r.get("specular")) m.specular = reflectance(*n, "specular");
  if (const auto n = r.get("mirror")) m.mirror = reflectance(*n, "mirror");
  if (const auto n = r.get("transmission")) m.transmission = reflectance(*n, "transmission");
  if (const auto n = r.get("emission")) {
    m.emission = readRgb(*n);
    if (m.emission.x < 0.0f || m.emission.y < 0.0f || m.emission.z < 0.0f)
      n->fail(fmt::format("emission {} has a negative channel", vec3Text(m.emission)),
              "emission is radiance, W sr^-1 m^-2, at least 0 per channel");
  }
  if (const auto n = r.get("shininess")) {
    m.shininess = readFloat(*n);
    if (m.shininess < 0.0f) n->fail(fmt::format("shininess is {}, but it must not be negative", number(m.shininess)));
  }
  if (const auto n = r.get("ior")) {
    m.ior = readFloat(*n);
    if (!(m.ior > 0.0f))
      n->fail(fmt::format("ior is {}, but an index of refraction must be positive", number(m.ior)),
              "glass is about 1.5, water 1.33");
  }
  if (const auto n = r.get("absorption")) {
    m.absorption = readRgb(*n);
    if (m.absorption.x < 0.0f || m.absorption.y < 0.0f || m.absorption.z < 0.0f)
      n->fail(fmt::format("absorption {} has a negative channel", vec3Text(m.absorption)),
              "absorption is a coefficient per scene unit, at least 0");
  }

  if (const auto c = r.get("checker")) {
    // Squares of side `scale` alternating between the two colours; the first is the diffuse reflectance.
    const ObjectReader cr(*c, "checker", {"colors", "scale"});
    const Node colors = cr.require("colors");
    const Node scale = cr.require("scale");
    if (requireArray(colors, 2, "checker colors") != 2) colors.fail("checker colors must be two reflectances");
    m.diffuse = reflectance(colors.element(0), "checker color");
    m.checkerColor = reflectance(colors.element(1), "checker color");
    m.checkerScale = readFloat(scale);
    if (!(m.checkerScale > 0.0f))
      scale.fail(fmt::format("checker scale is {}, but it must be positive", number(m.checkerScale)),
                 "it is the side of one square in scene units");
  }

  const Rgb total = m.diffuse + m.specular + m.mirror + m.transmission;
  if (maxComponent(total) > 1.0f)
    diagnostics.warn("energy-gain",
                     fmt::format("{}: material \"{}\" reflects more than it receives: diffuse + specular + mirror + "
                                 "transmission = {} exceeds 1 in some channel (energy gain); scale them down",
                                 node.where().str(), name, vec3Text(total)));
  return m;
}

}  // namespace

void readMaterials(const Node& node, Scene& scene, Diagnostics& diagnostics) {
  if (!node.json().is_object())
    node.fail(fmt::format("expected an object of named materials, got {}", describe(node.json())),
              "write \"materials\": {\"white\": {\"diffuse\": [0.73, 0.73, 0.73]}}");
  for (const auto& [name, value] : node.json().items()) {
    const Node material = node.member(name);
    if (name.empty()) material.failAtKey("a material name is empty", "name it, e.g. \"white\"");
    scene.addMaterial(name, readMaterial(material, name, diagnostics));
  }
}

}  // namespace penumbra::scene_detail
