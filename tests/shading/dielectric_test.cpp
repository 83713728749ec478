// Snell, Fresnel and total internal reflection against values worked by hand,
// and the media stack's choice of indices for glass in water.
#include "shading/dielectric.h"

#include <gtest/gtest.h>

#include "shading/media_stack.h"

namespace penumbra {
namespace {

TEST(Dielectric, RefractionObeysSnellsLaw) {
  // 30 degrees in air onto glass 1.5: sin(theta_t) = 0.5 / 1.5.
  const Vec3 n(0, 1, 0);
  const float thetaI = radians(30.0f);
  const Vec3 d(std::sin(thetaI), -std::cos(thetaI), 0.0f);
  Vec3 t;
  ASSERT_TRUE(refractDirection(d, n, 1.0f, 1.5f, t));
  EXPECT_NEAR(glm::length(t), 1.0f, 1e-6f);
  EXPECT_NEAR(t.x, 0.5f / 1.5f, 1e-6f) << "sin(theta_t), in the plane of incidence";
  EXPECT_NEAR(t.y, -std::sqrt(1.0f - (1.0f / 3.0f) * (1.0f / 3.0f)), 1e-6f);
  EXPECT_EQ(t.z, 0.0f);
}

TEST(Dielectric, NormalIncidenceGoesStraightThroughAndReflectsBack) {
  Vec3 t;
  ASSERT_TRUE(refractDirection(Vec3(0, 0, -1), Vec3(0, 0, 1), 1.0f, 1.5f, t));
  EXPECT_NEAR(t.z, -1.0f, 1e-7f);
  const Vec3 r = reflectDirection(glm::normalize(Vec3(1, -1, 0)), Vec3(0, 1, 0));
  EXPECT_NEAR(r.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(r.y, std::sqrt(0.5f), 1e-6f);
}

TEST(Dielectric, FresnelAtNormalIncidence) {
  // ((n1 - n2) / (n1 + n2))^2: 0.04 for glass, and the same from either side.
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.5f, 1.0f), 0.04f, 1e-6f);
  const float water = (1.0f - 1.33f) / 2.33f;
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f, 1.33f), water * water, 1e-6f);
  EXPECT_NEAR(fresnelSchlick(1.0f, 1.0f, 1.5f), 0.04f, 1e-6f);
  const FresnelTerms terms = fresnelDielectricTerms(1.0f, 1.0f, 1.5f);
  EXPECT_NEAR(terms.rs, terms.rp, 1e-7f) << "no plane of incidence: the polarisations agree";
}

TEST(Dielectric, NoParallelReflectionAtBrewstersAngle) {
  // tan(theta_B) = n2 / n1; s-polarised reflectance there is sin^2(theta_i - theta_t) / sin^2(theta_i + theta_t)
  // with theta_i + theta_t = 90 degrees: sin^2(theta_i - theta_t).
  for (float n2 : {1.33f, 1.5f, 2.4f}) {
    const float thetaB = std::atan(n2);
    const float thetaT = 0.5f * kPi - thetaB;
    const FresnelTerms f = fresnelDielectricTerms(std::cos(thetaB), 1.0f, n2);
    EXPECT_NEAR(f.rp, 0.0f, 1e-6f) << "n2 = " << n2;
    const float sd = std::sin(thetaB - thetaT);
    EXPECT_NEAR(f.rs, sd * sd, 1e-5f) << "n2 = " << n2;
    // Inside the denser medium Brewster's angle is the complement.
    EXPECT_NEAR(fresnelDielectricTerms(std::cos(thetaT), n2, 1.0f).rp, 0.0f, 1e-6f);
  }
}

TEST(Dielectric, TotalInternalReflectionBeyondTheCriticalAngle) {
  const float critical = std::asin(1.0f / 1.5f);  // 41.81 degrees
  const Vec3 n(0, 1, 0);
  for (float delta : {-0.01f, 0.01f}) {
    const float theta = critical + delta;
    const Vec3 d(std::sin(theta), -std::cos(theta), 0.0f);
    Vec3 t;
    const bool refracted = refractDirection(d, n, 1.5f, 1.0f, t);
    EXPECT_EQ(refracted, delta < 0.0f) << "theta - critical = " << delta;
    const float r = fresnelDielectric(std::cos(theta), 1.5f, 1.0f);
    if (delta > 0.0f) {
      EXPECT_EQ(r, 1.0f);
      EXPECT_EQ(fresnelSchlick(std::cos(theta), 1.5f, 1.0f), 1.0f);
    } else {
      EXPECT_LT(r, 1.0f);
      EXPECT_NEAR(t.x, 1.5f * std::sin(theta), 1e-5f) << "grazing out, nearly along the surface";
    }
  }
}

