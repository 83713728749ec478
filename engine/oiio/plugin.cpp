// The formats other than PFM, through OpenImageIO: the plugin module that
// the engine loads on first use (engine/oiio_plugin.h says why).
#include <OpenImageIO/Imath.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>
#include <cctype>

#include "engine/color.h"
#include "engine/oiio_plugin.h"

namespace penumbra::image_codecs {
namespace {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "pixels are handed to OpenImageIO as packed float triples");

/// OpenImageIO's plugin for a format; it encodes to memory, so no file name tells it.
const char* pluginName(FileFormat format) {
  switch (format) {
    case FileFormat::Exr: return "openexr";
    case FileFormat::Hdr: return "hdr";
    case FileFormat::Pfm: return "pnm";
    case FileFormat::Png: return "png";
    case FileFormat::Jpeg: return "jpeg";
  }
  return "";
}

void addMetadata(OIIO::ImageSpec& spec, const ImageMetadata& metadata) {
  // No DateTime: the same scene, settings and seed give the same bytes.
  spec.attribute("Software", "penumbra " PENUMBRA_VERSION);
  spec.attribute("penumbra:version", PENUMBRA_VERSION);
  spec.attribute("penumbra:spp", metadata.spp);
  spec.attribute("penumbra:render_seconds", OIIO::TypeDesc::DOUBLE, &metadata.renderSeconds);
  // OpenEXR has no 64-bit integer attribute; decimal text keeps every seed exact.
  spec.attribute("penumbra:seed", std::to_string(metadata.seed));
  if (!metadata.scene.empty()) spec.attribute("penumbra:scene", metadata.scene);
  if (!metadata.integrator.empty()) spec.attribute("penumbra:integrator", metadata.integrator);
  for (const auto& [key, value] : metadata.attributes)
    if (!value.empty()) spec.attribute(key, value);
  const std::array<float, 16>& cameraToWorld = metadata.cameraToWorld;
  if (std::any_of(cameraToWorld.begin(), cameraToWorld.end(), [](float v) { return v != 0.0f; })) {
    // OpenEXR's matrices are row vectors times the matrix: the transpose of our column-vector form.
    const Imath::M44f toWorld = Imath::M44f(cameraToWorld[0], cameraToWorld[4], cameraToWorld[8], cameraToWorld[12],
                                            cameraToWorld[1], cameraToWorld[5], cameraToWorld[9], cameraToWorld[13],
                                            cameraToWorld[2], cameraToWorld[6], cameraToWorld[10], cameraToWorld[14],
                                            cameraToWorld[3], cameraToWorld[7], cameraToWorld[11], cameraToWorld[15]);
    spec.attribute("penumbra:camera_to_world", OIIO::TypeMatrix44, &toWorld);
    const Imath::M44f toCamera = toWorld.inverse();
    spec.attribute("worldToCamera", OIIO::TypeMatrix44, &toCamera);
  }
}

/// Interleaved RGB and the layers' channels, in the order of their names.
std::vector<float> interleave(const Image& image, std::vector<std::string>& names) {
  names = {"R", "G", "B"};
  for (const ImageLayer& layer : image.layers) names.insert(names.end(), layer.channels.begin(), layer.channels.end());
  const std::size_t channels = names.size();
  std::vector<float> out(image.pixels.size() * channels);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    float* p = &out[i * channels];
    for (int c = 0; c < 3; ++c) p[c] = image.pixels[i][c];
    std::size_t at = 3;
    for (const ImageLayer& layer : image.layers)
      for (std::size_t c = 0; c < layer.channels.size(); ++c) p[at++] = layer.values[i * layer.channels.size() + c];
  }
  return out;
}

