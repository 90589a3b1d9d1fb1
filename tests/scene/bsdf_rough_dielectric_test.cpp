// Rough dielectric: sampling consistency, chi-square fit over the whole sphere (reflection
// and refraction, from outside and inside, GGX and Beckmann), energy with the radiance
// eta^2 scaling, generalized reciprocity, finiteness.
#include <gtest/gtest.h>

#include <string>

#include "bsdf_test_helpers.h"
#include "scene/bsdfs/fresnel.h"
#include "scene/bsdfs/rough_dielectric.h"

namespace ears {
namespace {

using test::constantTexture;
using test::directionDeg;

constexpr double kRejectP = 1e-4;
constexpr float kEta = 1.5046f / 1.000277f;

struct Case {
    MicrofacetType type;
    float alphaU, alphaV;
    float thetaDeg;  // > 90: wo inside the interior medium
};

std::string describe(const Case& c) {
    return std::string(c.type == MicrofacetType::GGX ? "ggx" : "beckmann") + " alpha (" +
           std::to_string(c.alphaU) + ", " + std::to_string(c.alphaV) + ") theta " +
           std::to_string(c.thetaDeg);
}

const Case kCases[] = {
    {MicrofacetType::GGX, 0.05f, 0.05f, 0},       {MicrofacetType::GGX, 0.05f, 0.05f, 140},
    {MicrofacetType::GGX, 0.3f, 0.3f, 45},        {MicrofacetType::GGX, 0.3f, 0.3f, 88},
    {MicrofacetType::GGX, 0.3f, 0.3f, 125},       {MicrofacetType::GGX, 0.8f, 0.8f, 60},
    {MicrofacetType::GGX, 0.8f, 0.8f, 170},       {MicrofacetType::GGX, 0.1f, 0.4f, 30},
    {MicrofacetType::Beckmann, 0.05f, 0.05f, 30}, {MicrofacetType::Beckmann, 0.3f, 0.3f, 150},
    {MicrofacetType::Beckmann, 0.8f, 0.8f, 80},   {MicrofacetType::Beckmann, 0.4f, 0.1f, 120},
};

RoughDielectricBsdf make(const Case& c) {
    return RoughDielectricBsdf(kEta, MicrofacetDistribution(c.type, c.alphaU, c.alphaV),
                               constantTexture(1.0f), constantTexture(1.0f));
}

TEST(BsdfRoughDielectric, SampleMatchesEvalAndPdf) {
    for (const Case& c : kCases) {
        SCOPED_TRACE(describe(c));
        EXPECT_GT(test::expectSampleConsistency(make(c), directionDeg(c.thetaDeg, 25), 20000, 61),
                  5000);
    }
}

TEST(BsdfRoughDielectric, ChiSquareAgainstPdf) {
    uint64_t seed = 300;
    for (const Case& c : kCases) {
        const test::ChiSquareSetup setup = std::min(c.alphaU, c.alphaV) < 0.1f
                                               ? test::ChiSquareSetup{36, 72, 2, 300000}
                                               : test::ChiSquareSetup{18, 36, 2, 200000};
        const auto r =
            test::chiSquareDirections(make(c), directionDeg(c.thetaDeg, 25), seed++, setup);
        EXPECT_GT(r.pValue, kRejectP) << describe(c) << ": " << r.message;
    }
}

TEST(BsdfRoughDielectric, EnergyIsNotCreated) {
    uint64_t seed = 400;
    for (const Case& c : kCases) {
        const auto m =
            test::meanWeight(make(c), directionDeg(c.thetaDeg, 25), 100000, seed++, true);
        EXPECT_LE(m.c[0].mean, 1.0 + 4 * m.c[0].standardError) << describe(c);
        EXPECT_GT(m.c[0].mean, 0.5) << describe(c);
    }
}

TEST(BsdfRoughDielectric, SmoothLimitMatchesFresnelSplit) {
    // Nearly smooth: reflection/refraction frequencies approach the smooth Fresnel split.
    const RoughDielectricBsdf bsdf(kEta, MicrofacetDistribution(MicrofacetType::GGX, 1e-3f, 1e-3f),
                                   constantTexture(1.0f), constantTexture(1.0f));
    const Vec3 wo = directionDeg(50, 0);
    const double f = fresnelDielectric(wo.z, kEta).reflectance;
    Pcg32 rng(70, 1);
    const int n = 100000;
    int reflected = 0, total = 0;
    for (int i = 0; i < n; ++i) {
        const auto s = bsdf.sample({}, wo, rng.nextFloat(), rng.next2D());
        if (!s) continue;
        ++total;
        if (s->lobe & kLobeReflection) ++reflected;
    }
    EXPECT_GT(total, n * 0.99);
    const double z = (reflected - total * f) / std::sqrt(total * f * (1 - f));
    // The Fresnel term varies slightly over the microfacets, hence a loose z bound.
    EXPECT_LT(std::fabs(z), 6) << "reflected " << reflected << " of " << total << ", F " << f;
}

TEST(BsdfRoughDielectric, ReciprocityOfReflectionAndRefraction) {
    for (const Case& c : kCases) {
        if (c.alphaU < 0.3f) continue;
        SCOPED_TRACE(describe(c));
        const RoughDielectricBsdf bsdf = make(c);
        test::expectReciprocity(bsdf, 2000, 81, true);
        // Radiance BTDFs obey f(a->b) / eta_b^2 = f(b->a) / eta_a^2 (Veach 1997, eq. 5.14):
        // with a outside (eta 1) and b inside (eta kEta), f(b, a) = kEta^2 f(a, b).
        Pcg32 rng(82, 1);
        int checked = 0;
        for (int i = 0; i < 20000; ++i) {
            Vec3 a = squareToUniformSphere(rng.next2D()), b = squareToUniformSphere(rng.next2D());
            a.z = std::fabs(a.z);
            b.z = -std::fabs(b.z);
            if (a.z < 1e-2f || b.z > -1e-2f) continue;
            const float fab = bsdf.eval({}, a, b).r / std::fabs(b.z);
            const float fba = bsdf.eval({}, b, a).r / std::fabs(a.z);
            if (fab == 0 && fba == 0) continue;
            // Next to the critical angle 1 - F is infinitely steep, so float round-off in
            // the half-vector dominates: such pairs say nothing about reciprocity.
            const Vec3 m = normalize(a + b * kEta);
            if (fresnelDielectric(dot(a, m), kEta).reflectance > 0.9f) continue;
            ++checked;
            EXPECT_TRUE(test::relativelyClose(fba, kEta * kEta * fab, 2e-3))
                << fba << " vs " << kEta * kEta * fab;
        }
        EXPECT_GT(checked, 100);
    }
}

TEST(BsdfRoughDielectric, FiniteForExtremeInputs) {
    for (const Case& c : kCases) {
        SCOPED_TRACE(describe(c));
        test::expectFiniteEverywhere(make(c), 91);
    }
    for (MicrofacetType type : {MicrofacetType::GGX, MicrofacetType::Beckmann}) {
        const RoughDielectricBsdf tiny(kEta, MicrofacetDistribution(type, 1e-4f, 1e-4f),
                                       constantTexture(1.0f), constantTexture(1.0f));
        test::expectFiniteEverywhere(tiny, 92);
    }
}

}  // namespace
}  // namespace ears
