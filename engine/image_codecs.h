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

/// PNG from 8-bit sRGB triples, with libpng (image_png.cpp).
Result<Bytes> encodePng(int width, int height, const unsigned char* srgb, const ImageMetadata& metadata);

/// .exr or .hdr from linear radiance; `pixels` holds width * height Rgb.
Result<Bytes> encodeLinearWithOiio(FileFormat format, const Image& image, const ImageMetadata& metadata,
                                   bool halfFloat);
/// .png or .jpg from 8-bit sRGB triples.
Result<Bytes> encodeDisplayWithOiio(FileFormat format, int width, int height, const unsigned char* srgb,
                                    const ImageMetadata& metadata);
/// Any file OpenImageIO reads, as linear RGB (8-bit sRGB decoded).
Result<Image> decodeWithOiio(const std::filesystem::path& file);

/// Checked before any allocation, so an absurd size is a message rather than
/// a std::bad_alloc or the OOM killer. Returns the reason alone.
Status checkBufferFits(std::int64_t width, std::int64_t height, int channels, int bytesPerChannel);

}  // namespace penumbra::image_codecs
