// Delta lights: point, spot and directional. Their radiance fields are known in closed
// form, so the checks are exact up to float rounding.
#include <gtest/gtest.h>

#include <cmath>

#include "core/transform.h"
#include "scene/emitters/directional_emitter.h"
#include "scene/emitters/point_emitter.h"
#include "scene/emitters/spot_emitter.h"

namespace ears {
namespace {

void expectVecNear(const Vec3& a, const Vec3& b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(PointEmitter, InverseSquareRadianceAndDirection) {
    const PointEmitter light(Vec3(1, 2, 3), Rgb(1, 2, 3));
    EXPECT_TRUE(light.isDelta());
    EXPECT_FALSE(light.isInfinite());
    const auto s = light.sample(Vec3(1, 2, 0), Vec2(0.3f, 0.9f));
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->delta);
    EXPECT_EQ(s->pdf, 1.0f);
    expectVecNear(s->wi, Vec3(0, 0, 1), 1e-6f);
    EXPECT_NEAR(s->dist, 3.0f, 1e-6f);
    expectVecNear(s->p, Vec3(1, 2, 3), 0);
    EXPECT_NEAR(s->radiance.r, 1.0f / 9, 1e-7f);
    EXPECT_NEAR(s->radiance.g, 2.0f / 9, 1e-7f);
    EXPECT_NEAR(s->radiance.b, 3.0f / 9, 1e-7f);
    EXPECT_NEAR(light.power(), 4 * kPi * 2, 1e-4f);
}

// Irradiance on a tilted receiver: I cos(theta) / r^2, with a literal geometry.
TEST(PointEmitter, IrradianceOnTiltedPlane) {
    const PointEmitter light(Vec3(3, 0, 4), Rgb(10.0f));
    const Vec3 receiverNormal(0, 0, 1);
    const auto s = light.sample(Vec3(0.0f), Vec2(0.5f, 0.5f));
    ASSERT_TRUE(s);
    // r = 5, cos(theta) = 4 / 5.
    EXPECT_NEAR(s->radiance.r * dot(receiverNormal, s->wi), 10.0f * 0.8f / 25.0f, 1e-6f);
}

// A spot at the origin of a lookat frame pointing along +y (Mitsuba's +z of to_world).
SpotEmitter makeSpot(float cutoff, float beam) {
    return SpotEmitter(Transform::lookAt(Vec3(1, 1, 1), Vec3(1, 2, 1), Vec3(0, 0, 1)), Rgb(4.0f),
                       cutoff, beam);
}

// The reference point at `angleDeg` from the axis, at distance 2 from the light.
Vec3 pointAtAngle(float angleDeg) {
    const float a = degToRad(angleDeg);
    return Vec3(1, 1, 1) + Vec3(std::sin(a), std::cos(a), 0) * 2.0f;
}

TEST(SpotEmitter, LinearFalloffProfile) {
    const SpotEmitter spot = makeSpot(30.0f, 20.0f);
    EXPECT_TRUE(spot.isDelta());
    struct Probe {
        float angle, expected;
    };
    // Full inside the beam, linear in angle between 20 and 30 degrees, zero beyond.
    const Probe probes[] = {{0, 1},     {10, 1},        {19.5f, 1}, {22.5f, 0.75f},
                            {25, 0.5f}, {27.5f, 0.25f}, {29, 0.1f}, {30.5f, 0},
                            {60, 0},    {120, 0},       {180, 0}};
    for (const Probe& p : probes) {
        const auto s = spot.sample(pointAtAngle(p.angle), Vec2(0.1f, 0.2f));
        const float radiance = s ? s->radiance.r : 0.0f;
        EXPECT_NEAR(radiance, 4.0f * p.expected / 4.0f, 1e-4f) << "angle " << p.angle;
        if (s) {
            EXPECT_TRUE(s->delta);
            EXPECT_EQ(s->pdf, 1.0f);
            EXPECT_NEAR(s->dist, 2.0f, 1e-5f);
            expectVecNear(s->wi, normalize(Vec3(1, 1, 1) - pointAtAngle(p.angle)), 1e-5f);
        }
    }
}

TEST(SpotEmitter, FalloffInLocalFrame) {
    const SpotEmitter spot(Transform(), Rgb(1.0f), 20.0f, 15.0f);  // Mitsuba's defaults
    EXPECT_EQ(spot.falloff(Vec3(0, 0, 1)), 1.0f);
    EXPECT_EQ(spot.falloff(Vec3(0, 0, 5)), 1.0f);  // unnormalized input
    const float a = degToRad(17.5f);
    EXPECT_NEAR(spot.falloff(Vec3(std::sin(a), 0, std::cos(a))), 0.5f, 1e-4f);
    EXPECT_EQ(spot.falloff(Vec3(0, 0, -1)), 0.0f);
    EXPECT_EQ(spot.falloff(Vec3(0.0f)), 0.0f);
}

TEST(SpotEmitter, HardEdgeWhenBeamEqualsCutoff) {
    const SpotEmitter spot = makeSpot(25.0f, 25.0f);
    const auto inside = spot.sample(pointAtAngle(24.0f), Vec2(0, 0));
    ASSERT_TRUE(inside);
    EXPECT_NEAR(inside->radiance.r, 1.0f, 1e-5f);
    EXPECT_FALSE(spot.sample(pointAtAngle(26.0f), Vec2(0, 0)));
}

TEST(DirectionalEmitter, ConstantIrradianceAlongDirection) {
    DirectionalEmitter light(Vec3(1, -1, 0), Rgb(2, 3, 4));
    light.preprocess(Vec3(0, 0, 0), 10.0f);
    EXPECT_TRUE(light.isDelta());
    EXPECT_FALSE(light.isInfinite());
    for (const Vec3& ref : {Vec3(0.0f), Vec3(5, 5, 5), Vec3(-100, 3, 0)}) {
        const auto s = light.sample(ref, Vec2(0.7f, 0.2f));
        ASSERT_TRUE(s);
        EXPECT_TRUE(s->delta);
        EXPECT_EQ(s->pdf, 1.0f);
        EXPECT_EQ(s->radiance, Rgb(2, 3, 4));
        expectVecNear(s->wi, normalize(Vec3(-1, 1, 0)), 1e-6f);
        EXPECT_TRUE(std::isinf(s->dist));
        // The stand-in point lies towards the light, outside the scene's sphere.
        EXPECT_GT(length(s->p), 10.0f);
        EXPECT_GT(dot(s->p - ref, s->wi), 0.0f);
    }
    EXPECT_NEAR(light.power(), 3.0f * kPi * 100.0f, 1e-2f);
}

TEST(DirectionalEmitter, DirectionFromToWorld) {
    // Mitsuba: the light travels along +z of to_world.
    const Transform t = Transform::rotate(Vec3(1, 0, 0), 90.0f);  // +z -> -y
    const DirectionalEmitter light(t.applyVector(Vec3(0, 0, 1)), Rgb(1.0f));
    expectVecNear(light.direction(), Vec3(0, -1, 0), 1e-6f);
    const auto s = light.sample(Vec3(0.0f), Vec2(0, 0));
    ASSERT_TRUE(s);
    expectVecNear(s->wi, Vec3(0, 1, 0), 1e-6f);
}

}  // namespace
}  // namespace ears
