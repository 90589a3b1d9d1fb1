// Smooth and rough plastic (Mitsuba 3's formulas): closed-form values, lobe probabilities,
// sampling consistency, chi-square fit of the smooth parts, energy, reciprocity, the rough
// coating tables and the smooth limit.
#include <gtest/gtest.h>

#include <string>

#include "bsdf_test_helpers.h"
#include "scene/bsdfs/fresnel.h"
#include "scene/bsdfs/plastic.h"
#include "scene/bsdfs/rough_dielectric.h"
#include "scene/bsdfs/rough_plastic.h"

namespace ears {
namespace {

using test::constantTexture;
using test::directionDeg;

constexpr double kRejectP = 1e-4;
constexpr float kEta = 1.49f / 1.000277f;  // polypropylene in air, Mitsuba's default

TEST(BsdfPlastic, DiffuseTermIsMitsubasFormula) {
    const Rgb r(0.5f, 0.3f, 0.2f);
    const PlasticBsdf linear(kEta, constantTexture(r), constantTexture(1.0f), false);
    const PlasticBsdf nonlinear(kEta, constantTexture(r), constantTexture(1.0f), true);
    const float fdrInt = fresnelDiffuseReflectance(1.0f / kEta);
    EXPECT_GT(fdrInt, 0.55f);  // ~0.6 for eta 1.49: most light is trapped internally
    EXPECT_LT(fdrInt, 0.65f);
    const Vec3 wo = directionDeg(35, 0), wi = directionDeg(60, 120);
    const float fo = fresnelDielectric(wo.z, kEta).reflectance;
    const float fi = fresnelDielectric(wi.z, kEta).reflectance;
    const float common = (1 - fo) * (1 - fi) / (kEta * kEta) * wi.z / kPi;
    const Rgb a = linear.eval({}, wo, wi), b = nonlinear.eval({}, wo, wi);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a[c], r[c] / (1 - fdrInt) * common, 1e-6f);
        EXPECT_NEAR(b[c], r[c] / (1 - r[c] * fdrInt) * common, 1e-6f);
    }
    EXPECT_TRUE(linear.eval({}, directionDeg(100, 0), wi).isBlack());
    EXPECT_NEAR(linear.albedo({}).r, 1.0f, 1e-6f);  // clamp(0.5 + 1)
}

TEST(BsdfPlastic, SpecularLobeProbabilityAndWeight) {
    const PlasticBsdf bsdf(kEta, constantTexture(0.5f), constantTexture(1.0f), false);
    for (float theta : {0.0f, 60.0f, 85.0f}) {
        const Vec3 wo = directionDeg(theta, 10);
        const float f = fresnelDielectric(wo.z, kEta).reflectance;
        const float w = 1.0f / 1.5f;  // specular sampling weight s / (d + s)
        const float p = f * w / (f * w + (1 - f) * (1 - w));
        EXPECT_NEAR(bsdf.specularProbability(wo.z), p, 1e-6f);
        const auto s = bsdf.sample({}, wo, 0.5f * p, {0.5f, 0.5f});
        ASSERT_TRUE(s);
        EXPECT_TRUE(s->isDelta());
        EXPECT_NEAR(s->pdf, p, 1e-6f);
        EXPECT_NEAR(s->weight.r, f / p, 1e-5f);
        EXPECT_NEAR(s->wi.z, wo.z, 1e-6f);
        // The smooth part's pdf() carries the remaining probability.
        const auto d = bsdf.sample({}, wo, 0.5f * (1 + p), {0.3f, 0.6f});
        ASSERT_TRUE(d);
        EXPECT_FALSE(d->isDelta());
        EXPECT_NEAR(d->pdf, (1 - p) * d->wi.z / kPi, 1e-6f);
    }
}

TEST(BsdfPlastic, SamplingConsistencyAndChiSquare) {
    const PlasticBsdf bsdf(kEta, constantTexture(Rgb(0.5f, 0.3f, 0.2f)), constantTexture(1.0f),
                           false);
    uint64_t seed = 500;
    for (float theta : {0.0f, 45.0f, 87.0f}) {
        const Vec3 wo = directionDeg(theta, 10);
        EXPECT_GT(test::expectSampleConsistency(bsdf, wo, 20000, seed++), 1000);
        // The leftover cell holds the delta samples: it tests the specular probability.
        const auto r = test::chiSquareDirections(bsdf, wo, seed++, {10, 20, 2, 200000});
        EXPECT_GT(r.pValue, kRejectP) << "theta " << theta << ": " << r.message;
    }
}

