#include "engine/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <limits>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "engine/atomic_file.h"
#include "engine/color.h"
#include "engine/image_codecs.h"
#include "engine/input_file.h"
#include "engine/setting_names.h"
#include "engine/system_memory.h"
#include "engine/tonemap.h"

namespace penumbra {

namespace fs = std::filesystem;
using image_codecs::Bytes;
using image_codecs::FileFormat;

namespace {

struct FormatEntry {
  std::string_view extension;
  FileFormat format;
  int maxDimension;  // pixels a side that the library takes without failing (or exiting)
};

// libjpeg calls exit() past 65500 pixels a side, so that limit is checked here.
constexpr int kNoDimensionLimit = std::numeric_limits<int>::max();
constexpr FormatEntry kFormats[] = {
    {".exr", FileFormat::Exr, kNoDimensionLimit}, {".hdr", FileFormat::Hdr, kNoDimensionLimit},
    {".pfm", FileFormat::Pfm, kNoDimensionLimit}, {".png", FileFormat::Png, kNoDimensionLimit},
    {".jpg", FileFormat::Jpeg, 65500},            {".jpeg", FileFormat::Jpeg, 65500},
};

/// ~2.1 gigapixels (46341 x 46341): past any render, and past what libpng
/// and OpenEXR index with 32-bit integers in places.
constexpr std::uint64_t kMaxPixels = std::uint64_t(1) << 31;

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

const FormatEntry* formatOf(const fs::path& file) {
  const std::string extension = lowercase(file.extension().string());
  for (const FormatEntry& entry : kFormats) {
    if (entry.extension == extension) return &entry;
  }
  return nullptr;
}

bool isDisplayReferred(FileFormat f) { return f == FileFormat::Png || f == FileFormat::Jpeg; }

std::size_t countNonFinite(const Image& image) {
  const auto nonFinite = [](const Rgb& c) { return !isFinite(c); };
  return std::size_t(std::count_if(image.pixels.begin(), image.pixels.end(), nonFinite));
}

/// The 8-bit sRGB values of a display file, after exposure and tone mapping.
std::vector<unsigned char> encodeForDisplay(const Image& image, float exposure, ToneMap curve) {
  std::vector<unsigned char> bytes(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const Rgb linear = isFinite(image.pixels[i]) ? image.pixels[i] : Rgb(0.0f);
    const Rgb encoded = linearToSrgb(toneMap(curve, applyExposure(linear, exposure)));
    for (int c = 0; c < 3; ++c) {
      bytes[3 * i + std::size_t(c)] = static_cast<unsigned char>(saturate(encoded[c]) * 255.0f + 0.5f);
    }
  }
  return bytes;
}

/// The largest finite half is 65504; brighter values become infinite.
std::size_t countHalfOverflows(const Image& image) {
  std::size_t n = 0;
  for (const Rgb& c : image.pixels) {
    if (std::isfinite(maxComponent(c)) && maxComponent(glm::abs(c)) > 65504.0f) ++n;
  }
  return n;
}

Result<Bytes> encodeLinear(const fs::path& file, const FormatEntry& format, const Image& image,
                           const ImageMetadata& metadata, const DisplayOptions& display, std::size_t nonFinite) {
  if (format.format == FileFormat::Pfm) {
    if (nonFinite > 0) spdlog::warn("{}: {} pixels are NaN or infinite; kept as they are", file.string(), nonFinite);
    return image_codecs::encodePfm(image);
  }
  const bool half = format.format == FileFormat::Exr && !display.exrFullFloat;
  if (half) {
    if (const std::size_t n = countHalfOverflows(image); n > 0) {
      spdlog::warn("{}: {} pixels brighter than 65504, the largest half float, became infinite; "
                   "write 32-bit floats for such images", file.string(), n);
    }
  }
  // RGBE holds neither NaN nor infinity, so .hdr gets zeros; .exr keeps them,
  // as the evidence of what went wrong.
  const bool zeroNonFinite = format.format == FileFormat::Hdr && nonFinite > 0;
  if (nonFinite > 0) {
    spdlog::warn("{}: {} pixels are NaN or infinite; {}", file.string(), nonFinite,
                 zeroNonFinite ? "written as 0" : "kept as they are");
  }
  if (!zeroNonFinite) return image_codecs::encodeLinearWithOiio(format.format, image, metadata, half);
  Image finite = image;
  for (Rgb& c : finite.pixels) c = isFinite(c) ? c : Rgb(0.0f);
  return image_codecs::encodeLinearWithOiio(format.format, finite, metadata, half);
}

const ImageLayer* alphaLayer(const Image& image) {
  const ImageLayer* alpha = image.layer("alpha");
  return alpha && alpha->channels.size() == 1 ? alpha : nullptr;
}

Result<Bytes> encodeDisplay(const fs::path& file, const FormatEntry& format, const Image& image,
                            const ImageMetadata& metadata, const DisplayOptions& display, std::size_t nonFinite) {
  // Only a number cast to ToneMap has no name: a program that filled DisplayOptions itself.
  if (settingName(display.toneMap).empty())
    return Error{fmt::format("unknown tone map '{}'; use one of {}", int(display.toneMap), settingNameList<ToneMap>())};
  if (!std::isfinite(display.exposure)) {
    return Error{fmt::format("exposure {} is not a finite number of stops", display.exposure)};
  }
  if (nonFinite > 0) spdlog::warn("{}: {} pixels are NaN or infinite; written as 0", file.string(), nonFinite);
  std::vector<unsigned char> pixels = encodeForDisplay(image, display.exposure, display.toneMap);
  int channels = 3;
  if (const ImageLayer* alpha = alphaLayer(image); alpha && format.format == FileFormat::Png) {
    // Straight (not premultiplied) alpha, as PNG defines it.
    channels = 4;
    std::vector<unsigned char> rgba(image.pixels.size() * 4);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      for (int c = 0; c < 3; ++c) rgba[4 * i + std::size_t(c)] = pixels[3 * i + std::size_t(c)];
      rgba[4 * i + 3] = static_cast<unsigned char>(saturate(alpha->values[i]) * 255.0f + 0.5f);
    }
    pixels = std::move(rgba);
  }
  if (format.format == FileFormat::Png)
    return image_codecs::encodePng(image.width, image.height, channels, pixels.data(), metadata);
  return image_codecs::encodeDisplayWithOiio(format.format, image.width, image.height, channels, pixels.data(),
                                             metadata);
}

/// Whether the file of `format` holds `layer` itself rather than a file beside it.
bool holdsLayer(FileFormat format, const ImageLayer& layer) {
  if (format == FileFormat::Exr) return true;
  return format == FileFormat::Png && layer.name == "alpha" && layer.channels.size() == 1;
}

/// A layer as an image of its own: one channel repeated as grey, three as RGB.
Image layerAsImage(int width, int height, const ImageLayer& layer) {
  Image out(width, height);
  const std::size_t channels = layer.channels.size();
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    const float* v = &layer.values[i * channels];
    out.pixels[i] = channels >= 3 ? Rgb(v[0], v[1], v[2]) : Rgb(v[0]);
  }
  return out;
}

