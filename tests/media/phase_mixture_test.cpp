// Rayleigh, tabulated and blended phase functions (Mitsuba 3's rayleigh, tabphase and
// blendphase): normalisation, the documented shapes, pdf == eval for sampled directions,
// and a chi-square test of sampled scattering cosines and azimuths against bin
// probabilities integrated from eval() (not from the sampler's inverse CDF).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/frame.h"
#include "core/rng.h"
#include "core/warp.h"
#include "media/blend_phase.h"
#include "media/phase_function.h"
#include "media/rayleigh_phase.h"
#include "media/tabulated_phase.h"
#include "support/statistics.h"

namespace ears {
namespace {

const double kPiD = 3.14159265358979323846;
const Vec3 kWo = normalize(Vec3(0.3f, -0.5f, 0.8f));

// A unit direction wi whose scattering cosine dot(-wi, wo) is mu.
Vec3 directionAt(const Vec3& wo, double mu, double phi) {
    const double s = std::sqrt(std::max(0.0, 1 - mu * mu));
    return Frame::fromNormal(-wo).toWorld(
        Vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(mu)));
}

// 2 pi * integral of eval over mu in [a, b] (midpoint rule; eval is smooth within a bin
// for the functions tested here).
double binProbability(const PhaseFunction& p, double a, double b) {
    const int n = 400;
    double sum = 0;
    for (int i = 0; i < n; ++i)
        sum += p.eval(kWo, directionAt(kWo, a + (i + 0.5) * (b - a) / n, 0.7));
    return 2 * kPiD * sum * (b - a) / n;
}

struct Case {
    std::string label;
    std::shared_ptr<const PhaseFunction> phase;
};

std::vector<Case> cases() {
    return {
        {"rayleigh", std::make_shared<RayleighPhase>()},
        {"tabphase ramp", std::make_shared<TabulatedPhase>(std::vector<double>{0, 1, 3, 9, 20})},
        {"tabphase with zero segment",
         std::make_shared<TabulatedPhase>(std::vector<double>{2, 0, 0, 1, 4, 0.5})},
        {"tabphase flat", std::make_shared<TabulatedPhase>(std::vector<double>{1, 1})},
        {"blend iso + hg 0.6",
         std::make_shared<BlendPhase>(std::make_shared<IsotropicPhase>(),
                                      std::make_shared<HenyeyGreenstein>(0.6f), 0.3f)},
        {"blend hg 0.8 + hg -0.5",
         std::make_shared<BlendPhase>(std::make_shared<HenyeyGreenstein>(0.8f),
                                      std::make_shared<HenyeyGreenstein>(-0.5f), 0.5f)},
        {"blend rayleigh + tabphase",
         std::make_shared<BlendPhase>(
             std::make_shared<RayleighPhase>(),
             std::make_shared<TabulatedPhase>(std::vector<double>{5, 1, 2}), 0.8f)},
    };
}

TEST(PhaseMixtures, EvalIntegratesToOne) {
    for (const Case& c : cases()) {
        double total = 0;
        const int bins = 200;
        for (int k = 0; k < bins; ++k)
            total += binProbability(*c.phase, -1 + 2.0 * k / bins, -1 + 2.0 * (k + 1) / bins);
        EXPECT_NEAR(total, 1.0, 1e-4) << c.label;
    }
}

TEST(PhaseMixtures, SampledPdfAndWeightMatchEval) {
    Pcg32 rng(21, 3);
    for (const Case& c : cases()) {
        for (int i = 0; i < 4000; ++i) {
            const Vec3 wo = squareToUniformSphere(rng.next2D());
            const PhaseSample s = c.phase->sample(wo, rng.next2D());
            ASSERT_TRUE(s.pdf > 0 && std::isfinite(s.pdf)) << c.label;
            ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f) << c.label;
            EXPECT_NEAR(s.weight, 1.0f, 1e-4f) << c.label;
            EXPECT_NEAR(s.pdf / c.phase->eval(wo, s.wi), 1.0f, 2e-3f) << c.label;
            EXPECT_NEAR(c.phase->pdf(wo, s.wi) / c.phase->eval(wo, s.wi), 1.0f, 1e-5f) << c.label;
        }
    }
}