TEST(BsdfPlastic, WhiteFurnaceConservesEnergy) {
    // With white diffuse and specular the model is energy conserving up to the accuracy of
    // the Fdr fits (1 - Fdr_ext = eta^2 (1 - Fdr_int) holds only approximately): ~1%.
    const PlasticBsdf bsdf(kEta, constantTexture(1.0f), constantTexture(1.0f), false);
    uint64_t seed = 520;
    for (float theta : {0.0f, 45.0f, 80.0f}) {
        const auto m = test::meanWeight(bsdf, directionDeg(theta, 0), 200000, seed++);
        EXPECT_NEAR(m.c[0].mean, 1.0, 4 * m.c[0].standardError + 0.01) << "theta " << theta;
    }
}

TEST(BsdfPlastic, ReciprocalAndFinite) {
    const PlasticBsdf bsdf(kEta, constantTexture(0.7f), constantTexture(1.0f), true);
    test::expectReciprocity(bsdf, 2000, 530, false);
    test::expectFiniteEverywhere(bsdf, 531);
}

struct RoughCase {
    MicrofacetType type;
    float alpha;
    float thetaDeg;
};

std::string describe(const RoughCase& c) {
    return std::string(c.type == MicrofacetType::GGX ? "ggx" : "beckmann") + " alpha " +
           std::to_string(c.alpha) + " theta " + std::to_string(c.thetaDeg);
}

const RoughCase kRoughCases[] = {
    {MicrofacetType::GGX, 0.05f, 30},     {MicrofacetType::GGX, 0.3f, 0},
    {MicrofacetType::GGX, 0.3f, 86},      {MicrofacetType::GGX, 0.8f, 50},
    {MicrofacetType::Beckmann, 0.1f, 40}, {MicrofacetType::Beckmann, 0.3f, 75},
};

RoughPlasticBsdf makeRough(const RoughCase& c, Rgb diffuse = Rgb(0.5f, 0.3f, 0.2f)) {
    return RoughPlasticBsdf(kEta, MicrofacetDistribution(c.type, c.alpha, c.alpha),
                            constantTexture(diffuse), constantTexture(1.0f), false);
}

TEST(BsdfRoughPlastic, CoatingTablesMatchSmoothLimit) {
    const RoughPlasticBsdf bsdf(kEta, MicrofacetDistribution(MicrofacetType::GGX, 1e-3f, 1e-3f),
                                constantTexture(0.5f), constantTexture(1.0f), false);
    for (float mu : {1.0f, 0.7f, 0.4f}) {
        EXPECT_NEAR(bsdf.externalTransmittance(mu), 1.0f - fresnelDielectric(mu, kEta).reflectance,
                    2e-3f)
            << "mu " << mu;
    }
    // Mitsuba's 64-node quadrature of 2 int R(mu) mu dmu against the Fdr fit.
    EXPECT_NEAR(bsdf.internalReflectance(), fresnelDiffuseReflectance(1.0f / kEta), 0.02f);
    // Rougher coatings transmit less at grazing angles (more masking), never more than 1.
    const RoughPlasticBsdf rough = makeRough({MicrofacetType::GGX, 0.5f, 0});
    for (float mu = 0; mu <= 1.0f; mu += 0.05f) {
        EXPECT_GE(rough.externalTransmittance(mu), 0.0f);
        EXPECT_LE(rough.externalTransmittance(mu), 1.0f);
    }
}