TEST(Dielectric, ReflectedAndTransmittedPowerSumToOne) {
  // Transmitted power from the Fresnel amplitude t: T = (n2 cos_t)/(n1 cos_i) t^2,
  // with t_s = 2 n1 cos_i / (n1 cos_i + n2 cos_t), t_p = 2 n1 cos_i / (n2 cos_i + n1 cos_t).
  for (float deg = 0.0f; deg < 89.5f; deg += 7.5f) {
    const float n1 = 1.0f, n2 = 1.5f;
    const float cosI = std::cos(radians(deg));
    const float sinT = n1 / n2 * std::sin(radians(deg));
    const float cosT = std::sqrt(1.0f - sinT * sinT);
    const float ts = 2.0f * n1 * cosI / (n1 * cosI + n2 * cosT);
    const float tp = 2.0f * n1 * cosI / (n2 * cosI + n1 * cosT);
    const float k = n2 * cosT / (n1 * cosI);
    const FresnelTerms f = fresnelDielectricTerms(cosI, n1, n2);
    EXPECT_NEAR(f.rs + k * ts * ts, 1.0f, 1e-5f) << deg << " degrees";
    EXPECT_NEAR(f.rp + k * tp * tp, 1.0f, 1e-5f) << deg << " degrees";
  }
}

TEST(Dielectric, SchlickStaysCloseToTheExactCurve) {
  for (float deg = 0.0f; deg < 89.0f; deg += 5.0f) {
    const float c = std::cos(radians(deg));
    EXPECT_NEAR(fresnelSchlick(c, 1.0f, 1.5f), fresnelDielectric(c, 1.0f, 1.5f), 0.04f) << deg;  // worst near grazing
  }
  EXPECT_EQ(fresnelReflectance(FresnelMode::Schlick, 0.0f, 1.0f, 1.5f), 1.0f) << "grazing incidence reflects all";
}

TEST(MediaStack, GlassInWaterUsesTheRightPairOfIndices) {
  const Medium water{1, 1.33f, Rgb(0.1f)};
  const Medium glass{2, 1.5f, Rgb(0.0f)};
  MediaStack stack;
  EXPECT_EQ(stack.ior(), 1.0f);
  // Air into water.
  EXPECT_EQ(stack.iorHere(water.ior, true), 1.0f);
  EXPECT_EQ(stack.iorBeyond(water.material, water.ior, true), 1.33f);
  stack.cross(water, true);
  // Water into glass.
  EXPECT_EQ(stack.iorHere(glass.ior, true), 1.33f);
  EXPECT_EQ(stack.iorBeyond(glass.material, glass.ior, true), 1.5f);
  stack.cross(glass, true);
  EXPECT_EQ(stack.absorption(), Rgb(0.0f));
  // Glass back into water, not into air.
  EXPECT_EQ(stack.iorHere(glass.ior, false), 1.5f);
  EXPECT_EQ(stack.iorBeyond(glass.material, glass.ior, false), 1.33f);
  stack.cross(glass, false);
  EXPECT_EQ(stack.ior(), 1.33f);
  EXPECT_EQ(stack.absorption(), Rgb(0.1f));
  // Water into air.
  EXPECT_EQ(stack.iorBeyond(water.material, water.ior, false), 1.0f);
  stack.cross(water, false);
  EXPECT_EQ(stack.size(), 0);
}

TEST(MediaStack, LeavingTheOuterOfOverlappingSolidsKeepsTheInner) {
  const Medium a{1, 1.2f, Rgb(0.0f)}, b{2, 1.7f, Rgb(0.0f)};
  MediaStack stack;
  stack.cross(a, true);
  stack.cross(b, true);
  EXPECT_EQ(stack.iorBeyond(a.material, a.ior, false), 1.7f) << "still inside b";
  stack.cross(a, false);
  EXPECT_EQ(stack.ior(), 1.7f);
  EXPECT_EQ(stack.size(), 1);
}

}  // namespace
}  // namespace penumbra