Status checkFormat(const fs::path& file, const FormatEntry* format) {
  if (!format) {
    const std::string extension = file.extension().string();
    return Error{fmt::format("cannot write '{}': {}; use one of {}", file.string(),
                             extension.empty() ? std::string("the name has no extension to tell the format")
                                               : fmt::format("unknown image format '{}'", extension),
                             supportedImageExtensions())};
  }
  const bool ownCodec = format->format == FileFormat::Pfm || format->format == FileFormat::Png;
  if (!ownCodec && !image_codecs::haveOpenImageIO()) {
    return Error{fmt::format("cannot write '{}': {}; write .pfm instead", file.string(),
                             image_codecs::openImageIOProblem())};
  }
  return {};
}

Status writeOneFile(const fs::path& file, const FormatEntry& format, const Image& image,
                    const ImageMetadata& metadata, const DisplayOptions& display);

}  // namespace

Status image_codecs::checkBufferFits(std::int64_t width, std::int64_t height, int channels, int bytesPerChannel) {
  if (width <= 0 || height <= 0) return Error{fmt::format("the image is empty ({} x {} pixels)", width, height)};
  const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
  if (pixels > kMaxPixels) {
    return Error{fmt::format("{} x {} pixels is too large (at most {} pixels)", width, height, kMaxPixels)};
  }
  const std::uint64_t bytes = pixels * std::uint64_t(channels) * std::uint64_t(bytesPerChannel);
  // Unknown available memory means no limit beyond kMaxPixels.
  const std::uint64_t available = availableMemoryBytes().value_or(std::numeric_limits<std::uint64_t>::max());
  if (bytes > available) {
    return Error{fmt::format("{} x {} pixels need {:.1f} MiB, but only {:.1f} MiB of memory are available", width,
                             height, double(bytes) / (1 << 20), double(available) / (1 << 20))};
  }
  return {};
}

std::string supportedImageExtensions() {
  std::string list;
  for (const FormatEntry& entry : kFormats) {
    const bool ownCodec = entry.format == FileFormat::Pfm || entry.format == FileFormat::Png;
    if (!ownCodec && !image_codecs::haveOpenImageIO()) continue;
    if (!list.empty()) list += ", ";
    list += entry.extension;
  }
  return list;
}

