#include "engine/image_io.h"

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

namespace penumbra {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test, removed afterwards.
class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("penumbra-image-io-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path path(const std::string& name) const { return dir_ / name; }
  std::vector<std::string> filesInDir() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    return names;
  }

  fs::path dir_;
};

/// Every pixel different, so a flipped or transposed read shows.
Image gradient(int w, int h, float scale) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) image.at(x, y) = scale * Rgb(float(x + 1), float(y + 1), float(x * h + y + 1) / 8.0f);
  }
  return image;
}

Image uniform(int w, int h, const Rgb& c) {
  Image image(w, h);
  for (Rgb& p : image.pixels) p = c;
  return image;
}

/// The 8-bit values as stored in the file, read independently of readImage.
std::vector<unsigned char> rawBytes(const fs::path& file, int& channels) {
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  channels = spec.nchannels;
  std::vector<unsigned char> bytes(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(channels));
  in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, bytes.data());
  return bytes;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A PFM header read from /dev/zero never ends: devices are not opened.
TEST(ImageRead, DeviceIsRefusedBeforeReading) {
  const Result<Image> read = readImage("/dev/zero");
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("character device"), std::string::npos) << read.error().message;
}

TEST_F(ImageIo, ExrRoundTripIsWithinHalfPrecision) {
  const Image original = gradient(5, 3, 0.37f);
  ASSERT_TRUE(writeImage(path("a.exr"), original).ok());
  const Result<Image> read = readImage(path("a.exr"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->width, 5);
  ASSERT_EQ(read->height, 3);
  for (std::size_t i = 0; i < original.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      // Half keeps 11 significant bits: rounding is off by at most 2^-11 relative.
      const float v = original.pixels[i][c];
      EXPECT_NEAR(read->pixels[i][c], v, std::ldexp(v, -11)) << "pixel " << i << " channel " << c;
    }
  }
}

