// PNG written with libpng directly: a render that writes PNG then need not
// load the OpenImageIO plugin and its ~260 libraries (their start-up cost is
// in bench/whitted.md) for the one format users ask for most. Reading PNG
// (textures) stays with OpenImageIO.
#include <png.h>

#include <csetjmp>
#include <string>
#include <vector>

#include "engine/image_codecs.h"

namespace penumbra::image_codecs {
namespace {

void appendToBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<Bytes*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void noFlush(png_structp) {}

/// libpng reports errors by longjmp; this keeps the message for the caller.
void keepError(png_structp png, png_const_charp message) {
  auto* error = static_cast<std::string*>(png_get_error_ptr(png));
  *error = message;
  std::longjmp(png_jmpbuf(png), 1);
}

void ignoreWarning(png_structp, png_const_charp) {}

/// Everything that may be jumped over holds no destructor: the strings and
/// the output live in the caller.
bool encodeInto(Bytes& out, std::string& error, int width, int height, int channels, const unsigned char* srgb,
                png_text* texts, int textCount) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, keepError, ignoreWarning);
  if (!png) {
    error = "libpng could not start";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    if (error.empty()) error = "libpng could not start";
    return false;
  }
  png_set_write_fn(png, &out, appendToBytes, noFlush);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8,
               channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_set_text(png, info, texts, textCount);
  png_write_info(png, info);
  const std::size_t rowBytes = std::size_t(width) * std::size_t(channels);
  for (int y = 0; y < height; ++y) png_write_row(png, srgb + std::size_t(y) * rowBytes);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

Result<Bytes> encodePng(int width, int height, int channels, const unsigned char* srgb,
                        const ImageMetadata& metadata) {
  // No date: the same render gives the same bytes.
  std::vector<std::pair<std::string, std::string>> attributes = textAttributes(metadata);
  std::vector<png_text> texts(attributes.size());
  for (std::size_t i = 0; i < attributes.size(); ++i) {
    texts[i].compression = PNG_TEXT_COMPRESSION_NONE;
    texts[i].key = attributes[i].first.data();
    texts[i].text = attributes[i].second.data();
    texts[i].text_length = attributes[i].second.size();
  }
  const int count = int(texts.size());
  Bytes out;
  std::string error;
  if (!encodeInto(out, error, width, height, channels, srgb, texts.data(), count)) return Error{"libpng: " + error};
  return out;
}

}  // namespace penumbra::image_codecs