/// The whole file, encoded in memory. OpenImageIO's plugins do not all
/// report failed writes (2.4's PNG writer ignores them), so the bytes are
/// written by writeBytesAtomically, which checks every one.
Result<Bytes> encode(FileFormat format, OIIO::ImageSpec spec, OIIO::TypeDesc pixelType, const void* pixels) {
  Bytes bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  OIIO::Filesystem::IOProxy* proxy = &memory;
  spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(pluginName(format));
  if (!out) return Error{fmt::format("OpenImageIO has no {} writer ({})", pluginName(format), OIIO::geterror())};
  // The name only labels messages; the bytes go to `memory`.
  if (!out->open(std::string("image.") + pluginName(format), spec)) return Error{out->geterror()};
  if (!out->write_image(pixelType, pixels)) {
    const std::string reason = out->geterror();
    out->close();
    return Error{reason};
  }
  if (!out->close()) return Error{out->geterror()};
  return bytes;
}

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

Result<Bytes> encodeLinear(FileFormat format, const Image& image, const ImageMetadata& metadata,
                                   bool halfFloat) {
  const OIIO::TypeDesc type = halfFloat ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT;
  if (format != FileFormat::Exr || image.layers.empty()) {
    OIIO::ImageSpec spec(image.width, image.height, 3, type);
    addMetadata(spec, metadata);
    return encode(format, spec, OIIO::TypeDesc::FLOAT, image.pixels.data());
  }
  std::vector<std::string> names;
  const std::vector<float> pixels = interleave(image, names);
  OIIO::ImageSpec spec(image.width, image.height, int(names.size()), type);
  spec.channelnames = names;
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == "A") spec.alpha_channel = int(c);
    else if (names[c] == "Z") spec.z_channel = int(c);
  addMetadata(spec, metadata);
  return encode(format, spec, OIIO::TypeDesc::FLOAT, pixels.data());
}

Result<Bytes> encodeDisplay(FileFormat format, int width, int height, int channels, const unsigned char* srgb,
                                    const ImageMetadata& metadata) {
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  if (channels == 4) spec.alpha_channel = 3;
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (format == FileFormat::Jpeg) spec.attribute("Compression", "jpeg:95");
  addMetadata(spec, metadata);
  return encode(format, spec, OIIO::TypeDesc::UINT8, srgb);
}

Result<Image> decode(const std::filesystem::path& file,
                     Status (*checkFits)(std::int64_t, std::int64_t, int, int)) {
  // PFM stores the bottom row first; OpenImageIO flips it only when asked in
  // later versions, and by default in 2.4.
  OIIO::ImageSpec config;
  config.attribute("pnm:pfmflip", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(file.string(), &config);
  if (!in) return Error{OIIO::geterror()};
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels;
  if (spec.deep) return Error{"deep images are not supported"};
  if (channels < 1) return Error{"the file has no channels"};
  if (Status s = checkFits(spec.width, spec.height, channels, int(sizeof(float))); !s) return s.error();

  try {
    std::vector<float> data(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(channels));
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data())) return Error{in->geterror()};
    in->close();

    // 8-bit files are sRGB unless they say otherwise; float files are linear.
    const std::string colorSpace = lowercase(spec.get_string_attribute("oiio:ColorSpace"));
    const bool integerFormat =
        spec.format.basetype == OIIO::TypeDesc::UINT8 || spec.format.basetype == OIIO::TypeDesc::UINT16;
    const bool srgb = colorSpace == "srgb" || (colorSpace.empty() && integerFormat);

    Image image(spec.width, spec.height);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      const float* p = &data[i * std::size_t(channels)];
      Rgb c = channels >= 3 ? Rgb(p[0], p[1], p[2]) : Rgb(p[0]);
      image.pixels[i] = srgb ? srgbToLinear(c) : c;
    }
    return image;
  } catch (const std::exception& e) {
    return Error{e.what()};
  }
}

constexpr OiioPluginTable kTable{kOiioPluginAbi, &encodeLinear, &encodeDisplay, &decode};

}  // namespace
}  // namespace penumbra::image_codecs

extern "C" __attribute__((visibility("default"))) const penumbra::image_codecs::OiioPluginTable* penumbra_oiio_plugin() {
  return &penumbra::image_codecs::kTable;
}
