#pragma once
// The encoders and decoders behind engine/image_io.h, internal to the engine.
// PFM is ours (image_pfm.cpp) and always there; the other formats go through
// OpenImageIO in a plugin loaded on first use (engine/oiio_plugin.h), which a
// build may leave out (-DPENUMBRA_OPENIMAGEIO=OFF): OpenImageIO and its
// plugins are ~260 shared libraries, too many to carry to a machine that has
// none of them (the GPU machine), and a program that only writes PFM need
// not pay for loading them.
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/image.h"
#include "engine/image_io.h"
#include "engine/status.h"

namespace penumbra::image_codecs {

using Bytes = std::vector<unsigned char>;

enum class FileFormat { Exr, Hdr, Pfm, Png, Jpeg };

/// Whether the formats other than PFM can be encoded and decoded: the build
/// has OpenImageIO and its plugin loads. Loads the plugin on the first call.
bool haveOpenImageIO();
/// Why not, when haveOpenImageIO() is false: one sentence with the fix.
std::string openImageIOProblem();

/// The Portable Float Map of `image` (bottom row first, little-endian).
Bytes encodePfm(const Image& image);
/// A PFM file (colour "PF" or grey "Pf", either byte order) as linear RGB.
Result<Image> decodePfm(const std::filesystem::path& file);

/// PNG from 8-bit sRGB triples (channels 3) or sRGB + straight alpha
/// (channels 4), with libpng (image_png.cpp).
Result<Bytes> encodePng(int width, int height, int channels, const unsigned char* srgb, const ImageMetadata& metadata);

/// .exr or .hdr from linear radiance; an .exr also holds the image's layers.
Result<Bytes> encodeLinearWithOiio(FileFormat format, const Image& image, const ImageMetadata& metadata,
                                   bool halfFloat);
/// .png or .jpg from 8-bit sRGB triples (or with alpha, channels 4).
Result<Bytes> encodeDisplayWithOiio(FileFormat format, int width, int height, int channels,
                                    const unsigned char* srgb, const ImageMetadata& metadata);

/// The attributes a PNG stores as text, in order, as (key, value): Software,
/// penumbra:version, spp, render_seconds, seed, scene, integrator, then
/// metadata.attributes; empty values are left out. An .exr stores the same
/// keys, the first ones typed (engine/oiio/plugin.cpp). Inline because the
/// OpenImageIO plugin links no engine code.
inline std::vector<std::pair<std::string, std::string>> textAttributes(const ImageMetadata& metadata) {
  std::vector<std::pair<std::string, std::string>> out = {
      {"Software", std::string("penumbra ") + PENUMBRA_VERSION},
      {"penumbra:version", PENUMBRA_VERSION},
      {"penumbra:spp", std::to_string(metadata.spp)},
      {"penumbra:render_seconds", std::to_string(metadata.renderSeconds)},
      {"penumbra:seed", std::to_string(metadata.seed)},
      {"penumbra:scene", metadata.scene},
      {"penumbra:integrator", metadata.integrator}};
  out.insert(out.end(), metadata.attributes.begin(), metadata.attributes.end());
  std::erase_if(out, [](const auto& entry) { return entry.second.empty(); });
  return out;
}
/// Any file OpenImageIO reads, as linear RGB (8-bit sRGB decoded).
Result<Image> decodeWithOiio(const std::filesystem::path& file);

/// Checked before any allocation, so an absurd size is a message rather than
/// a std::bad_alloc or the OOM killer. Returns the reason alone.
Status checkBufferFits(std::int64_t width, std::int64_t height, int channels, int bytesPerChannel);

}  // namespace penumbra::image_codecs
