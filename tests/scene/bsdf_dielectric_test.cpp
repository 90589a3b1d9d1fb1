// Smooth and thin dielectrics: Fresnel values, Snell's law, discrete lobe probabilities,
// energy conservation with the radiance eta^2 scaling, total internal reflection.
#include <gtest/gtest.h>

#include <cmath>

#include "bsdf_test_helpers.h"
#include "scene/bsdfs/dielectric.h"
#include "scene/bsdfs/fresnel.h"
#include "scene/bsdfs/ior_tables.h"
#include "scene/bsdfs/thin_dielectric.h"

namespace ears {
namespace {

using test::constantTexture;
using test::directionDeg;

constexpr float kEta = 1.5046f / 1.000277f;  // bk7 in air, Mitsuba's default

TEST(BsdfFresnel, DielectricLimitsAndSymmetry) {
    const float f0 = sqr((kEta - 1) / (kEta + 1));
    EXPECT_NEAR(fresnelDielectric(1.0f, kEta).reflectance, f0, 1e-6f);
    EXPECT_NEAR(fresnelDielectric(-1.0f, kEta).reflectance, f0, 1e-6f);
    EXPECT_NEAR(fresnelDielectric(1e-7f, kEta).reflectance, 1.0f, 1e-4f);
    // Beyond the critical angle from inside: total internal reflection.
    const float cosCritical = std::sqrt(1.0f - 1.0f / (kEta * kEta));
    EXPECT_EQ(fresnelDielectric(-(cosCritical - 0.01f), kEta).reflectance, 1.0f);
    EXPECT_LT(fresnelDielectric(-(cosCritical + 0.01f), kEta).reflectance, 1.0f);
    // Reflectance is the same from both sides for a ray pair related by Snell's law.
    const float cosOut = std::cos(0.7f);
    const DielectricFresnel out = fresnelDielectric(cosOut, kEta);
    EXPECT_NEAR(fresnelDielectric(out.cosThetaT, kEta).reflectance, out.reflectance, 1e-5f);
    EXPECT_EQ(fresnelDielectric(0.5f, 1.0f).reflectance, 0.0f);
}

TEST(BsdfFresnel, DiffuseReflectanceFitsMatchQuadrature) {
    // Fdr = 2 * integral of F(cos) cos dcos; the fits Mitsuba uses are within ~1%.
    for (float eta : {1.33f, 1.49f, 2.0f, 1.0f / 1.33f, 1.0f / 1.49f}) {
        double sum = 0;
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            const double mu = (i + 0.5) / n;
            sum += fresnelDielectric(static_cast<float>(mu), eta).reflectance * mu;
        }
        const double fdr = 2 * sum / n;
        EXPECT_NEAR(fresnelDiffuseReflectance(eta), fdr, 0.01 * fdr + 1e-3) << "eta " << eta;
    }
}

TEST(BsdfDielectric, DirectionsFollowReflectionAndSnell) {
    const DielectricBsdf bsdf(kEta, constantTexture(1.0f), constantTexture(1.0f));
    for (float theta : {0.0f, 30.0f, 60.0f, 150.0f, 170.0f}) {
        const Vec3 wo = directionDeg(theta, 40);
        const float f = fresnelDielectric(wo.z, kEta).reflectance;
        const auto r = bsdf.sample({}, wo, 0.5f * f, {0.5f, 0.5f});
        ASSERT_TRUE(r);
        EXPECT_EQ(r->lobe, kLobeDelta | kLobeReflection);
        EXPECT_NEAR(r->wi.z, wo.z, 1e-6f);
        EXPECT_NEAR(r->wi.x, -wo.x, 1e-6f);
        EXPECT_NEAR(r->pdf, f, 1e-6f);
        EXPECT_NEAR(r->weight.r, 1.0f, 1e-6f);

        const auto t = bsdf.sample({}, wo, 0.5f * (1 + f), {0.5f, 0.5f});
        ASSERT_TRUE(t);
        EXPECT_EQ(t->lobe, kLobeDelta | kLobeTransmission);
        EXPECT_LT(t->wi.z * wo.z, 0.0f);
        const float etaI = wo.z > 0 ? 1.0f : kEta, etaT = wo.z > 0 ? kEta : 1.0f;
        const float sinI = std::sqrt(1 - wo.z * wo.z), sinT = std::sqrt(1 - t->wi.z * t->wi.z);
        EXPECT_NEAR(etaI * sinI, etaT * sinT, 1e-5f);
        EXPECT_NEAR(t->eta, etaT / etaI, 1e-6f);
        EXPECT_NEAR(t->pdf, 1 - f, 1e-6f);
        // Radiance is scaled by (eta_i / eta_t)^2 on refraction.
        EXPECT_NEAR(t->weight.r, sqr(etaI / etaT), 1e-5f);
        EXPECT_NEAR(length(t->wi), 1.0f, 1e-5f);
        EXPECT_LT(std::fabs(t->wi.x * wo.y - t->wi.y * wo.x), 1e-6f) << "leaves the plane";
    }
}

TEST(BsdfDielectric, LobeFrequenciesMatchFresnelAndEnergyIsConserved) {
    const DielectricBsdf bsdf(kEta, constantTexture(1.0f), constantTexture(1.0f));
    uint64_t seed = 40;
    for (float theta : {0.0f, 50.0f, 85.0f, 160.0f}) {
        const Vec3 wo = directionDeg(theta, 0);
        const double f = fresnelDielectric(wo.z, kEta).reflectance;
        Pcg32 rng(seed++, 3);
        const int n = 200000;
        int reflected = 0;
        for (int i = 0; i < n; ++i) {
            const auto s = bsdf.sample({}, wo, rng.nextFloat(), rng.next2D());
            ASSERT_TRUE(s);
            if (s->lobe & kLobeReflection) ++reflected;
        }
        const double z = (reflected - n * f) / std::sqrt(n * f * (1 - f));
        EXPECT_GT(test::twoSidedNormalP(z), 1e-4) << "theta " << theta << " z " << z;
        const auto m = test::meanWeight(bsdf, wo, 100000, seed++, true);
        EXPECT_NEAR(m.c[1].mean, 1.0, 1e-5) << "energy (eta^2-weighted) at theta " << theta;
    }
}

TEST(BsdfDielectric, TotalInternalReflectionFromInside) {
    const DielectricBsdf bsdf(kEta, constantTexture(1.0f), constantTexture(1.0f));
    const Vec3 wo = directionDeg(180 - 60, 0);  // 60 degrees inside, beyond ~41.6 degrees
    for (float uLobe : {0.0f, 0.5f, 0.999f}) {
        const auto s = bsdf.sample({}, wo, uLobe, {0.5f, 0.5f});
        ASSERT_TRUE(s);
        EXPECT_TRUE(s->lobe & kLobeReflection);
        EXPECT_EQ(s->pdf, 1.0f);
        EXPECT_EQ(s->weight.r, 1.0f);
    }
    test::expectFiniteEverywhere(bsdf, 41);
    EXPECT_TRUE(bsdf.eval({}, wo, directionDeg(60, 0)).isBlack());
    EXPECT_EQ(bsdf.pdf({}, wo, directionDeg(60, 0)), 0.0f);
}

TEST(BsdfDielectric, AlbedoAndNamedIors) {
    const DielectricBsdf bsdf(kEta, constantTexture(0.3f), constantTexture(0.5f));
    EXPECT_NEAR(bsdf.albedo({}).r, 0.8f, 1e-6f);
    EXPECT_EQ(*lookupDielectricIor("bk7"), 1.5046f);
    EXPECT_EQ(*lookupDielectricIor("Water"), 1.333f);
    EXPECT_EQ(*lookupDielectricIor("glass"), 1.5046f);
    EXPECT_EQ(*lookupDielectricIor("air"), 1.000277f);
    EXPECT_EQ(*lookupDielectricIor("polypropylene"), 1.49f);
    EXPECT_EQ(*lookupDielectricIor("diamond"), 2.419f);
    EXPECT_FALSE(lookupDielectricIor("kryptonite"));
}

TEST(BsdfThinDielectric, SlabReflectanceSumsInternalBounces) {
    const float eta = 1.333f / 1.000277f;
    const ThinDielectricBsdf bsdf(eta, constantTexture(1.0f), constantTexture(1.0f));
    for (float theta : {0.0f, 45.0f, 80.0f, 135.0f}) {
        const Vec3 wo = directionDeg(theta, 10);
        const float r = fresnelDielectric(std::fabs(wo.z), eta).reflectance;
        const float t = 1 - r;
        EXPECT_NEAR(bsdf.slabReflectance(wo.z), r + t * t * r / (1 - r * r), 1e-6f);
        const auto refl = bsdf.sample({}, wo, 0.0f, {0.5f, 0.5f});
        const auto trans = bsdf.sample({}, wo, 0.999f, {0.5f, 0.5f});
        ASSERT_TRUE(refl && trans);
        EXPECT_NEAR(refl->wi.z, wo.z, 1e-6f);
        EXPECT_EQ(trans->wi, -wo);  // no bending
        EXPECT_EQ(trans->eta, 1.0f);
        EXPECT_NEAR(refl->pdf + trans->pdf, 1.0f, 1e-6f);
        EXPECT_EQ(refl->weight.r, 1.0f);
        EXPECT_EQ(trans->weight.r, 1.0f);  // no radiance scaling: same medium on both sides
    }
}

TEST(BsdfThinDielectric, LobeFrequenciesMatchSlabReflectance) {
    const ThinDielectricBsdf bsdf(1.5f, constantTexture(1.0f), constantTexture(1.0f));
    const Vec3 wo = directionDeg(70, 0);
    const double r = bsdf.slabReflectance(wo.z);
    Pcg32 rng(50, 1);
    const int n = 200000;
    int reflected = 0;
    for (int i = 0; i < n; ++i) {
        const auto s = bsdf.sample({}, wo, rng.nextFloat(), rng.next2D());
        ASSERT_TRUE(s);
        if (s->lobe & kLobeReflection) ++reflected;
    }
    const double z = (reflected - n * r) / std::sqrt(n * r * (1 - r));
    EXPECT_GT(test::twoSidedNormalP(z), 1e-4) << "z " << z;
    const auto m = test::meanWeight(bsdf, wo, 50000, 51);
    EXPECT_NEAR(m.c[0].mean, 1.0, 1e-6);
    test::expectFiniteEverywhere(bsdf, 52);
}

}  // namespace
}  // namespace ears
