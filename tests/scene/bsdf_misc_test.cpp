// The null and twosided BSDFs, and the microfacet distributions on their own:
// normalisation of D and of the visible-normal density, sampler against pdf.
#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <string>

#include "bsdf_test_helpers.h"
#include "scene/bsdfs/blend.h"
#include "scene/bsdfs/dielectric.h"
#include "scene/bsdfs/diffuse.h"
#include "scene/bsdfs/mask.h"
#include "scene/bsdfs/microfacet.h"
#include "scene/bsdfs/null_bsdf.h"
#include "scene/bsdfs/plastic.h"
#include "scene/bsdfs/rough_conductor.h"
#include "scene/bsdfs/two_sided.h"

namespace ears {
namespace {

using test::constantTexture;
using test::directionDeg;

constexpr double kRejectP = 1e-4;

TEST(BsdfNull, IsAnIndexMatchedPassThrough) {
    const NullBsdf bsdf;
    EXPECT_TRUE(bsdf.isNull());
    EXPECT_FALSE(bsdf.hasSmoothComponent());
    for (const Vec3& wo : {directionDeg(30, 40), directionDeg(170, 10)}) {
        const auto s = bsdf.sample({}, wo, 0.7f, {0.2f, 0.9f});
        ASSERT_TRUE(s);
        EXPECT_EQ(s->wi, -wo);
        EXPECT_EQ(s->weight, Rgb(1.0f));
        EXPECT_EQ(s->pdf, 1.0f);
        EXPECT_EQ(s->eta, 1.0f);
        EXPECT_TRUE(s->isDelta());
        EXPECT_TRUE(s->lobe & kLobeNull);
        EXPECT_TRUE(bsdf.eval({}, wo, -wo).isBlack());
        EXPECT_EQ(bsdf.pdf({}, wo, -wo), 0.0f);
    }
}

TEST(BsdfTwoSided, BackSideMirrorsToTheFrontModel) {
    const auto front = std::make_shared<DiffuseBsdf>(constantTexture(Rgb(0.8f, 0.2f, 0.1f)));
    const auto back = std::make_shared<DiffuseBsdf>(constantTexture(Rgb(0.1f, 0.3f, 0.9f)));
    const TwoSidedBsdf same(front);
    const TwoSidedBsdf both(front, back);
    EXPECT_FALSE(same.isNull());
    EXPECT_EQ(same.lobes(), kLobeDiffuse | kLobeReflection);
    const Vec3 up = directionDeg(30, 0), upWi = directionDeg(50, 100);
    const Vec3 down = directionDeg(150, 0), downWi = directionDeg(130, 100);
    EXPECT_NEAR(same.eval({}, down, downWi).r, front->eval({}, up, upWi).r, 1e-7f);
    EXPECT_NEAR(both.eval({}, down, downWi).b, back->eval({}, up, upWi).b, 1e-7f);
    EXPECT_NEAR(both.eval({}, up, upWi).b, front->eval({}, up, upWi).b, 1e-7f);
    // Light does not pass through: opposite hemispheres give nothing.
    EXPECT_TRUE(both.eval({}, down, upWi).isBlack());
    EXPECT_EQ(both.pdf({}, down, upWi), 0.0f);
    const auto s = both.sample({}, down, 0.5f, {0.3f, 0.7f});
    ASSERT_TRUE(s);
    EXPECT_LT(s->wi.z, 0.0f);
    EXPECT_NEAR(s->weight.b, 0.9f, 1e-6f);
    // Either side may be seen: the larger albedo per channel, for classic RR's survival.
    EXPECT_EQ(both.albedo({}), Rgb(0.8f, 0.3f, 0.9f));
    EXPECT_EQ(same.albedo({}), front->albedo({}));
    // A black front must not make a white back's paths die under classic RR.
    const TwoSidedBsdf blackFront(std::make_shared<DiffuseBsdf>(constantTexture(Rgb(0.0f))), back);
    EXPECT_EQ(blackFront.albedo({}), back->albedo({}));
}

TEST(BsdfTwoSided, SamplingFromBelowIsConsistent) {
    const auto plastic =
        std::make_shared<PlasticBsdf>(1.49f, constantTexture(0.5f), constantTexture(1.0f), false);
    const auto metal = std::make_shared<RoughConductorBsdf>(
        Rgb(0.0f), Rgb(1.0f), MicrofacetDistribution(MicrofacetType::GGX, 0.3f, 0.3f),
        constantTexture(1.0f));
    const TwoSidedBsdf bsdf(plastic, metal);
    uint64_t seed = 1000;
    for (float theta : {20.0f, 160.0f, 120.0f}) {
        const Vec3 wo = directionDeg(theta, 30);
        EXPECT_GT(test::expectSampleConsistency(bsdf, wo, 10000, seed++), 1000);
        const auto r = test::chiSquareDirections(bsdf, wo, seed++, {18, 36, 2, 200000});
        EXPECT_GT(r.pValue, kRejectP) << "theta " << theta << ": " << r.message;
    }
    test::expectReciprocity(bsdf, 2000, seed++, true);
    test::expectFiniteEverywhere(bsdf, seed++);
}

TEST(BsdfBlend, MixesComponentsConsistently) {
    const auto diffuse = std::make_shared<DiffuseBsdf>(constantTexture(Rgb(0.8f, 0.5f, 0.2f)));
    const auto metal = std::make_shared<RoughConductorBsdf>(
        Rgb(0.0f), Rgb(1.0f), MicrofacetDistribution(MicrofacetType::GGX, 0.2f, 0.2f),
        constantTexture(1.0f));
    const auto glass =
        std::make_shared<DielectricBsdf>(1.5f, constantTexture(1.0f), constantTexture(1.0f));
    const BlendBsdf smooth(constantTexture(0.3f), diffuse, metal);
    const BlendBsdf withDelta(constantTexture(0.6f), diffuse, glass);
    const Vec3 wo = directionDeg(40, 0), wi = directionDeg(30, 170);
    EXPECT_NEAR(smooth.eval({}, wo, wi).r,
                0.7f * diffuse->eval({}, wo, wi).r + 0.3f * metal->eval({}, wo, wi).r, 1e-6f);
    EXPECT_NEAR(smooth.pdf({}, wo, wi),
                0.7f * diffuse->pdf({}, wo, wi) + 0.3f * metal->pdf({}, wo, wi), 1e-6f);
    uint64_t seed = 1200;
    for (const Bsdf* bsdf :
         {static_cast<const Bsdf*>(&smooth), static_cast<const Bsdf*>(&withDelta)}) {
        EXPECT_GT(test::expectSampleConsistency(*bsdf, wo, 10000, seed++), 2000);
        const auto r = test::chiSquareDirections(*bsdf, wo, seed++, {18, 36, 2, 200000});
        EXPECT_GT(r.pValue, kRejectP) << r.message;
    }
    // Delta samples carry the blend's selection probability: 0.6 * F for reflection.
    const float f = 0.04f;  // ((1.5 - 1) / (1.5 + 1))^2 at normal incidence
    const auto s = withDelta.sample({}, Vec3(0, 0, 1), 0.6f * 0.5f * f, {0.5f, 0.5f});
    ASSERT_TRUE(s && s->isDelta());
    EXPECT_NEAR(s->pdf, 0.6f * f, 1e-6f);
    EXPECT_NEAR(s->weight.r, 1.0f, 1e-6f);
}

TEST(BsdfMask, PassesThroughWithProbabilityOneMinusOpacity) {
    const auto diffuse = std::make_shared<DiffuseBsdf>(constantTexture(0.5f));
    const MaskBsdf bsdf(constantTexture(0.3f), diffuse);
    EXPECT_FALSE(bsdf.isNull());
    EXPECT_TRUE(bsdf.lobes() & kLobeNull);
    const Vec3 wo = directionDeg(20, 0);
    EXPECT_NEAR(bsdf.eval({}, wo, wo).r, 0.3f * diffuse->eval({}, wo, wo).r, 1e-7f);
    Pcg32 rng(1300, 1);
    const int n = 100000;
    int passed = 0;
    for (int i = 0; i < n; ++i) {
        const auto s = bsdf.sample({}, wo, rng.nextFloat(), rng.next2D());
        ASSERT_TRUE(s);
        if (s->lobe & kLobeNull) {
            ++passed;
            EXPECT_EQ(s->wi, -wo);
            EXPECT_EQ(s->weight, Rgb(1.0f));
        }
    }
    const double z = (passed - 0.7 * n) / std::sqrt(n * 0.7 * 0.3);
    EXPECT_GT(test::twoSidedNormalP(z), 1e-4) << "z " << z;
    EXPECT_GT(test::expectSampleConsistency(bsdf, wo, 10000, 1301), 2000);
    const auto r = test::chiSquareDirections(bsdf, wo, 1302, {10, 20, 2, 200000});
    EXPECT_GT(r.pValue, kRejectP) << r.message;
}

struct DistrCase {
    MicrofacetType type;
    float alphaU, alphaV;
};

std::string describe(const DistrCase& c) {
    return std::string(c.type == MicrofacetType::GGX ? "ggx" : "beckmann") + " (" +
           std::to_string(c.alphaU) + ", " + std::to_string(c.alphaV) + ")";
}

// Integral over the hemisphere by a (cos theta, phi) midpoint rule, refined towards the
// pole where sharp distributions live.
template <typename F>
double hemisphereIntegral(F f) {
    double sum = 0;
    const int nPhi = 256;
    // Substitute cos theta = 1 - s^4 to crowd nodes near the pole.
    const int nS = 2048;
    for (int i = 0; i < nS; ++i) {
        const double s = (i + 0.5) / nS;
        const double z = 1 - s * s * s * s, dz = 4 * s * s * s / nS;
        const double r = std::sqrt(std::max(0.0, 1 - z * z));
        for (int j = 0; j < nPhi; ++j) {
            const double phi = 2 * std::numbers::pi * (j + 0.5) / nPhi;
            const Vec3 m(static_cast<float>(r * std::cos(phi)),
                         static_cast<float>(r * std::sin(phi)), static_cast<float>(z));
            sum += f(m) * dz * (2 * std::numbers::pi / nPhi);
        }
    }
    return sum;
}

const DistrCase kDistrCases[] = {
    {MicrofacetType::GGX, 0.05f, 0.05f},    {MicrofacetType::GGX, 0.5f, 0.5f},
    {MicrofacetType::GGX, 0.2f, 0.7f},      {MicrofacetType::Beckmann, 0.05f, 0.05f},
    {MicrofacetType::Beckmann, 0.5f, 0.5f}, {MicrofacetType::Beckmann, 0.6f, 0.15f},
};

TEST(Microfacet, ProjectedAreaAndVisibleNormalsAreNormalised) {
    for (const DistrCase& c : kDistrCases) {
        SCOPED_TRACE(describe(c));
        const MicrofacetDistribution d(c.type, c.alphaU, c.alphaV);
        // int D(m) cos(theta_m) dm = 1.
        EXPECT_NEAR(hemisphereIntegral([&](const Vec3& m) { return d.D(m) * m.z; }), 1.0, 2e-3);
        // int G1(w, m) max(0, w.m) D(m) dm = cos(theta_w) (Heitz 2014, eq. 2): only true
        // for the exact Smith term, so Beckmann's rational fit gets a looser bound.
        const double tol = c.type == MicrofacetType::GGX ? 2e-3 : 6e-3;
        for (float theta : {0.0f, 45.0f, 80.0f}) {
            const Vec3 w = directionDeg(theta, 30);
            const double visible = hemisphereIntegral(
                [&](const Vec3& m) { return d.G1(w, m) * std::max(0.0f, dot(w, m)) * d.D(m); });
            EXPECT_NEAR(visible / w.z, 1.0, tol) << "theta " << theta;
        }
    }
}

TEST(Microfacet, SampledNormalsFollowPdf) {
    uint64_t seed = 1100;
    for (const DistrCase& c : kDistrCases) {
        for (bool visible : {true, false}) {
            const MicrofacetDistribution d(c.type, c.alphaU, c.alphaV, visible);
            const Vec3 w = directionDeg(60, 20);
            // Histogram of m over (cos theta_m in [0,1]) x phi, against pdf integrated by
            // midpoints on a fine sub-grid, with cos theta mapped as 1 - s^2 (pole-dense).
            const int nS = 20, nP = 20, sub = 16, n = 200000;
            std::vector<double> obs(nS * nP, 0), expct(nS * nP, 0);
            Pcg32 rng(seed++, 3);
            for (int i = 0; i < n; ++i) {
                const Vec3 m = d.sample(w, rng.next2D());
                const double s = std::sqrt(std::max(0.0, 1.0 - m.z));
                double phi = std::atan2(m.y, m.x);
                if (phi < 0) phi += 2 * std::numbers::pi;
                obs[std::min(nS - 1, int(s * nS)) * nP +
                    std::min(nP - 1, int(phi / (2 * std::numbers::pi) * nP))]++;
            }
            for (int a = 0; a < nS * sub; ++a) {
                const double s = (a + 0.5) / (nS * sub);
                const double z = 1 - s * s, dz = 2 * s / (nS * sub);
                const double r = std::sqrt(std::max(0.0, 1 - z * z));
                for (int b = 0; b < nP * sub; ++b) {
                    const double phi = 2 * std::numbers::pi * (b + 0.5) / (nP * sub);
                    const Vec3 m(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
                    expct[(a / sub) * nP + b / sub] +=
                        d.pdf(w, m) * dz * 2 * std::numbers::pi / (nP * sub) * n;
                }
            }
            const auto r = test::chiSquareTest(obs, expct);
            EXPECT_GT(r.pValue, kRejectP)
                << describe(c) << (visible ? " visible" : " D cos") << ": " << r.message;
        }
    }
}

TEST(Microfacet, ParsesDistributionNames) {
    MicrofacetType t = MicrofacetType::Beckmann;
    EXPECT_TRUE(parseMicrofacetType("GGX", &t));
    EXPECT_EQ(t, MicrofacetType::GGX);
    EXPECT_TRUE(parseMicrofacetType("beckmann", &t));
    EXPECT_EQ(t, MicrofacetType::Beckmann);
    EXPECT_FALSE(parseMicrofacetType("phong", &t));
    // Alpha is clamped away from zero.
    EXPECT_EQ(MicrofacetDistribution(MicrofacetType::GGX, 0.0f, 0.0f).alphaU(), 1e-4f);
}

}  // namespace
}  // namespace ears