TEST_F(ImageIo, ExrFullFloatIsExact) {
  Image original = gradient(4, 4, 1.0f / 3.0f);
  original.at(1, 2) = Rgb(1e-30f, 123456.789f, 70000.0f);  // beyond half's range both ways
  DisplayOptions options;
  options.exrFullFloat = true;
  ASSERT_TRUE(writeImage(path("f.exr"), original, {}, options).ok());
  const Result<Image> read = readImage(path("f.exr"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  for (std::size_t i = 0; i < original.pixels.size(); ++i) EXPECT_EQ(read->pixels[i], original.pixels[i]) << i;
}

TEST_F(ImageIo, ExrCarriesTheRunsMetadata) {
  ImageMetadata metadata;
  metadata.spp = 64;
  metadata.renderSeconds = 12.5;
  metadata.seed = 18446744073709551557ull;  // needs all 64 bits
  metadata.scene = "scenes/cornell.json";
  metadata.integrator = "path";
  ASSERT_TRUE(writeImage(path("m.exr"), gradient(2, 2, 1.0f), metadata).ok());

  auto in = OIIO::ImageInput::open(path("m.exr").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.get_int_attribute("penumbra:spp"), 64);
  EXPECT_DOUBLE_EQ(spec.get_float_attribute("penumbra:render_seconds"), 12.5);
  EXPECT_EQ(spec.get_string_attribute("penumbra:seed"), "18446744073709551557");
  EXPECT_EQ(spec.get_string_attribute("penumbra:scene"), "scenes/cornell.json");
  EXPECT_EQ(spec.get_string_attribute("penumbra:integrator"), "path");
  EXPECT_EQ(spec.get_string_attribute("penumbra:version"), PENUMBRA_VERSION);
  EXPECT_EQ(spec.get_string_attribute("Software"), std::string("penumbra ") + PENUMBRA_VERSION);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::HALF);
}

TEST_F(ImageIo, PngCarriesTheRunsMetadataAsText) {
  ImageMetadata metadata;
  metadata.spp = 64;
  metadata.seed = 18446744073709551557ull;
  metadata.scene = "scenes/cornell.json";
  metadata.integrator = "whitted";
  ASSERT_TRUE(writeImage(path("m.png"), gradient(2, 2, 0.1f), metadata).ok());

  // Read by OpenImageIO, which shares no code with our libpng writer.
  auto in = OIIO::ImageInput::open(path("m.png").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(spec.nchannels, 3);
  EXPECT_EQ(spec.get_string_attribute("penumbra:spp"), "64");
  EXPECT_EQ(spec.get_string_attribute("penumbra:seed"), "18446744073709551557");
  EXPECT_EQ(spec.get_string_attribute("penumbra:scene"), "scenes/cornell.json");
  EXPECT_EQ(spec.get_string_attribute("penumbra:integrator"), "whitted");
  EXPECT_EQ(spec.get_string_attribute("Software"), std::string("penumbra ") + PENUMBRA_VERSION);
}

TEST_F(ImageIo, PfmRoundTripIsExact) {
  const Image original = gradient(3, 5, 0.1f);
  ASSERT_TRUE(writeImage(path("a.pfm"), original).ok());
  const Result<Image> read = readImage(path("a.pfm"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->width, 3);
  ASSERT_EQ(read->height, 5);
  for (std::size_t i = 0; i < original.pixels.size(); ++i) EXPECT_EQ(read->pixels[i], original.pixels[i]) << i;
}

TEST_F(ImageIo, PfmLayoutIsBottomRowFirst) {
  Image image(2, 2);
  image.at(0, 0) = Rgb(1, 2, 3);  // top row
  image.at(1, 0) = Rgb(4, 5, 6);
  image.at(0, 1) = Rgb(7, 8, 9);  // bottom row, stored first
  image.at(1, 1) = Rgb(10, 11, 12);
  ASSERT_TRUE(writeImage(path("l.pfm"), image).ok());
  const std::string bytes = slurp(path("l.pfm"));
  const std::string header = "PF\n2 2\n-1.0\n";
  ASSERT_EQ(bytes.size(), header.size() + 12 * sizeof(float));
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  std::vector<float> values(12);
  std::memcpy(values.data(), bytes.data() + header.size(), 12 * sizeof(float));
  EXPECT_EQ(values, (std::vector<float>{7, 8, 9, 10, 11, 12, 1, 2, 3, 4, 5, 6}));
}

TEST_F(ImageIo, HdrRoundTripIsWithinRgbePrecision) {
  const Image original = gradient(4, 3, 2.5f);
  ASSERT_TRUE(writeImage(path("a.hdr"), original).ok());
  const Result<Image> read = readImage(path("a.hdr"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  for (std::size_t i = 0; i < original.pixels.size(); ++i) {
    // RGBE: 8-bit mantissas under the brightest channel's exponent, so each
    // channel is off by at most 2^-7 of that channel.
    const float tolerance = maxComponent(original.pixels[i]) / 128.0f;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(read->pixels[i][c], original.pixels[i][c], tolerance) << i;
  }
}

TEST_F(ImageIo, PngStoresSrgbCodeValues) {
  Image image(4, 1);
  image.at(0, 0) = Rgb(0.0f, 1.0f, 0.5f);  // sRGB(0.5) = 0.73536 -> 187.516 -> 188
  image.at(1, 0) = Rgb(0.18f, 0.2f, 0.001f);  // 117.646 -> 118, 123.555 -> 124, 3.295 -> 3
  image.at(2, 0) = Rgb(-1.0f, 7.0f, 0.25f);  // clamped to 0 and 255; 136.960 -> 137
  image.at(3, 0) = Rgb(std::numeric_limits<float>::quiet_NaN(), kInfinity, 0.5f);  // non-finite pixels become 0
  ASSERT_TRUE(writeImage(path("a.png"), image).ok());
  int channels = 0;
  const std::vector<unsigned char> bytes = rawBytes(path("a.png"), channels);
  ASSERT_EQ(channels, 3);
  const std::vector<unsigned char> expected = {0, 255, 188, 118, 124, 3, 0, 255, 137, 0, 0, 0};
  EXPECT_EQ(bytes, expected);
}

TEST_F(ImageIo, PngRoundTripIsWithinOneCodeValue) {
  const Image original = gradient(6, 4, 0.035f);  // all channels in [0, 1]
  ASSERT_TRUE(writeImage(path("a.png"), original).ok());
  const Result<Image> read = readImage(path("a.png"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  for (std::size_t i = 0; i < original.pixels.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      // Compared in the encoded domain, where quantisation is uniform; the
      // reference curve is the standard's formula in double precision.
      const auto encode = [](double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055; };
      EXPECT_NEAR(encode(read->pixels[i][c]), encode(original.pixels[i][c]), 1.0 / 255.0) << i;
    }
  }
}

TEST_F(ImageIo, PngAppliesExposureThenToneMap) {
  DisplayOptions exposed;
  exposed.exposure = 1.0f;  // 0.25 -> 0.5 -> 188
  ASSERT_TRUE(writeImage(path("e.png"), uniform(1, 1, Rgb(0.25f)), {}, exposed).ok());
  DisplayOptions reinhard;
  reinhard.toneMap = ToneMap::Reinhard;  // 1 / (1 + 1) = 0.5 -> 188
  ASSERT_TRUE(writeImage(path("r.png"), uniform(1, 1, Rgb(1.0f)), {}, reinhard).ok());
  DisplayOptions aces;
  aces.toneMap = ToneMap::Aces;  // 2.54 / 3.16 = 0.80380 -> sRGB 0.90823 -> 231.60 -> 232
  ASSERT_TRUE(writeImage(path("a.png"), uniform(1, 1, Rgb(1.0f)), {}, aces).ok());
  int channels = 0;
  EXPECT_EQ(rawBytes(path("e.png"), channels)[0], 188);
  EXPECT_EQ(rawBytes(path("r.png"), channels)[0], 188);
  EXPECT_EQ(rawBytes(path("a.png"), channels)[0], 232);
}

TEST_F(ImageIo, JpegIsWrittenAndDecodedToLinear) {
  ASSERT_TRUE(writeImage(path("a.jpg"), uniform(16, 16, Rgb(0.5f))).ok());
  const Result<Image> read = readImage(path("a.jpg"));
  ASSERT_TRUE(read.ok()) << read.error().message;
  // A flat field survives JPEG's transform up to a code value or so: 188 +- 2
  // decodes to linear [0.4950, 0.5107].
  EXPECT_NEAR(read->at(8, 8).x, 0.5f, 0.012f);
}

TEST_F(ImageIo, UnknownToneMapIsAnErrorNamingTheChoices) {
  DisplayOptions options;
  options.toneMap = static_cast<ToneMap>(7);  // no such curve: a number cast by a program that fills the struct
  const Status s = writeImage(path("a.png"), uniform(1, 1, Rgb(0.5f)), {}, options);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'7'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("clamp, reinhard, aces"), std::string::npos) << s.message();
  EXPECT_TRUE(filesInDir().empty());
}

TEST_F(ImageIo, UnknownExtensionListsTheSupportedOnes) {
  const Status s = writeImage(path("a.tiff"), uniform(1, 1, Rgb(0.5f)));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("a.tiff"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("'.tiff'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(".exr, .hdr, .pfm, .png, .jpg, .jpeg"), std::string::npos) << s.message();
  EXPECT_TRUE(filesInDir().empty());
}

TEST_F(ImageIo, ExtensionIsCaseInsensitive) {
  ASSERT_TRUE(writeImage(path("A.PNG"), uniform(1, 1, Rgb(0.5f))).ok());
  int channels = 0;
  EXPECT_EQ(rawBytes(path("A.PNG"), channels)[0], 188);
}

TEST_F(ImageIo, MissingFolderIsAnError) {
  const Status s = writeImage(path("no/such/folder/a.exr"), uniform(1, 1, Rgb(0.5f)));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("a.exr"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("does not exist"), std::string::npos) << s.message();
}

/// Lowers the soft file-size limit for the scope, so that writes past it fail
/// with EFBIG: a full disk, as far as the writer can tell.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previousHandler_ = std::signal(SIGXFSZ, SIG_IGN);  // the default action kills the process
    rlimit lowered = saved_;
    lowered.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &lowered);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previousHandler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*previousHandler_)(int) = nullptr;
};

/// Pixels that no compressor can shrink much.
Image noise(int w, int h) {
  Image image(w, h);
  std::uint32_t state = 12345;
  const auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) / float(1 << 24);
  };
  for (Rgb& p : image.pixels) p = Rgb(next(), next(), next());
  return image;
}

TEST_F(ImageIo, FailedWriteLeavesNoTemporaryAndKeepsTheOldFile) {
  for (const std::string name : {"old.exr", "old.pfm", "old.png", "old.hdr"}) {
    const fs::path target = path(name);
    { std::ofstream(target) << "previous render"; }
    DisplayOptions fullFloat;
    fullFloat.exrFullFloat = true;
    Status s;
    {
      const FileSizeLimit limit(16 * 1024);  // the image needs about 768 KiB (200 KiB as .png)
      s = writeImage(target, noise(256, 256), {}, fullFloat);
    }
    ASSERT_FALSE(s.ok()) << name;
    EXPECT_NE(s.message().find(name), std::string::npos) << s.message();
    EXPECT_EQ(slurp(target), "previous render") << name;
    EXPECT_EQ(filesInDir(), std::vector<std::string>{name});
    fs::remove(target);
  }
}

TEST_F(ImageIo, TooWideJpegIsRefusedBeforeWriting) {
  // libjpeg would exit the process past 65500 pixels a side.
  const Status s = writeImage(path("wide.jpg"), uniform(70000, 1, Rgb(0.5f)));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("at most 65500"), std::string::npos) << s.message();
  EXPECT_TRUE(filesInDir().empty());
}

TEST_F(ImageIo, ImpossiblyLargeImageIsRefusedBeforeAllocating) {
  Image huge;
  huge.width = 1 << 20;
  huge.height = 1 << 20;  // 2^40 pixels, and no storage behind them
  const Status s = writeImage(path("huge.exr"), huge);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("too large"), std::string::npos) << s.message();
  EXPECT_TRUE(filesInDir().empty());
}

TEST_F(ImageIo, PixelCountMustMatchTheSize) {
  Image broken(2, 2);
  broken.pixels.pop_back();
  const Status s = writeImage(path("b.exr"), broken);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("holds 3"), std::string::npos) << s.message();
}

TEST_F(ImageIo, ReadingAMissingFileNamesIt) {
  const Result<Image> read = readImage(path("absent.exr"));
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.error().message.find("absent.exr"), std::string::npos) << read.error().message;
}

}  // namespace
}  // namespace penumbra
