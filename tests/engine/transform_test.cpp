#include "engine/transform.h"

#include <gtest/gtest.h>

#include <cmath>

namespace penumbra {
namespace {

void expectVecNear(const Vec3& actual, const Vec3& expected, float tol = 1e-5f) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(actual.z, expected.z, tol);
}

TEST(Transform, TranslateMovesPointsNotVectors) {
  const Transform t = Transform::translate(Vec3(4, 5, 6));
  expectVecNear(t.point(Vec3(1, 2, 3)), Vec3(5, 7, 9));
  expectVecNear(t.vector(Vec3(1, 2, 3)), Vec3(1, 2, 3));
  expectVecNear(t.normal(Vec3(0, 1, 0)), Vec3(0, 1, 0));
  expectVecNear(t.inverse().point(Vec3(5, 7, 9)), Vec3(1, 2, 3));
}

TEST(Transform, ScaleAndItsInverse) {
  const Transform s = Transform::scale(Vec3(2, 3, 4));
  expectVecNear(s.point(Vec3(1, 1, 1)), Vec3(2, 3, 4));
  expectVecNear(s.inverse().point(Vec3(2, 3, 4)), Vec3(1, 1, 1));
  const Mat4 product = s.m * s.mInv;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(product[c][r], c == r ? 1.0f : 0.0f, 1e-6f);
}

TEST(Transform, RotationIsRightHanded) {
  const float quarter = radians(90.0f);
  expectVecNear(Transform::rotate(quarter, Vec3(0, 0, 1)).point(Vec3(1, 0, 0)), Vec3(0, 1, 0));
  expectVecNear(Transform::rotate(quarter, Vec3(0, 1, 0)).point(Vec3(0, 0, 1)), Vec3(1, 0, 0));
  expectVecNear(Transform::rotate(quarter, Vec3(2, 0, 0)).point(Vec3(0, 1, 0)), Vec3(0, 0, 1));  // axis need not be unit
  // 120 degrees about (1,1,1) cycles the axes.
  expectVecNear(Transform::rotate(radians(120.0f), Vec3(1, 1, 1)).point(Vec3(1, 0, 0)), Vec3(0, 1, 0));
  const Transform r = Transform::rotate(0.7f, Vec3(1, 2, 3));
  expectVecNear(r.inverse().point(r.point(Vec3(-3, 2, 5))), Vec3(-3, 2, 5));
}

TEST(Transform, CompositionAppliesRightToLeft) {
  const Transform t = Transform::translate(Vec3(1, 0, 0)) * Transform::scale(Vec3(2));
  expectVecNear(t.point(Vec3(1, 1, 1)), Vec3(3, 2, 2));  // scaled first, then moved
  expectVecNear(t.inverse().point(Vec3(3, 2, 2)), Vec3(1, 1, 1));
}

TEST(Transform, NormalsStayPerpendicularUnderNonUniformScale) {
  const Transform s = Transform::scale(Vec3(1, 4, 1));
  const Vec3 tangent(1, 1, 0), normal(1, -1, 0);  // a surface at 45 degrees
  const Vec3 worldTangent = s.vector(tangent), worldNormal = s.normal(normal);
  expectVecNear(worldTangent, Vec3(1, 4, 0));
  expectVecNear(worldNormal, Vec3(1, -0.25f, 0));
  EXPECT_NEAR(glm::dot(worldTangent, worldNormal), 0.0f, 1e-6f);
  // Transforming the normal like a vector would break perpendicularity.
  EXPECT_GT(std::fabs(glm::dot(worldTangent, s.vector(normal))), 1.0f);
  const Transform mixed = Transform::rotate(0.4f, Vec3(0, 1, 1)) * Transform::scale(Vec3(3, 0.5f, 2));
  EXPECT_NEAR(glm::dot(mixed.vector(Vec3(0, 2, 1)), mixed.normal(Vec3(0, -1, 2))), 0.0f, 1e-5f);
}

TEST(Transform, RayParameterIsPreserved) {
  const Transform t = Transform::translate(Vec3(1, 2, 3)) * Transform::scale(Vec3(2, 2, 2));
  const Ray object{Vec3(0, 0, -5), 0.0f, Vec3(0, 0, 1), 10.0f};
  const Ray world = t.ray(object);
  expectVecNear(world.at(5.0f), t.point(object.at(5.0f)));
  EXPECT_EQ(world.tMax, 10.0f);
}

TEST(Transform, AreaScale) {
  // An xy area element under scale (2, 3, 4) grows by 2 * 3.
  EXPECT_NEAR(Transform::scale(Vec3(2, 3, 4)).areaScale(Vec3(0, 0, 1)), 6.0f, 1e-5f);
  EXPECT_NEAR(Transform::rotate(1.0f, Vec3(1, 1, 0)).areaScale(Vec3(0, 1, 0)), 1.0f, 1e-5f);
}

TEST(Transform, BoundsOfARotatedBox) {
  // The unit cube turned 45 degrees about z spans x in [-sqrt2/2, sqrt2/2], y in [0, sqrt2].
  const Bounds3 b = Transform::rotate(radians(45.0f), Vec3(0, 0, 1)).bounds(Bounds3(Vec3(0.0f), Vec3(1.0f)));
  const float h = std::sqrt(0.5f);
  expectVecNear(b.lower, Vec3(-h, 0, 0));
  expectVecNear(b.upper, Vec3(h, 2 * h, 1));
  EXPECT_TRUE(Transform().isIdentity());
  EXPECT_FALSE(Transform::translate(Vec3(1, 0, 0)).isIdentity());
}

TEST(Transform, IsDegenerate) {
  EXPECT_FALSE(Transform::isDegenerate(Mat4(1.0f)));
  EXPECT_FALSE(Transform::isDegenerate(Transform::rotate(0.3f, Vec3(1, 2, 3)).m));
  EXPECT_FALSE(Transform::isDegenerate(Transform::scale(Vec3(1e-3f, 1, 1e3f)).m));
  EXPECT_TRUE(Transform::isDegenerate(Transform::scale(Vec3(1, 0, 1)).m));
  Mat4 nan(1.0f);
  nan[3][0] = std::nanf("");
  EXPECT_TRUE(Transform::isDegenerate(nan));
  Mat4 inf(1.0f);
  inf[1][1] = kInfinity;
  EXPECT_TRUE(Transform::isDegenerate(inf));
  // Two columns almost parallel: the shape collapses to a sliver.
  Mat4 sheared(1.0f);
  sheared[1] = Vec4(1.0f, 1e-8f, 0.0f, 0.0f);
  EXPECT_TRUE(Transform::isDegenerate(sheared));
}

}  // namespace
}  // namespace penumbra