TEST(BsdfRoughPlastic, CoatingTablesMatchRoughDielectricEnergy) {
    // The tabulated transmittance is the refracted energy of the same rough interface, and
    // the internal reflectance the cosine-weighted reflected energy from inside: estimate
    // both by sampling RoughDielectricBsdf and compare (z-test plus table interpolation).
    uint64_t seed = 550;
    for (const RoughCase& c :
         {RoughCase{MicrofacetType::GGX, 0.8f, 0}, RoughCase{MicrofacetType::Beckmann, 0.3f, 0}}) {
        SCOPED_TRACE(describe(c));
        const MicrofacetDistribution distr(c.type, c.alpha, c.alpha);
        const RoughPlasticBsdf plastic(kEta, distr, constantTexture(0.5f), constantTexture(1.0f),
                                       false);
        const RoughDielectricBsdf coating(kEta, distr, constantTexture(1.0f),
                                          constantTexture(1.0f));
        for (float mu : {0.95f, 0.6f, 0.2f}) {
            const Vec3 wo(std::sqrt(1 - mu * mu), 0, mu);
            Pcg32 rng(seed++, 1);
            std::vector<double> t;
            for (int i = 0; i < 100000; ++i) {
                const auto s = coating.sample({}, wo, rng.nextFloat(), rng.next2D());
                t.push_back(s && (s->lobe & kLobeTransmission) ? s->weight.r * s->eta * s->eta
                                                               : 0.0);
            }
            const auto m = test::meanAndError(t);
            EXPECT_NEAR(plastic.externalTransmittance(mu), m.mean, 4 * m.standardError + 3e-3)
                << "mu " << mu;
        }
        // Internal: cosine-weighted hemisphere average of the reflected energy from inside.
        Pcg32 rng(seed++, 2);
        std::vector<double> r;
        for (int i = 0; i < 200000; ++i) {
            Vec3 w = squareToCosineHemisphere(rng.next2D());
            w.z = -w.z;
            const auto s = coating.sample({}, w, rng.nextFloat(), rng.next2D());
            r.push_back(s && (s->lobe & kLobeReflection) ? s->weight.r : 0.0);
        }
        const auto m = test::meanAndError(r);
        // Mitsuba's 64-node rule for this integral is accurate to about 1%.
        EXPECT_NEAR(plastic.internalReflectance(), m.mean, 4 * m.standardError + 0.01 * m.mean);
    }
}

TEST(BsdfRoughPlastic, SampleMatchesEvalAndPdf) {
    uint64_t seed = 600;
    for (const RoughCase& c : kRoughCases) {
        SCOPED_TRACE(describe(c));
        EXPECT_GT(
            test::expectSampleConsistency(makeRough(c), directionDeg(c.thetaDeg, 5), 20000, seed++),
            10000);
    }
}

TEST(BsdfRoughPlastic, ChiSquareAgainstPdf) {
    uint64_t seed = 700;
    for (const RoughCase& c : kRoughCases) {
        const test::ChiSquareSetup setup = c.alpha < 0.1f ? test::ChiSquareSetup{36, 72, 2, 300000}
                                                          : test::ChiSquareSetup{18, 36, 2, 200000};
        const auto r =
            test::chiSquareDirections(makeRough(c), directionDeg(c.thetaDeg, 5), seed++, setup);
        EXPECT_GT(r.pValue, kRejectP) << describe(c) << ": " << r.message;
    }
}

TEST(BsdfRoughPlastic, WhiteFurnaceNeverCreatesEnergy) {
    uint64_t seed = 800;
    for (const RoughCase& c : kRoughCases) {
        const auto m =
            test::meanWeight(makeRough(c, Rgb(1.0f)), directionDeg(c.thetaDeg, 5), 100000, seed++);
        // Slack as for smooth plastic: the internal-scattering normalisation is approximate.
        EXPECT_LE(m.c[0].mean, 1.0 + 4 * m.c[0].standardError + 0.01) << describe(c);
        // Very rough coatings lose much to masking in this single-scattering model.
        EXPECT_GT(m.c[0].mean, c.alpha < 0.5f ? 0.6 : 0.3) << describe(c);
    }
}

TEST(BsdfRoughPlastic, NearlySmoothDiffusePartMatchesPlastic) {
    const Rgb r(0.5f, 0.3f, 0.2f);
    const RoughPlasticBsdf rough(kEta,
                                 MicrofacetDistribution(MicrofacetType::Beckmann, 1e-3f, 1e-3f),
                                 constantTexture(r), constantTexture(1.0f), false);
    const PlasticBsdf smooth(kEta, constantTexture(r), constantTexture(1.0f), false);
    // Away from the mirror direction only the diffuse parts remain; they differ only by
    // the internal-reflectance estimate (quadrature vs fit), about 1%.
    const Vec3 wo = directionDeg(30, 0), wi = directionDeg(50, 90);
    const Rgb a = rough.eval({}, wo, wi), b = smooth.eval({}, wo, wi);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 0.03f * b[c]);
}

TEST(BsdfRoughPlastic, ReciprocalAndFinite) {
    for (const RoughCase& c : kRoughCases) {
        SCOPED_TRACE(describe(c));
        const RoughPlasticBsdf bsdf = makeRough(c);
        test::expectReciprocity(bsdf, 2000, 900, false);
        test::expectFiniteEverywhere(bsdf, 901);
    }
    const RoughPlasticBsdf tiny = makeRough({MicrofacetType::GGX, 1e-4f, 0});
    test::expectFiniteEverywhere(tiny, 902);
}

}  // namespace
}  // namespace ears
