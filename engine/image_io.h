#pragma once
// Reading and writing images. PFM is encoded here and PNG written with
// libpng; the other formats, and reading PNG, go through OpenImageIO, which a
// build may leave out (-DPENUMBRA_OPENIMAGEIO=OFF, engine/image_codecs.h says
// why): such a build reads .pfm only, writes .pfm and .png, and refuses the
// rest with a message. The format follows the file's extension:
//   .exr          linear, half floats (or 32-bit floats), with the run's metadata
//   .hdr, .pfm    linear, 32-bit floats (.hdr stores them as shared-exponent RGBE)
//   .png, .jpg    8-bit sRGB, after exposure and tone mapping
// Writes are atomic (engine/atomic_file.h): the file appears whole or not at all.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/image.h"
#include "engine/settings.h"
#include "engine/status.h"

namespace penumbra {

/// What produced an image; stored as penumbra:* attributes in .exr files and
/// as text chunks of the same names in .png files.
struct ImageMetadata {
  int spp = 0;
  double renderSeconds = 0;
  std::uint64_t seed = 0;
  std::string scene;       // the scene file, as given on the command line
  std::string integrator;  // raycast | whitted | path | radiosity | hybrid
  /// Every other setting that shaped the image, as "penumbra:<key>" = text
  /// (max_depth, light_samples, filter, command_line, scene_hash, partial, ...).
  std::vector<std::pair<std::string, std::string>> attributes;
  /// Camera-to-world, row-major, for the .exr's worldToCamera (its inverse)
  /// and penumbra:camera_to_world; all zero when unknown.
  std::array<float, 16> cameraToWorld{};
};

/// How linear radiance becomes display values; used by .png and .jpg only.
struct DisplayOptions {
  float exposure = 0;              // stops: +1 doubles the radiance before tone mapping
  ToneMap toneMap = ToneMap::Clamp;  // engine/tonemap.h
  bool exrFullFloat = false;       // .exr: 32-bit float channels instead of half (2x the size)
};

/// The extensions writeImage and readImage know, for messages: ".exr, .hdr, ...".
std::string supportedImageExtensions();

/// Writes `image` to `file`, in the format its extension names. Non-finite
/// pixels are counted and reported through the log; display formats (and
/// .hdr, whose RGBE can not hold them) write them as 0. The image's layers
/// go into the same .exr as more channels; a .png takes the alpha layer as
/// its alpha channel; every other layer is a file of its own beside it,
/// named by layerFile().
Status writeImage(const std::filesystem::path& file, const Image& image, const ImageMetadata& metadata = {},
                  const DisplayOptions& display = {});

/// Where writeImage puts a layer that `file`'s format cannot hold:
/// out.png -> out.albedo.png; layers that are data, not colour (normal,
/// depth, variance, alpha), go to .pfm beside an 8-bit .png or .jpg.
std::filesystem::path layerFile(const std::filesystem::path& file, const ImageLayer& layer);

/// Whether `file`'s extension names a format writeImage writes in this build;
/// otherwise the message writeImage would give. Costs no image: for checking
/// output names before the work that makes the image.
Status checkImageFileName(const std::filesystem::path& file);

/// Reads the formats above (and whatever else OpenImageIO reads) as linear
/// RGB: 8-bit sRGB files are decoded, a grey channel is repeated, alpha and
/// further channels are dropped.
Result<Image> readImage(const std::filesystem::path& file);

}  // namespace penumbra
