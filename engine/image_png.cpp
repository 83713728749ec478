// PNG written with libpng directly: a render that writes PNG then need not
// load the OpenImageIO plugin and its ~260 libraries (0.35 s) for the one
// format users ask for most. Reading PNG (textures) stays with OpenImageIO.
#include <png.h>

#include <csetjmp>
#include <string>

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
bool encodeInto(Bytes& out, std::string& error, int width, int height, const unsigned char* srgb,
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
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_set_text(png, info, texts, textCount);
  png_write_info(png, info);
  const std::size_t rowBytes = std::size_t(width) * 3;
  for (int y = 0; y < height; ++y) png_write_row(png, srgb + std::size_t(y) * rowBytes);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

Result<Bytes> encodePng(int width, int height, const unsigned char* srgb, const ImageMetadata& metadata) {
  // The same keys the EXR writer stores (no date: the same render gives the same bytes).
  std::string values[] = {std::string("penumbra ") + PENUMBRA_VERSION,
                          PENUMBRA_VERSION,
                          std::to_string(metadata.spp),
                          std::to_string(metadata.renderSeconds),
                          std::to_string(metadata.seed),
                          metadata.scene,
                          metadata.integrator};
  const char* keys[] = {"Software",           "penumbra:version", "penumbra:spp",       "penumbra:render_seconds",
                        "penumbra:seed",      "penumbra:scene",   "penumbra:integrator"};
  png_text texts[7] = {};
  int count = 0;
  for (int i = 0; i < 7; ++i) {
    if (values[i].empty()) continue;
    texts[count].compression = PNG_TEXT_COMPRESSION_NONE;
    texts[count].key = const_cast<char*>(keys[i]);
    texts[count].text = values[i].data();
    texts[count].text_length = values[i].size();
    ++count;
  }
  Bytes out;
  std::string error;
  if (!encodeInto(out, error, width, height, srgb, texts, count)) return Error{"libpng: " + error};
  return out;
}

}  // namespace penumbra::image_codecs
