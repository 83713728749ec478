#include "engine/tonemap.h"

#include <gtest/gtest.h>

#include "engine/setting_names.h"

namespace penumbra {
namespace {

TEST(ToneMap, ParsesTheDocumentedNames) {
  EXPECT_EQ(parseSetting<ToneMap>("clamp"), ToneMap::Clamp);
  EXPECT_EQ(parseSetting<ToneMap>("reinhard"), ToneMap::Reinhard);
  EXPECT_EQ(parseSetting<ToneMap>("aces"), ToneMap::Aces);
  EXPECT_FALSE(parseSetting<ToneMap>("ACES").has_value());
  EXPECT_FALSE(parseSetting<ToneMap>("").has_value());
}

TEST(ToneMap, ClampKeepsTheUnitRange) {
  EXPECT_EQ(toneMap(ToneMap::Clamp, Rgb(-0.5f, 0.25f, 3.0f)), Rgb(0.0f, 0.25f, 1.0f));
}

TEST(ToneMap, ReinhardIsXOverOnePlusX) {
  EXPECT_FLOAT_EQ(toneMapReinhard(1.0f), 0.5f);
  EXPECT_FLOAT_EQ(toneMapReinhard(3.0f), 0.75f);
  EXPECT_FLOAT_EQ(toneMapReinhard(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(toneMapReinhard(-2.0f), 0.0f);
  EXPECT_LT(toneMapReinhard(1e6f), 1.0f);
}

TEST(ToneMap, AcesFitAtKnownPoints) {
  // (x (2.51 x + 0.03)) / (x (2.43 x + 0.59) + 0.14)
  EXPECT_FLOAT_EQ(toneMapAces(0.0f), 0.0f);
  EXPECT_NEAR(toneMapAces(1.0f), 2.54f / 3.16f, 1e-6f);
  EXPECT_NEAR(toneMapAces(0.18f), (0.18f * (2.51f * 0.18f + 0.03f)) / (0.18f * (2.43f * 0.18f + 0.59f) + 0.14f), 1e-6f);
  EXPECT_FLOAT_EQ(toneMapAces(100.0f), 1.0f);  // the fit passes 1 near x = 7.24 and is clamped there
}

TEST(ToneMap, CurvesAreMonotone) {
  for (ToneMap curve : {ToneMap::Clamp, ToneMap::Reinhard, ToneMap::Aces}) {
    float previous = -1.0f;
    for (int i = 0; i <= 200; ++i) {
      const float y = toneMap(curve, Rgb(float(i) * 0.05f)).x;
      EXPECT_GE(y, previous) << int(curve) << " at " << i;
      EXPECT_GE(y, 0.0f);
      EXPECT_LE(y, 1.0f);
      previous = y;
    }
  }
}

TEST(ToneMap, ExposureIsInStops) {
  EXPECT_EQ(applyExposure(Rgb(1.0f, 2.0f, 4.0f), 1.0f), Rgb(2.0f, 4.0f, 8.0f));
  EXPECT_EQ(applyExposure(Rgb(1.0f), -2.0f), Rgb(0.25f));
  EXPECT_EQ(applyExposure(Rgb(0.3f), 0.0f), Rgb(0.3f));
}

}  // namespace
}  // namespace penumbra