TEST(PhaseMixtures, ChiSquareOfScatteringCosineAndAzimuth) {
    const int muBins = 20, phiBins = 6, samples = 100000;
    const auto all = cases();
    const double level = test::sidakLevel(1e-4, double(all.size()));
    Pcg32 rng(5, 17);
    const Frame frame = Frame::fromNormal(-kWo);
    for (const Case& c : all) {
        std::vector<double> observed(muBins * phiBins, 0), expected(muBins * phiBins, 0);
        for (int i = 0; i < samples; ++i) {
            const Vec3 l = frame.toLocal(c.phase->sample(kWo, rng.next2D()).wi);
            const int k = std::clamp(int((l.z + 1) * 0.5 * muBins), 0, muBins - 1);
            double phi = std::atan2(double(l.y), double(l.x));
            if (phi < 0) phi += 2 * kPiD;
            const int j = std::clamp(int(phi / (2 * kPiD) * phiBins), 0, phiBins - 1);
            observed[k * phiBins + j] += 1;
        }
        for (int k = 0; k < muBins; ++k) {
            const double p =
                binProbability(*c.phase, -1 + 2.0 * k / muBins, -1 + 2.0 * (k + 1) / muBins);
            for (int j = 0; j < phiBins; ++j) expected[k * phiBins + j] = p * samples / phiBins;
        }
        const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
        EXPECT_GT(r.pValue, level) << c.label << ": " << r.message;
    }
}

TEST(PhaseMixtures, MeanCosineMatchesSamples) {
    Pcg32 rng(8, 8);
    for (const Case& c : cases()) {
        std::vector<double> mus;
        for (int i = 0; i < 40000; ++i)
            mus.push_back(-dot(kWo, c.phase->sample(kWo, rng.next2D()).wi));
        const test::MeanEstimate m = test::meanAndError(mus);
        EXPECT_NEAR(c.phase->meanCosine(), m.mean, 5 * m.standardError) << c.label;
    }
}

TEST(RayleighPhase, HasTheRayleighShape) {
    const RayleighPhase r;
    // p(mu) = 3 / (16 pi) (1 + mu^2): forward and backward equal, twice the side value.
    EXPECT_NEAR(r.eval(kWo, -kWo), 3.0 / (8 * kPiD), 1e-6);
    EXPECT_NEAR(r.eval(kWo, kWo), 3.0 / (8 * kPiD), 1e-6);
    EXPECT_NEAR(r.eval(kWo, directionAt(kWo, 0, 1)), 3.0 / (16 * kPiD), 1e-6);
    for (double u : {0.0, 0.1, 0.5, 0.9, 1.0 - 1e-9}) {
        const double mu = RayleighPhase::sampleCosine(u);
        EXPECT_NEAR(0.375 * (mu + mu * mu * mu / 3) + 0.5, u, 1e-9) << u;  // the CDF
    }
}

TEST(TabulatedPhase, InterpolatesTheNormalisedTableForwardAtPlusOne) {
    // Values at mu = -1, 0, 1: integral over mu = 1/2 (1 + 2) + 1/2 (2 + 5) = 5.
    const TabulatedPhase t({1, 2, 5});
    EXPECT_NEAR(t.cosineDensity(-1), 0.2, 1e-12);
    EXPECT_NEAR(t.cosineDensity(0.5), 0.7, 1e-12);
    EXPECT_NEAR(t.cosineDensity(1), 1.0, 1e-12);
    // mu = 1 is forward scattering: wi = -wo.
    EXPECT_NEAR(t.eval(kWo, -kWo), 1.0 / (2 * kPiD), 1e-6);
    EXPECT_GT(t.meanCosine(), 0.0f);
    EXPECT_THROW(TabulatedPhase({1}), std::invalid_argument);
    EXPECT_THROW(TabulatedPhase({0, 0, 0}), std::invalid_argument);
    EXPECT_THROW(TabulatedPhase({1, -1}), std::invalid_argument);
    EXPECT_THROW(TabulatedPhase({1, std::nan("")}), std::invalid_argument);
}

TEST(BlendPhase, WeightSelectsTheComponentsAndAnisotropyIsTheSharperLobe) {
    const auto iso = std::make_shared<IsotropicPhase>();
    const auto hg = std::make_shared<HenyeyGreenstein>(0.9f);
    const auto back = std::make_shared<HenyeyGreenstein>(-0.9f);
    EXPECT_FLOAT_EQ(BlendPhase(iso, hg, 0).eval(kWo, -kWo), iso->eval(kWo, -kWo));
    EXPECT_FLOAT_EQ(BlendPhase(iso, hg, 1).eval(kWo, -kWo), hg->eval(kWo, -kWo));
    const BlendPhase twoLobes(hg, back, 0.5f);
    EXPECT_NEAR(twoLobes.meanCosine(), 0.0f, 1e-6f);
    EXPECT_FLOAT_EQ(twoLobes.anisotropy(), 0.9f);
    EXPECT_FLOAT_EQ(BlendPhase(iso, hg, 0).anisotropy(), 0.0f);
    EXPECT_THROW(BlendPhase(iso, hg, 1.5f), std::invalid_argument);
    EXPECT_THROW(BlendPhase(iso, nullptr, 0.5f), std::invalid_argument);
}

}  // namespace
}  // namespace ears