Status checkImageFileName(const fs::path& file) { return checkFormat(file, formatOf(file)); }

fs::path layerFile(const fs::path& file, const ImageLayer& layer) {
  const FormatEntry* format = formatOf(file);
  const bool data = layer.name != "albedo";
  const bool eightBit = format && isDisplayReferred(format->format);
  fs::path out = file;
  out.replace_extension(fmt::format(".{}{}", layer.name, eightBit && data ? ".pfm" : file.extension().string()));
  return out;
}

Status writeImage(const fs::path& file, const Image& image, const ImageMetadata& metadata,
                  const DisplayOptions& display) {
  const FormatEntry* format = formatOf(file);
  if (Status s = checkFormat(file, format); !s) return s;
  if (Status s = writeOneFile(file, *format, image, metadata, display); !s) return s;
  for (const ImageLayer& layer : image.layers) {
    if (holdsLayer(format->format, layer)) continue;
    const fs::path beside = layerFile(file, layer);
    const FormatEntry* besideFormat = formatOf(beside);
    if (Status s = checkFormat(beside, besideFormat); !s) return s;
    // A layer's values are shown as they are: no exposure, no tone curve.
    if (Status s = writeOneFile(beside, *besideFormat, layerAsImage(image.width, image.height, layer), metadata, {});
        !s)
      return s;
  }
  return {};
}

namespace {

Status writeOneFile(const fs::path& file, const FormatEntry& formatEntry, const Image& image,
                    const ImageMetadata& metadata, const DisplayOptions& display) {
  const FormatEntry* format = &formatEntry;
  // The conversion buffer and the encoded file, held at once.
  const int bytesPerChannel = isDisplayReferred(format->format) ? 2 : 8;
  int channels = 3;
  for (const ImageLayer& layer : image.layers)
    if (holdsLayer(format->format, layer)) channels += int(layer.channels.size());
  if (Status s = image_codecs::checkBufferFits(image.width, image.height, channels, bytesPerChannel); !s) {
    return Error{fmt::format("cannot write '{}': {}", file.string(), s.message())};
  }
  if (image.width > format->maxDimension || image.height > format->maxDimension) {
    return Error{fmt::format("cannot write '{}': {} x {} pixels is too large for {} (at most {} a side); "
                             "use .png or .exr",
                             file.string(), image.width, image.height, format->extension, format->maxDimension)};
  }
  if (image.pixels.size() != std::size_t(image.width) * std::size_t(image.height)) {
    return Error{fmt::format("cannot write '{}': the image claims {} x {} pixels but holds {}", file.string(),
                             image.width, image.height, image.pixels.size())};
  }
  for (const ImageLayer& layer : image.layers)
    if (layer.values.size() != image.pixels.size() * layer.channels.size())
      return Error{fmt::format("cannot write '{}': its {} layer holds {} values for {} pixels of {} channels",
                               file.string(), layer.name, layer.values.size(), image.pixels.size(),
                               layer.channels.size())};
  const std::size_t nonFinite = countNonFinite(image);
  try {
    Result<Bytes> encoded = isDisplayReferred(format->format)
                                ? encodeDisplay(file, *format, image, metadata, display, nonFinite)
                                : encodeLinear(file, *format, image, metadata, display, nonFinite);
    if (!encoded) return Error{fmt::format("cannot write '{}': {}", file.string(), encoded.error().message)};
    return writeBytesAtomically(file, encoded.value());
  } catch (const std::bad_alloc&) {
    return Error{fmt::format("cannot write '{}': out of memory", file.string())};
  } catch (const std::exception& e) {
    return Error{fmt::format("cannot write '{}': {}", file.string(), e.what())};
  }
}


}  // namespace

Result<Image> readImage(const fs::path& file) {
  const auto cannotRead = [&](const std::string& reason) {
    return Error{fmt::format("cannot read '{}': {}", file.string(), reason)};
  };
  if (Status s = checkInputFile(file, "image file", kMaxImageFileBytes); !s) return s.error();

  // PFM is ours, so reading one never loads the OpenImageIO plugin.
  const FormatEntry* format = formatOf(file);
  Result<Image> read = format && format->format == FileFormat::Pfm ? image_codecs::decodePfm(file)
                       : image_codecs::haveOpenImageIO()
                           ? image_codecs::decodeWithOiio(file)
                           : Result<Image>(Error{image_codecs::openImageIOProblem() +
                                                 "; only .pfm can be read without it"});
  if (!read) return cannotRead(read.error().message);
  return read;
}

}  // namespace penumbra
