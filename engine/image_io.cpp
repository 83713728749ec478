#include "engine/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "engine/atomic_file.h"
#include "engine/color.h"
#include "engine/tonemap.h"

namespace penumbra {

namespace fs = std::filesystem;

namespace {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "pixels are handed to OpenImageIO as packed float triples");

enum class FileFormat { Exr, Hdr, Pfm, Png, Jpeg };

struct FormatEntry {
  std::string_view extension;
  FileFormat format;
  const char* oiioName;  // OpenImageIO's plugin; it encodes to memory, so no file name tells it the format
  int maxDimension;      // pixels a side that the library takes without failing (or exiting)
};

// libjpeg calls exit() past 65500 pixels a side, so that limit is checked
// here. OpenImageIO 2.4 reads PFM but writes only 8-bit PPM under that
// name; PFM is encoded here instead (encodePfm).
constexpr int kNoDimensionLimit = std::numeric_limits<int>::max();
constexpr FormatEntry kFormats[] = {
    {".exr", FileFormat::Exr, "openexr", kNoDimensionLimit}, {".hdr", FileFormat::Hdr, "hdr", kNoDimensionLimit},
    {".pfm", FileFormat::Pfm, "pnm", kNoDimensionLimit},     {".png", FileFormat::Png, "png", kNoDimensionLimit},
    {".jpg", FileFormat::Jpeg, "jpeg", 65500},               {".jpeg", FileFormat::Jpeg, "jpeg", 65500},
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

/// MemAvailable counts reclaimable caches, which is what an allocation can
/// get; the sysconf figure (free pages only) is the fallback. Unknown means
/// no limit beyond kMaxPixels.
std::uint64_t availableMemoryBytes() {
  std::ifstream meminfo("/proc/meminfo");
  for (std::string line; std::getline(meminfo, line);) {
    constexpr std::string_view kKey = "MemAvailable:";
    if (line.compare(0, kKey.size(), kKey) == 0) return std::stoull(line.substr(kKey.size())) * 1024;  // in kB
  }
  const long pages = ::sysconf(_SC_AVPHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0) return std::uint64_t(pages) * std::uint64_t(pageSize);
  return std::numeric_limits<std::uint64_t>::max();
}

/// Checked before any allocation, so an absurd size is a message rather than
/// a std::bad_alloc or the OOM killer. Returns the reason alone.
Status checkBufferFits(std::int64_t width, std::int64_t height, int channels, int bytesPerChannel) {
  if (width <= 0 || height <= 0) return Error{fmt::format("the image is empty ({} x {} pixels)", width, height)};
  const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
  if (pixels > kMaxPixels) {
    return Error{fmt::format("{} x {} pixels is too large (at most {} pixels)", width, height, kMaxPixels)};
  }
  const std::uint64_t bytes = pixels * std::uint64_t(channels) * std::uint64_t(bytesPerChannel);
  const std::uint64_t available = availableMemoryBytes();
  if (bytes > available) {
    return Error{fmt::format("{} x {} pixels need {:.1f} MiB, but only {:.1f} MiB of memory are available", width,
                             height, double(bytes) / (1 << 20), double(available) / (1 << 20))};
  }
  return {};
}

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
}

using Bytes = std::vector<unsigned char>;

/// The whole file, encoded in memory. OpenImageIO's plugins do not all
/// report failed writes (2.4's PNG writer ignores them), so the bytes are
/// written by writeBytesAtomically, which checks every one.
Result<Bytes> encodeWithOiio(const FormatEntry& format, OIIO::ImageSpec spec, OIIO::TypeDesc pixelType,
                             const void* pixels) {
  Bytes bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  OIIO::Filesystem::IOProxy* proxy = &memory;
  spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(format.oiioName);
  if (!out) return Error{fmt::format("OpenImageIO has no {} writer ({})", format.oiioName, OIIO::geterror())};
  // The name only labels messages; the bytes go to `memory`.
  const std::string label = std::string("image") + std::string(format.extension);
  if (!out->open(label, spec)) return Error{out->geterror()};
  if (!out->write_image(pixelType, pixels)) {
    const std::string reason = out->geterror();
    out->close();
    return Error{reason};
  }
  if (!out->close()) return Error{out->geterror()};
  return bytes;
}

/// The Portable Float Map: a text header, then little-endian floats with the
/// bottom row first (the format's convention). A negative scale marks the
/// byte order as little-endian.
Bytes encodePfm(const Image& image) {
  static_assert(std::endian::native == std::endian::little, "PFM is written in the machine's byte order");
  const std::string header = fmt::format("PF\n{} {}\n-1.0\n", image.width, image.height);
  const std::size_t rowBytes = std::size_t(image.width) * sizeof(Rgb);
  Bytes bytes(header.begin(), header.end());
  bytes.resize(header.size() + rowBytes * std::size_t(image.height));
  unsigned char* out = bytes.data() + header.size();
  for (int y = image.height - 1; y >= 0; --y, out += rowBytes) {
    std::memcpy(out, &image.pixels[std::size_t(y) * std::size_t(image.width)], rowBytes);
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
    return encodePfm(image);
  }
  const bool half = format.format == FileFormat::Exr && !display.exrFullFloat;
  OIIO::ImageSpec spec(image.width, image.height, 3, half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  addMetadata(spec, metadata);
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
  if (!zeroNonFinite) return encodeWithOiio(format, spec, OIIO::TypeDesc::FLOAT, image.pixels.data());
  std::vector<Rgb> finite(image.pixels);
  for (Rgb& c : finite) c = isFinite(c) ? c : Rgb(0.0f);
  return encodeWithOiio(format, spec, OIIO::TypeDesc::FLOAT, finite.data());
}

Result<Bytes> encodeDisplay(const fs::path& file, const FormatEntry& format, const Image& image,
                            const ImageMetadata& metadata, const DisplayOptions& display, std::size_t nonFinite) {
  const std::optional<ToneMap> curve = parseToneMap(display.toneMap);
  if (!curve) return Error{fmt::format("unknown tone map '{}'; use one of {}", display.toneMap, kToneMapNames)};
  if (!std::isfinite(display.exposure)) {
    return Error{fmt::format("exposure {} is not a finite number of stops", display.exposure)};
  }
  if (nonFinite > 0) spdlog::warn("{}: {} pixels are NaN or infinite; written as 0", file.string(), nonFinite);

  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  if (format.format == FileFormat::Jpeg) spec.attribute("Compression", "jpeg:95");
  addMetadata(spec, metadata);
  const Bytes pixels = encodeForDisplay(image, display.exposure, *curve);
  return encodeWithOiio(format, spec, OIIO::TypeDesc::UINT8, pixels.data());
}

}  // namespace

std::string supportedImageExtensions() {
  std::string list;
  for (const FormatEntry& entry : kFormats) {
    if (!list.empty()) list += ", ";
    list += entry.extension;
  }
  return list;
}

Status writeImage(const fs::path& file, const Image& image, const ImageMetadata& metadata,
                  const DisplayOptions& display) {
  const FormatEntry* format = formatOf(file);
  if (!format) {
    const std::string extension = file.extension().string();
    return Error{fmt::format("cannot write '{}': {}; use one of {}", file.string(),
                             extension.empty() ? std::string("the name has no extension to tell the format")
                                               : fmt::format("unknown image format '{}'", extension),
                             supportedImageExtensions())};
  }
  // The conversion buffer and the encoded file, held at once.
  const int bytesPerChannel = isDisplayReferred(format->format) ? 2 : 8;
  if (Status s = checkBufferFits(image.width, image.height, 3, bytesPerChannel); !s) {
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

Result<Image> readImage(const fs::path& file) {
  const auto cannotRead = [&](const std::string& reason) {
    return Error{fmt::format("cannot read '{}': {}", file.string(), reason)};
  };
  std::error_code ec;
  if (!fs::exists(file, ec)) return cannotRead("no such file");
  if (fs::is_directory(file, ec)) return cannotRead("it is a folder");

  // PFM stores the bottom row first; OpenImageIO flips it only when asked in
  // later versions, and by default in 2.4.
  OIIO::ImageSpec config;
  config.attribute("pnm:pfmflip", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(file.string(), &config);
  if (!in) return cannotRead(OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels;
  if (spec.deep) return cannotRead("deep images are not supported");
  if (channels < 1) return cannotRead("the file has no channels");
  if (Status s = checkBufferFits(spec.width, spec.height, channels, int(sizeof(float))); !s) {
    return cannotRead(s.message());
  }

  try {
    std::vector<float> data(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(channels));
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data())) return cannotRead(in->geterror());
    in->close();

    // 8-bit files are sRGB unless they say otherwise; float files are linear.
    const std::string colorSpace = lowercase(spec.get_string_attribute("oiio:ColorSpace"));
    const bool integerFormat = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                               spec.format.basetype == OIIO::TypeDesc::UINT16;
    const bool srgb = colorSpace == "srgb" || (colorSpace.empty() && integerFormat);

    Image image(spec.width, spec.height);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      const float* p = &data[i * std::size_t(channels)];
      Rgb c = channels >= 3 ? Rgb(p[0], p[1], p[2]) : Rgb(p[0]);
      image.pixels[i] = srgb ? srgbToLinear(c) : c;
    }
    return image;
  } catch (const std::exception& e) {
    return cannotRead(e.what());
  }
}

}  // namespace penumbra
