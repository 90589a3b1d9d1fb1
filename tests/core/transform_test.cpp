#include <gtest/gtest.h>

#include "core/frame.h"
#include "core/transform.h"

namespace ears {
namespace {

void expectVecNear(const Vec3& a, const Vec3& b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Transform, CompositionAppliesRightOperandFirst) {
    const Transform t = Transform::translate(Vec3(1, 2, 3)) * Transform::scale(Vec3(2, 2, 2));
    expectVecNear(t.applyPoint(Vec3(1, 1, 1)), Vec3(3, 4, 5));
}

TEST(Transform, RotationIsCounterClockwise) {
    const Transform r = Transform::rotate(Vec3(0, 0, 1), 90);
    expectVecNear(r.applyVector(Vec3(1, 0, 0)), Vec3(0, 1, 0));
    expectVecNear(Transform::rotate(Vec3(1, 0, 0), -90).applyVector(Vec3(0, 0, 1)), Vec3(0, 1, 0));
}

TEST(Transform, InverseRoundTrips) {
    const Transform t = Transform::translate(Vec3(-3, 0.5f, 7)) *
                        Transform::rotate(Vec3(1, 1, 0), 33) * Transform::scale(Vec3(2, 0.5f, 3));
    const Vec3 p(0.3f, -1.2f, 4.0f);
    expectVecNear(t.inverse().applyPoint(t.applyPoint(p)), p, 1e-4f);
    EXPECT_FALSE(t.flipsHandedness());
    EXPECT_TRUE(Transform::scale(Vec3(-1, 1, 1)).flipsHandedness());
}

TEST(Transform, NormalsStayPerpendicularUnderNonUniformScale) {
    const Transform t = Transform::scale(Vec3(4, 1, 1)) * Transform::rotate(Vec3(0, 0, 1), 30);
    const Vec3 tangent(1, -1, 0), normal(1, 1, 0);
    EXPECT_NEAR(dot(t.applyVector(tangent), t.applyNormal(normal)), 0.0f, 1e-5f);
}

TEST(Transform, LookAtMatchesMitsubaConvention) {
    const Transform t = Transform::lookAt(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(0, 1, 0));
    expectVecNear(t.applyPoint(Vec3(0, 0, 0)), Vec3(0, 0, 5));
    expectVecNear(t.applyVector(Vec3(0, 0, 1)), Vec3(0, 0, -1));  // +z looks at the target
    expectVecNear(t.applyVector(Vec3(0, 1, 0)), Vec3(0, 1, 0));   // +y is up
    expectVecNear(t.applyVector(Vec3(1, 0, 0)), Vec3(-1, 0, 0));  // +x = up x dir (left)
}

TEST(Transform, SingularMatrixThrows) {
    EXPECT_THROW(Transform(Transform::scale(Vec3(0, 1, 1)).matrix()), std::runtime_error);
}

TEST(Frame, IsOrthonormalForAllNormals) {
    for (const Vec3 n : {Vec3(0, 0, 1), Vec3(0, 0, -1), normalize(Vec3(1, 2, 3)),
                         normalize(Vec3(-1e-7f, 0, -1))}) {
        const Frame f = Frame::fromNormal(n);
        EXPECT_NEAR(dot(f.s, f.t), 0, 1e-5f);
        EXPECT_NEAR(dot(f.s, f.n), 0, 1e-5f);
        EXPECT_NEAR(length(f.s), 1, 1e-5f);
        EXPECT_NEAR(length(f.t), 1, 1e-5f);
        const Vec3 v(0.3f, -0.4f, 0.5f);
        expectVecNear(f.toLocal(f.toWorld(v)), v);
    }
}

}  // namespace
}  // namespace ears
