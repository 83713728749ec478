#include "engine/color.h"

#include <gtest/gtest.h>

namespace penumbra {
namespace {

// Reference values: IEC 61966-2-1's formula evaluated in double precision,
// 1.055 * v^(1/2.4) - 0.055 above 0.0031308 and 12.92 * v below.
TEST(Srgb, EncodesKnownPoints) {
  EXPECT_FLOAT_EQ(linearToSrgb(0.0f), 0.0f);
  EXPECT_NEAR(linearToSrgb(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(linearToSrgb(0.5f), 0.7353569830524495f, 1e-6f);
  EXPECT_NEAR(linearToSrgb(0.18f), 0.46135612950044164f, 1e-6f);  // photographic middle grey
  EXPECT_NEAR(linearToSrgb(0.2f), 0.48452920448170694f, 1e-6f);
}

TEST(Srgb, LinearSegmentNearBlack) {
  EXPECT_FLOAT_EQ(linearToSrgb(0.001f), 0.01292f);
  EXPECT_FLOAT_EQ(linearToSrgb(0.0031308f), 12.92f * 0.0031308f);
}

TEST(Srgb, CurveIsContinuousAtTheBreakpoint) {
  // The two pieces meet at 0.0031308 (encoded 0.04045) to about 1e-7.
  const float below = linearToSrgb(0.0031308f);
  const float above = linearToSrgb(std::nextafter(0.0031308f, 1.0f));
  EXPECT_NEAR(below, 0.0404499f, 1e-6f);
  EXPECT_NEAR(above, below, 1e-6f);
}

TEST(Srgb, DecodesKnownPoints) {
  EXPECT_FLOAT_EQ(srgbToLinear(0.0f), 0.0f);
  EXPECT_NEAR(srgbToLinear(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(srgbToLinear(0.5f), 0.21404114048223255f, 1e-6f);
  EXPECT_NEAR(srgbToLinear(0.2f), 0.033104766570885055f, 1e-7f);
  EXPECT_FLOAT_EQ(srgbToLinear(0.02f), 0.02f / 12.92f);
  EXPECT_NEAR(srgbToLinear(188.0f / 255.0f), 0.5028864580325687f, 1e-6f);
}

TEST(Srgb, DecodeInvertsEncode) {
  for (int i = 0; i <= 1000; ++i) {
    const float v = float(i) / 1000.0f;
    EXPECT_NEAR(srgbToLinear(linearToSrgb(v)), v, 2e-6f) << v;
  }
}

TEST(Srgb, RgbOverloadsWorkPerChannel) {
  const Rgb encoded = linearToSrgb(Rgb(0.0f, 0.5f, 1.0f));
  EXPECT_FLOAT_EQ(encoded.x, 0.0f);
  EXPECT_NEAR(encoded.y, 0.7353569830524495f, 1e-6f);
  EXPECT_NEAR(encoded.z, 1.0f, 1e-6f);
  const Rgb decoded = srgbToLinear(Rgb(0.5f, 0.0f, 0.2f));
  EXPECT_NEAR(decoded.x, 0.21404114048223255f, 1e-6f);
  EXPECT_FLOAT_EQ(decoded.y, 0.0f);
  EXPECT_NEAR(decoded.z, 0.033104766570885055f, 1e-7f);
}

}  // namespace
}  // namespace penumbra
