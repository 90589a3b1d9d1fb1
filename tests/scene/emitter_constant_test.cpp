// Constant environment: uniform directions, consistent pdf, and the irradiance pi L on a
// plane.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "scene/emitters/constant_emitter.h"
#include "support/statistics.h"

namespace ears {
namespace {

TEST(ConstantEmitter, PdfAndRadianceConsistentWithSampling) {
    ConstantEmitter light(Rgb(0.5f, 1, 2));
    light.preprocess(Vec3(1, 2, 3), 4.0f);
    EXPECT_TRUE(light.isInfinite());
    EXPECT_FALSE(light.isDelta());
    Pcg32 rng(3, 9);
    const Vec3 ref(0.5f, 0.5f, 0.5f);
    for (int i = 0; i < 2000; ++i) {
        const auto s = light.sample(ref, rng.next2D());
        ASSERT_TRUE(s);
        EXPECT_FALSE(s->delta);
        EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
        EXPECT_TRUE(std::isinf(s->dist));
        EXPECT_NEAR(light.pdfEscaped(ref, s->wi), s->pdf, 1e-3f * s->pdf);
        EXPECT_EQ(light.radianceEscaped(s->wi), s->radiance);
        EXPECT_EQ(s->radiance, Rgb(0.5f, 1, 2));
        EXPECT_GT(length(s->p - Vec3(1, 2, 3)), 4.0f);  // beyond the scene's sphere
    }
}

// Chi-square of directions binned in equal-solid-angle cells (z uniform, phi uniform).
TEST(ConstantEmitter, DirectionsAreUniformOnTheSphere) {
    const ConstantEmitter light(Rgb(1.0f));
    const int nz = 10, nphi = 20, n = 100000;
    std::vector<double> observed(nz * nphi, 0.0), expected(nz * nphi, double(n) / (nz * nphi));
    Pcg32 rng(11, 2);
    for (int i = 0; i < n; ++i) {
        const auto s = light.sample(Vec3(0.0f), rng.next2D());
        ASSERT_TRUE(s);
        const int iz = std::min(nz - 1, int((s->wi.z + 1) * 0.5f * nz));
        float phi = std::atan2(s->wi.y, s->wi.x);
        if (phi < 0) phi += kTwoPi;
        const int ip = std::min(nphi - 1, int(phi / kTwoPi * nphi));
        observed[size_t(iz * nphi + ip)] += 1;
    }
    const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
    EXPECT_GT(r.pValue, 1e-4) << r.message;
}

TEST(ConstantEmitter, IrradianceOnPlaneIsPiL) {
    const ConstantEmitter light(Rgb(1.5f));
    const Vec3 normal = normalize(Vec3(0.2f, -0.5f, 1));
    Pcg32 rng(5, 5);
    std::vector<double> values;
    for (int i = 0; i < 50000; ++i) {
        const auto s = light.sample(Vec3(0.0f), rng.next2D());
        values.push_back(s ? s->radiance.r * std::max(0.0f, dot(normal, s->wi)) / s->pdf : 0);
    }
    const test::MeanEstimate m = test::meanAndError(values);
    const double z = (m.mean - kPi * 1.5) / m.standardError;
    EXPECT_GT(test::twoSidedNormalP(z), 1e-4) << m.mean << " +- " << m.standardError;
}

TEST(ConstantEmitter, PowerUsesSceneRadius) {
    ConstantEmitter light(Rgb(1.0f));
    light.preprocess(Vec3(0.0f), 2.0f);
    EXPECT_NEAR(light.power(), kPi * 4 * kPi * 4, 1e-3f);
}

}  // namespace
}  // namespace ears
