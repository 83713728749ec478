#pragma once
// What the CLI wrote, read back through OpenImageIO as an independent reader:
// channel names, layers and metadata that engine/image_io.h does not return.
#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <string>
#include <vector>

namespace penumbra::test {

struct ImageFile {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  std::vector<float> values;  // interleaved, row 0 at the top
  OIIO::ImageSpec spec;

  /// The channel's index, or -1.
  int channel(const std::string& name) const {
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i] == name) return int(i);
    return -1;
  }
  float at(int x, int y, int c) const {
    return values[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * channels.size() + std::size_t(c)];
  }
};

/// The whole file as floats; width 0 when it could not be read.
inline ImageFile readImageFile(const std::filesystem::path& file) {
  ImageFile out;
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(file.string());
  if (!in) return out;
  out.spec = in->spec();
  out.width = out.spec.width;
  out.height = out.spec.height;
  out.channels = out.spec.channelnames;
  out.values.resize(std::size_t(out.width) * std::size_t(out.height) * out.channels.size());
  if (!in->read_image(0, 0, 0, int(out.channels.size()), OIIO::TypeDesc::FLOAT, out.values.data())) out.width = 0;
  return out;
}

/// A string attribute of an image file ("" when absent).
inline std::string attribute(const std::filesystem::path& file, const std::string& name) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(file.string());
  return in ? std::string(in->spec().get_string_attribute(name)) : std::string();
}

}  // namespace penumbra::test
