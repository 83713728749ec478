// The film's weighted means: exact for constant radiance whatever the
// filter, weighted by the sample weights, blind to NaN samples, and tiled
// without gaps or overlaps.
#include "raytrace/film.h"

#include <gtest/gtest.h>

#include "engine/rng.h"
#include "engine/setting_names.h"
#include "engine/sampling.h"
#include "raytrace/filter.h"

namespace penumbra::test {
namespace {

TEST(Film, ConstantRadianceStaysExactlyConstantForEveryFilter) {
  const Rgb radiance(0.3f, 0.7f, 1.9f);
  for (FilterKind kind : {FilterKind::Box, FilterKind::Tent, FilterKind::Gaussian, FilterKind::Mitchell}) {
    const Filter filter = Filter::make(kind, kind == FilterKind::Mitchell ? 2.0f : 1.5f).value();
    for (std::uint32_t spp : {1u, 2u, 4u, 9u, 64u}) {
      FilmTile tile({0, 0, 8, 8});
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
          for (std::uint32_t s = 0; s < spp; ++s) {
            Pcg32 rng = pixelSampleRng(5, std::uint32_t(y * 8 + x), s);
            const Vec2 jitter(rng.nextFloat(), rng.nextFloat());
            tile.addSample(x, y, radiance, filter.sample(stratifiedSample2D(s, spp, jitter)).weight);
          }
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) ASSERT_EQ(tile.pixel(x, y), radiance) << settingName(kind) << " spp " << spp;
    }
  }
}

TEST(Film, PixelIsTheWeightedMeanOfItsSamples) {
  FilmTile tile({10, 20, 12, 22});
  tile.addSample(11, 21, Rgb(1.0f), 1.0f);
  tile.addSample(11, 21, Rgb(4.0f, 0.0f, 2.0f), 3.0f);
  tile.addSample(11, 21, Rgb(100.0f), -0.5f);  // a negative lobe pulls the mean away
  // (1 + 12 - 50, 1 + 0 - 50, 1 + 6 - 50) / 3.5
  EXPECT_FLOAT_EQ(tile.pixel(11, 21).x, -37.0f / 3.5f);
  EXPECT_FLOAT_EQ(tile.pixel(11, 21).y, -49.0f / 3.5f);
  EXPECT_FLOAT_EQ(tile.pixel(11, 21).z, -43.0f / 3.5f);
  EXPECT_EQ(tile.pixel(10, 20), Rgb(0.0f)) << "no samples: black";
}

TEST(Film, NonFiniteSamplesAreDroppedAndCounted) {
  FilmTile tile({0, 0, 1, 1});
  tile.addSample(0, 0, Rgb(2.0f), 1.0f);
  tile.addSample(0, 0, Rgb(std::nanf(""), 0, 0), 1.0f);
  tile.addSample(0, 0, Rgb(kInfinity), 1.0f);
  tile.addSample(0, 0, Rgb(1.0f), kInfinity);
  EXPECT_EQ(tile.pixel(0, 0), Rgb(2.0f));
  EXPECT_EQ(tile.rejectedSamples(), 3u);
  tile.reset({0, 0, 1, 1});
  EXPECT_EQ(tile.rejectedSamples(), 0u);
  EXPECT_EQ(tile.pixel(0, 0), Rgb(0.0f));
}

TEST(Film, TilesCoverTheImageOnce) {
  Film film(37, 21);
  std::vector<int> covered(37 * 21, 0);
  for (const TileRect& r : film.tiles(16)) {
    EXPECT_LE(r.width(), 16);
    EXPECT_LE(r.height(), 16);
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) ++covered[std::size_t(y * 37 + x)];
  }
  for (int c : covered) ASSERT_EQ(c, 1);
  EXPECT_EQ(film.tiles(16).size(), 3u * 2u);
}

TEST(Film, WriteTileResolvesOnlyItsPixels) {
  Film film(4, 4);
  FilmTile tile({2, 0, 4, 2});
  tile.addSample(3, 1, Rgb(0.5f), 2.0f);
  film.writeTile(tile);
  EXPECT_EQ(film.image().at(3, 1), Rgb(0.5f));
  EXPECT_EQ(film.image().at(1, 1), Rgb(0.0f));
}

}  // namespace
}  // namespace penumbra::test
