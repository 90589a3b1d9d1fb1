// Lambertian BSDF: sampling consistency, chi-square fit, exact albedo, reciprocity,
// one-sidedness, finiteness.
#include <gtest/gtest.h>

#include "bsdf_test_helpers.h"
#include "scene/bsdfs/diffuse.h"

namespace ears {
namespace {

using test::constantTexture;
using test::directionDeg;

constexpr double kRejectP = 1e-4;

TEST(BsdfDiffuse, SampleMatchesEvalAndPdf) {
    const DiffuseBsdf bsdf(constantTexture(Rgb(0.2f, 0.5f, 0.9f)));
    for (float theta : {0.0f, 45.0f, 89.0f}) {
        EXPECT_GT(test::expectSampleConsistency(bsdf, directionDeg(theta, 20), 20000, 1), 19000);
    }
}

TEST(BsdfDiffuse, ChiSquareAgainstPdf) {
    const DiffuseBsdf bsdf(constantTexture(0.5f));
    int seed = 2;
    for (float theta : {0.0f, 60.0f, 89.5f}) {
        const auto r =
            test::chiSquareDirections(bsdf, directionDeg(theta, 0), seed++, {10, 20, 2, 200000});
        EXPECT_GT(r.pValue, kRejectP) << "theta " << theta << ": " << r.message;
    }
}

TEST(BsdfDiffuse, AlbedoIsExactlyTheReflectance) {
    const Rgb r(0.2f, 0.5f, 0.9f);
    const DiffuseBsdf bsdf(constantTexture(r));
    const auto m = test::meanWeight(bsdf, directionDeg(30, 0), 100000, 3);
    for (int c = 0; c < 3; ++c) {
        // The estimator has zero variance (cosine sampling), so the z-test tolerance
        // reduces to float round-off.
        EXPECT_NEAR(m.c[c].mean, r[c], 4 * m.c[c].standardError + 1e-6);
    }
    EXPECT_EQ(bsdf.albedo({}), r);
}

TEST(BsdfDiffuse, OneSidedAndReciprocal) {
    const DiffuseBsdf bsdf(constantTexture(0.7f));
    const Vec3 up = directionDeg(30, 0), down = directionDeg(150, 0);
    EXPECT_TRUE(bsdf.eval({}, down, up).isBlack());
    EXPECT_TRUE(bsdf.eval({}, up, down).isBlack());
    EXPECT_EQ(bsdf.pdf({}, down, up), 0.0f);
    EXPECT_FALSE(bsdf.sample({}, down, 0.5f, {0.3f, 0.3f}).has_value());
    EXPECT_NEAR(bsdf.eval({}, up, directionDeg(0, 0)).r, 0.7f / kPi, 1e-6f);
    test::expectReciprocity(bsdf, 2000, 4, false);
    test::expectFiniteEverywhere(bsdf, 5);
}

}  // namespace
}  // namespace ears
