// Our own PFM reader (used when the build has no OpenImageIO), checked on
// files written byte by byte here, not by our writer alone.
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/image_codecs.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;

fs::path tempFile(const std::string& name) {
  return fs::temp_directory_path() / ("penumbra-pfm-" + std::to_string(::getpid()) + "-" + name);
}

void writeRaw(const fs::path& file, const std::string& header, const std::vector<float>& values, bool bigEndian) {
  std::ofstream out(file, std::ios::binary);
  out << header;
  for (float v : values) {
    std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
    if (bigEndian) bits = __builtin_bswap32(bits);
    out.write(reinterpret_cast<const char*>(&bits), 4);
  }
}

TEST(Pfm, ReadsBottomRowFirstLittleEndian) {
  const fs::path file = tempFile("le.pfm");
  // 2 x 2: the file's first row is the image's bottom row (y = 1).
  writeRaw(file, "PF\n2 2\n-1.0\n", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}, false);
  const Result<Image> image = image_codecs::decodePfm(file);
  fs::remove(file);
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image.value().at(0, 1), Rgb(1, 2, 3));
  EXPECT_EQ(image.value().at(1, 1), Rgb(4, 5, 6));
  EXPECT_EQ(image.value().at(0, 0), Rgb(7, 8, 9));
  EXPECT_EQ(image.value().at(1, 0), Rgb(10, 11, 12));
}

TEST(Pfm, ReadsBigEndianGrey) {
  const fs::path file = tempFile("be.pfm");
  writeRaw(file, "Pf\n1 2\n1.0\n", {0.25f, 0.5f}, true);
  const Result<Image> image = image_codecs::decodePfm(file);
  fs::remove(file);
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image.value().at(0, 1), Rgb(0.25f));
  EXPECT_EQ(image.value().at(0, 0), Rgb(0.5f));
}

TEST(Pfm, RoundTripsTheWriter) {
  Image original(3, 2);
  for (std::size_t i = 0; i < original.pixels.size(); ++i) original.pixels[i] = Rgb(float(i), 0.5f * float(i), -1.0f);
  const image_codecs::Bytes bytes = image_codecs::encodePfm(original);
  const fs::path file = tempFile("rt.pfm");
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  const Result<Image> image = image_codecs::decodePfm(file);
  fs::remove(file);
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image.value().pixels, original.pixels);
}

TEST(Pfm, TruncatedFileIsAnError) {
  const fs::path file = tempFile("short.pfm");
  writeRaw(file, "PF\n4 4\n-1.0\n", {1, 2, 3}, false);
  const Result<Image> image = image_codecs::decodePfm(file);
  fs::remove(file);
  ASSERT_FALSE(image);
  EXPECT_NE(image.error().message.find("ends early"), std::string::npos) << image.error().message;
}

// Found by fuzzing: 17 bytes whose header claims 111111111 x 3 pixels made
// the reader allocate and zero 1.3 GB before it found the data missing.
TEST(Pfm, HeaderClaimingMoreThanTheFileHoldsIsAnError) {
  const fs::path file = tempFile("claims.pfm");
  writeRaw(file, "Pf\n0111111111 3\n1", {}, false);
  const Result<Image> image = image_codecs::decodePfm(file);
  fs::remove(file);
  ASSERT_FALSE(image);
  EXPECT_NE(image.error().message.find("111111111 x 3 pixels need 1333333332 bytes"), std::string::npos)
      << image.error().message;
}

TEST(Pfm, WrongMagicIsAnError) {
  const fs::path file = tempFile("magic.pfm");
  writeRaw(file, "P6\n1 1\n255\n", {}, false);
  const Result<Image> image = image_codecs::decodePfm(file);
  fs::remove(file);
  ASSERT_FALSE(image);
  EXPECT_NE(image.error().message.find("not a PFM"), std::string::npos) << image.error().message;
}

}  // namespace
}  // namespace penumbra
