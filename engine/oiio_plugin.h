#pragma once
// The interface between the engine and its OpenImageIO plugin
// (engine/oiio/plugin.cpp, built as the module penumbra_oiio). The engine
// loads the plugin with dlopen the first time an image other than PFM is
// read, or one other than PFM and PNG is written: OpenImageIO brings ~260
// shared libraries whose loading costs every process that links it a
// measurable start-up time (bench/whitted.md), which a render that writes PFM
// or PNG, `penumbra info`, or a radiosity run without -o need not pay.
#include <cstdint>
#include <filesystem>

#include "engine/image_codecs.h"

namespace penumbra::image_codecs {

/// Bumped whenever the table or the types it passes change, so a stale
/// plugin is refused rather than called with the wrong layout.
constexpr int kOiioPluginAbi = 2;

struct OiioPluginTable {
  int abi;
  Result<Bytes> (*encodeLinear)(FileFormat format, const Image& image, const ImageMetadata& metadata,
                                bool halfFloat);
  Result<Bytes> (*encodeDisplay)(FileFormat format, int width, int height, int channels,
                                 const unsigned char* srgb, const ImageMetadata& metadata);
  Result<Image> (*decode)(const std::filesystem::path& file,
                          Status (*checkFits)(std::int64_t width, std::int64_t height, int channels,
                                              int bytesPerChannel));
};

}  // namespace penumbra::image_codecs

/// The plugin's one entry point, looked up by name.
extern "C" const penumbra::image_codecs::OiioPluginTable* penumbra_oiio_plugin();
