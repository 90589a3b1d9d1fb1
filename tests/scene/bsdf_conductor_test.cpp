// Smooth and rough conductors: exact Fresnel values, mirror preset, sampling consistency,
// chi-square fit for GGX/Beckmann at several roughnesses and anisotropy, white furnace,
// reciprocity, finiteness.
#include <gtest/gtest.h>

#include <string>

#include "bsdf_test_helpers.h"
#include "scene/bsdfs/conductor.h"
#include "scene/bsdfs/fresnel.h"
#include "scene/bsdfs/ior_tables.h"
#include "scene/bsdfs/rough_conductor.h"

namespace ears {
namespace {

using test::constantTexture;
using test::directionDeg;

constexpr double kRejectP = 1e-4;
const Rgb kMirrorEta(0.0f), kMirrorK(1.0f);

TEST(BsdfConductor, FresnelAtNormalIncidenceIsClosedForm) {
    const Rgb eta(0.2f, 0.9f, 1.1f), k(3.9f, 2.45f, 2.14f);
    const Rgb f = fresnelConductor(1.0f, eta, k);
    for (int c = 0; c < 3; ++c) {
        const float expected = (sqr(eta[c] - 1) + sqr(k[c])) / (sqr(eta[c] + 1) + sqr(k[c]));
        EXPECT_NEAR(f[c], expected, 1e-5f);
    }
    // With k = 0 the conductor formula must agree with the dielectric one.
    for (float cosTheta : {1.0f, 0.7f, 0.3f, 0.05f}) {
        EXPECT_NEAR(fresnelConductor(cosTheta, Rgb(1.5f), Rgb(0.0f)).r,
                    fresnelDielectric(cosTheta, 1.5f).reflectance, 1e-5f);
    }
    // Grazing reflectance tends to 1.
    EXPECT_NEAR(fresnelConductor(0.0f, eta, k).g, 1.0f, 1e-5f);
}

TEST(BsdfConductor, MirrorPresetReflectsEverything) {
    const ConductorBsdf bsdf(kMirrorEta, kMirrorK, constantTexture(1.0f));
    for (float theta : {0.0f, 45.0f, 89.9f}) {
        const Vec3 wo = directionDeg(theta, 70);
        const auto s = bsdf.sample({}, wo, 0.3f, {0.1f, 0.2f});
        ASSERT_TRUE(s);
        EXPECT_TRUE(s->isDelta());
        EXPECT_EQ(s->pdf, 1.0f);
        EXPECT_NEAR(s->weight.r, 1.0f, 1e-6f);
        EXPECT_NEAR(s->wi.x, -wo.x, 1e-6f);
        EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
    }
    EXPECT_FALSE(bsdf.sample({}, directionDeg(100, 0), 0.3f, {0.1f, 0.2f}));
    EXPECT_TRUE(bsdf.eval({}, directionDeg(10, 0), directionDeg(10, 180)).isBlack());
}

TEST(BsdfConductor, GoldWeightIsFresnelTimesSpecularReflectance) {
    const auto gold = lookupConductorIor("Au");
    ASSERT_TRUE(gold);
    const ConductorBsdf bsdf(gold->eta, gold->k, constantTexture(0.5f));
    const Vec3 wo = directionDeg(60, 0);
    const auto s = bsdf.sample({}, wo, 0.5f, {0.5f, 0.5f});
    ASSERT_TRUE(s);
    const Rgb f = fresnelConductor(wo.z, gold->eta, gold->k);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(s->weight[c], 0.5f * f[c], 1e-6f);
    // Gold is yellow: red reflects more than blue.
    EXPECT_GT(f.r, f.b);
    EXPECT_FALSE(lookupConductorIor("unobtainium"));
}

struct RoughCase {
    MicrofacetType type;
    float alphaU, alphaV;
    float thetaDeg;
};

std::string describe(const RoughCase& c) {
    return std::string(c.type == MicrofacetType::GGX ? "ggx" : "beckmann") + " alpha (" +
           std::to_string(c.alphaU) + ", " + std::to_string(c.alphaV) + ") theta " +
           std::to_string(c.thetaDeg);
}

const RoughCase kRoughCases[] = {
    {MicrofacetType::GGX, 0.05f, 0.05f, 0},       {MicrofacetType::GGX, 0.05f, 0.05f, 45},
    {MicrofacetType::GGX, 0.3f, 0.3f, 30},        {MicrofacetType::GGX, 0.3f, 0.3f, 87},
    {MicrofacetType::GGX, 0.8f, 0.8f, 60},        {MicrofacetType::GGX, 0.1f, 0.5f, 40},
    {MicrofacetType::Beckmann, 0.05f, 0.05f, 20}, {MicrofacetType::Beckmann, 0.3f, 0.3f, 70},
    {MicrofacetType::Beckmann, 0.8f, 0.8f, 85},   {MicrofacetType::Beckmann, 0.5f, 0.1f, 50},
};

test::ChiSquareSetup setupFor(float alpha) {
    // Sharp lobes need finer cells (and the integration finer steps) to be resolved.
    if (alpha < 0.1f) return {36, 72, 2, 300000};
    return {18, 36, 2, 200000};
}

TEST(BsdfRoughConductor, SampleMatchesEvalAndPdf) {
    const auto cu = *lookupConductorIor("Cu");
    for (const RoughCase& c : kRoughCases) {
        const RoughConductorBsdf bsdf(cu.eta, cu.k,
                                      MicrofacetDistribution(c.type, c.alphaU, c.alphaV),
                                      constantTexture(1.0f));
        SCOPED_TRACE(describe(c));
        EXPECT_GT(test::expectSampleConsistency(bsdf, directionDeg(c.thetaDeg, 15), 20000, 21),
                  5000);
    }
}

TEST(BsdfRoughConductor, ChiSquareAgainstPdf) {
    uint64_t seed = 100;
    for (const RoughCase& c : kRoughCases) {
        const RoughConductorBsdf bsdf(kMirrorEta, kMirrorK,
                                      MicrofacetDistribution(c.type, c.alphaU, c.alphaV),
                                      constantTexture(1.0f));
        const auto r = test::chiSquareDirections(bsdf, directionDeg(c.thetaDeg, 15), seed++,
                                                 setupFor(std::min(c.alphaU, c.alphaV)));
        EXPECT_GT(r.pValue, kRejectP) << describe(c) << ": " << r.message;
    }
}

TEST(BsdfRoughConductor, WhiteFurnaceNeverCreatesEnergy) {
    uint64_t seed = 200;
    for (const RoughCase& c : kRoughCases) {
        const RoughConductorBsdf bsdf(kMirrorEta, kMirrorK,
                                      MicrofacetDistribution(c.type, c.alphaU, c.alphaV),
                                      constantTexture(1.0f));
        const auto m = test::meanWeight(bsdf, directionDeg(c.thetaDeg, 15), 100000, seed++);
        EXPECT_LE(m.c[0].mean, 1.0 + 4 * m.c[0].standardError) << describe(c);
        // Single-scattering microfacet models lose only a modest fraction to masking.
        EXPECT_GT(m.c[0].mean, 0.5) << describe(c);
    }
}

TEST(BsdfRoughConductor, ReciprocalAndFinite) {
    const auto au = *lookupConductorIor("Au");
    for (const RoughCase& c : kRoughCases) {
        SCOPED_TRACE(describe(c));
        const RoughConductorBsdf bsdf(au.eta, au.k,
                                      MicrofacetDistribution(c.type, c.alphaU, c.alphaV),
                                      constantTexture(1.0f));
        if (c.alphaU >= 0.3f) test::expectReciprocity(bsdf, 2000, 31, false);
        test::expectFiniteEverywhere(bsdf, 32);
    }
    for (MicrofacetType type : {MicrofacetType::GGX, MicrofacetType::Beckmann}) {
        const RoughConductorBsdf tiny(au.eta, au.k, MicrofacetDistribution(type, 1e-4f, 1e-4f),
                                      constantTexture(1.0f));
        test::expectFiniteEverywhere(tiny, 33);
    }
}

}  // namespace
}  // namespace ears
