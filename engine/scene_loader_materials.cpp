// The materials section: name -> {diffuse, emission, specular, shininess,
// mirror, transmission, ior, absorption, checker, texture}. Missing fields
// are zero (ior 1), so a material pays only for what it names (design.md).
#include <fmt/format.h>

#include <map>

#include "engine/scene_loader_keys.h"
#include "engine/scene_loader_parts.h"

namespace penumbra::scene_detail {
namespace {

/// Image files read so far, by canonical path: each is loaded once however
/// many materials use it.
class TextureLibrary {
 public:
  TextureLibrary(Scene& scene, Diagnostics& diagnostics) : scene_(scene), diagnostics_(diagnostics) {}

  std::int32_t load(const Node& fileNode) {
    const std::string written = readString(fileNode);
    if (written.empty()) fileNode.fail("the texture file name is empty", "name an image file, e.g. \"wood.png\"");
    std::filesystem::path file(written);
    if (file.is_relative()) file = scene_.sourcePath.parent_path() / file;
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
    const std::filesystem::path key = ec ? file.lexically_normal() : canonical;
    if (const auto it = loaded_.find(key); it != loaded_.end()) return it->second;
    std::size_t clamped = 0;
    Result<Texture> texture = loadTexture(key, written, &clamped);
    if (!texture)
      fileNode.fail(texture.error().message,
                    "check the path (relative paths start at the scene file's folder) and that OpenImageIO reads "
                    "the format (.png, .jpg, .exr, .hdr, .tif, .ppm, ...)");
    if (clamped > 0)
      diagnostics_.warn("texture-above-one",
                        fmt::format("{}: texture {} has {} texels with a channel outside [0, 1]; clamped, since a "
                                    "reflectance above 1 would create energy",
                                    fileNode.where().str(), written, clamped));
    const std::int32_t id = std::int32_t(scene_.textures.size());
    scene_.textures.push_back(std::move(texture.value()));
    loaded_.emplace(key, id);
    return id;
  }
  const Scene& scene() const { return scene_; }

 private:
  Scene& scene_;
  Diagnostics& diagnostics_;
  std::map<std::filesystem::path, std::int32_t> loaded_;
};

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

Material readMaterial(const Node& node, const std::string& name, Diagnostics& diagnostics,
                      TextureLibrary& textures) {
  const ObjectReader r(node, "a material", keys::kMaterial);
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

  if (const auto t = r.get("texture")) {
    // An image for the diffuse reflectance, looked up at the surface's uv
    // times `scale`; "diffuse", if given, tints it.
    if (r.has("checker"))
      t->failAtKey(fmt::format("material \"{}\" has both \"texture\" and \"checker\"", name),
                   "both set the diffuse reflectance; keep one");
    if (t->json().is_string()) {
      m.diffuseTexture = textures.load(*t);  // "texture": "file.png" is short for {"file": "file.png"}
    } else {
      const ObjectReader tr(*t, "texture", {"file", "scale", "wrap"});
      m.diffuseTexture = textures.load(tr.require("file"));
      if (const auto s = tr.get("scale")) {
        if (s->json().is_array()) {
          if (requireArray(*s, 2, "texture scale [u, v]") != 2) s->fail("a texture scale is one number or [u, v]");
          m.textureScale = Vec2(readFloat(s->element(0)), readFloat(s->element(1)));
        } else {
          m.textureScale = Vec2(readFloat(*s));
        }
        if (m.textureScale.x == 0.0f || m.textureScale.y == 0.0f)
          s->fail("a texture scale of 0 maps the whole surface to one point of the image",
                  "it multiplies the surface's uv: 1 maps uv [0, 1] onto the image once, 4 repeats it 4 times");
      }
      if (const auto w = tr.get("wrap"))
        m.textureWrap = readChoice(*w, {"repeat", "clamp"}) == "clamp" ? TextureWrap::Clamp : TextureWrap::Repeat;
    }
    m.textureTint = r.has("diffuse") ? m.diffuse : Rgb(1.0f);
    m.diffuse = meanReflectance(m, textures.scene().textures);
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
  TextureLibrary textures(scene, diagnostics);
  for (const auto& [name, value] : node.json().items()) {
    const Node material = node.member(name);
    if (name.empty()) material.failAtKey("a material name is empty", "name it, e.g. \"white\"");
    scene.addMaterial(name, readMaterial(material, name, diagnostics, textures));
  }
}

}  // namespace penumbra::scene_detail
