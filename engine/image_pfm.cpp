// The Portable Float Map, written (and, without OpenImageIO, read) here:
// OpenImageIO 2.4 reads PFM but writes 8-bit PPM under that name.
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "engine/image_codecs.h"

namespace penumbra::image_codecs {

/// A text header, then floats with the bottom row first (the format's
/// convention). A negative scale marks the byte order as little-endian.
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

Result<Image> decodePfm(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{"the file cannot be opened"};
  std::string magic;
  long long width = 0, height = 0;
  double scale = 0;
  in >> magic >> width >> height >> scale;
  if (!in || (magic != "PF" && magic != "Pf")) return Error{"not a PFM file (the header is not 'PF' or 'Pf')"};
  if (scale == 0) return Error{"the PFM scale is 0 (it must be -1 for little-endian or 1 for big-endian data)"};
  in.get();  // the single whitespace byte that ends the header
  const int channels = magic == "PF" ? 3 : 1;
  if (Status s = checkBufferFits(width, height, channels, int(sizeof(float))); !s) return s.error();
  // The header's size is believed only as far as the file bears it out: a
  // few bytes must not make us allocate (and zero) gigabytes first.
  const std::uint64_t dataBytes = std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(channels) * sizeof(float);
  const std::streamoff headerBytes = in.tellg();
  std::error_code ec;
  const std::uintmax_t fileBytes = std::filesystem::file_size(file, ec);
  const auto endsEarly = [&] {
    return Error{fmt::format("the file ends early: {} x {} pixels need {} bytes of data", width, height, dataBytes)};
  };
  if (ec || headerBytes < 0 || fileBytes < std::uintmax_t(headerBytes) + dataBytes) return endsEarly();

  std::vector<float> data(std::size_t(width) * std::size_t(height) * std::size_t(channels));
  in.read(reinterpret_cast<char*>(data.data()), std::streamsize(dataBytes));
  if (in.gcount() != std::streamsize(dataBytes)) return endsEarly();
  const bool fileLittleEndian = scale < 0;
  if (fileLittleEndian != (std::endian::native == std::endian::little)) {
    for (float& f : data) f = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<std::uint32_t>(f)));
  }
  Image image(static_cast<int>(width), static_cast<int>(height));
  for (long long y = 0; y < height; ++y) {
    const float* row = &data[std::size_t(height - 1 - y) * std::size_t(width) * std::size_t(channels)];
    for (long long x = 0; x < width; ++x) {
      const float* p = row + std::size_t(x) * std::size_t(channels);
      image.pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)] =
          channels == 3 ? Rgb(p[0], p[1], p[2]) : Rgb(p[0]);
    }
  }
  return image;
}

}  // namespace penumbra::image_codecs
