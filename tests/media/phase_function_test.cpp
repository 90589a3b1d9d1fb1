// Henyey-Greenstein and isotropic phase functions: normalization, sample/pdf consistency,
// chi-square fit of the sampled scattering angle, stability near |g| = 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/frame.h"
#include "core/rng.h"
#include "core/warp.h"
#include "media/phase_function.h"
#include "support/statistics.h"

namespace ears {
namespace {

const double kPiD = 3.14159265358979323846;

// P(mu' <= mu) for the HG scattering cosine, in closed form.
double hgCdf(double g, double mu) {
    if (g == 0) return 0.5 * (1 + mu);
    const double denom =
        g >= 0 ? (1 - g) * (1 - g) + 2 * g * (1 - mu) : (1 + g) * (1 + g) - 2 * g * (1 + mu);
    return (1 - g * g) / (2 * g) * (1 / std::sqrt(denom) - 1 / (1 + g));
}

const std::vector<float> kGs = {-0.999f, -0.9f, -0.5f, -0.1f, 0.0f, 0.2f, 0.7f, 0.95f, 0.999f};

TEST(HenyeyGreenstein, DensityIntegratesToOne) {
    for (float g : kGs) {
        // Trapezoid rule on a grid packed towards the peak: w = 1 - sign(g) mu in (0, 2],
        // w_i = 2 (i / N)^4 resolves the peak width ~(1 - |g|)^2 for |g| = 0.999.
        const int n = 200000;
        double sum = 0, prevW = 0, prevF = HenyeyGreenstein::density(g, g >= 0 ? 1.0 : -1.0);
        for (int i = 1; i <= n; ++i) {
            const double w = 2.0 * std::pow(double(i) / n, 4.0);
            const double mu = g >= 0 ? 1 - w : w - 1;
            const double f = HenyeyGreenstein::density(g, mu);
            sum += 0.5 * (f + prevF) * (w - prevW);
            prevW = w;
            prevF = f;
        }
        EXPECT_NEAR(2 * kPiD * sum, 1.0, 1e-4) << "g = " << g;
    }
}

TEST(HenyeyGreenstein, EvalIntegratesToOneOverTheSphere) {
    // Midpoint quadrature of eval(wo, wi) over (theta, phi) of wi, for an arbitrary wo.
    const Vec3 wo = normalize(Vec3(0.3f, -0.5f, 0.8f));
    for (float g : {-0.6f, 0.0f, 0.4f, 0.8f}) {
        const HenyeyGreenstein hg(g);
        const int nt = 800, np = 400;
        double sum = 0;
        for (int i = 0; i < nt; ++i) {
            const double theta = (i + 0.5) * kPiD / nt;
            for (int j = 0; j < np; ++j) {
                const double phi = (j + 0.5) * 2 * kPiD / np;
                const Vec3 wi(float(std::sin(theta) * std::cos(phi)),
                              float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
                sum += hg.eval(wo, wi) * std::sin(theta);
            }
        }
        EXPECT_NEAR(sum * (kPiD / nt) * (2 * kPiD / np), 1.0, 2e-3) << "g = " << g;
    }
}

TEST(HenyeyGreenstein, SampledPdfMatchesEval) {
    Pcg32 rng(7, 1);
    for (float g : kGs) {
        const HenyeyGreenstein hg(g);
        for (int i = 0; i < 5000; ++i) {
            const Vec3 wo = squareToUniformSphere(rng.next2D());
            const PhaseSample s = hg.sample(wo, rng.next2D());
            ASSERT_TRUE(isFinite(s.wi) && std::isfinite(s.pdf) && s.pdf > 0) << "g = " << g;
            ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f);
            EXPECT_EQ(s.weight, 1.0f);
            const float e = hg.eval(wo, s.wi);
            EXPECT_EQ(hg.pdf(wo, s.wi), e);
            // Re-evaluating from a float direction perturbs the peak of |g| = 0.999 (width
            // ~1e-6 in 1 - mu) slightly even with eval's stable formula.
            const float tol = std::fabs(g) > 0.99f ? 1e-2f : 2e-3f;
            ASSERT_NEAR(s.pdf / e, 1.0f, tol) << "g = " << g;
        }
    }
}

TEST(HenyeyGreenstein, ForwardScatteringKeepsTheTravelDirection) {
    // Convention: light arrives travelling along -wi and leaves along wo. For g > 0 the
    // sampled wi concentrates around -wo.
    const HenyeyGreenstein hg(0.9f);
    Pcg32 rng(3, 3);
    const Vec3 wo(0, 0, 1);
    double meanDot = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) meanDot += dot(hg.sample(wo, rng.next2D()).wi, wo);
    EXPECT_NEAR(meanDot / n, -0.9, 0.01);
    EXPECT_GT(hg.eval(wo, -wo), hg.eval(wo, wo));
}

TEST(HenyeyGreenstein, ChiSquareOfScatteringAngle) {
    // Bins in (w = 1 - sign(g) mu, phi): w bins geometric from 2 down to 1e-7 so that the
    // peak of sharp lobes is resolved; phi bins uniform around -wo.
    Pcg32 rng(11, 5);
    const int wBins = 24, phiBins = 8, samples = 200000;
    const double level = test::sidakLevel(1e-4, double(kGs.size()));
    const Vec3 wo = normalize(Vec3(-0.2f, 0.9f, 0.4f));
    const Frame frame = Frame::fromNormal(-wo);
    for (float g : kGs) {
        const HenyeyGreenstein hg(g);
        const double sign = g >= 0 ? 1 : -1;
        std::vector<double> edges(wBins + 1);
        edges[0] = 0;
        for (int k = 1; k <= wBins; ++k)
            edges[k] = 2.0 * std::pow(1e-7 / 2.0, double(wBins - k) / (wBins - 1));
        std::vector<double> observed(wBins * phiBins, 0), expected(wBins * phiBins, 0);
        for (int i = 0; i < samples; ++i) {
            const Vec3 wl = frame.toLocal(hg.sample(wo, rng.next2D()).wi);
            // mu = wl.z is the cosine between wi and -wo. w = 1 - sign mu, computed from the
            // transverse components where it is small (float precision near the peak).
            const double x = wl.x, y = wl.y, z = wl.z;
            const double w = sign * z > 0 ? (x * x + y * y) / (1 + sign * z) : 1 - sign * z;
            int k = int(std::upper_bound(edges.begin(), edges.end(), w) - edges.begin()) - 1;
            k = std::clamp(k, 0, wBins - 1);
            double phi = std::atan2(double(wl.y), double(wl.x));
            if (phi < 0) phi += 2 * kPiD;
            const int j = std::clamp(int(phi / (2 * kPiD) * phiBins), 0, phiBins - 1);
            observed[k * phiBins + j] += 1;
        }
        for (int k = 0; k < wBins; ++k) {
            // Probability of w in [edges[k], edges[k+1]).
            const double mu0 = sign * (1 - edges[k]), mu1 = sign * (1 - edges[k + 1]);
            const double p = std::fabs(hgCdf(g, mu0) - hgCdf(g, mu1));
            for (int j = 0; j < phiBins; ++j) expected[k * phiBins + j] = p * samples / phiBins;
        }
        const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
        EXPECT_GT(r.pValue, level) << "g = " << g << ": " << r.message;
    }
}

TEST(HenyeyGreenstein, MeanCosineIsG) {
    Pcg32 rng(5, 9);
    for (float g : kGs) {
        const HenyeyGreenstein hg(g);
        std::vector<double> mus;
        const Vec3 wo(0, 1, 0);
        for (int i = 0; i < 20000; ++i) mus.push_back(-dot(wo, hg.sample(wo, rng.next2D()).wi));
        const test::MeanEstimate m = test::meanAndError(mus);
        EXPECT_NEAR(m.mean, g, 5 * m.standardError + 1e-6) << "g = " << g;
        EXPECT_FLOAT_EQ(hg.meanCosine(), std::fabs(g) < 1e-6f ? 0.0f : g);
    }
}

TEST(HenyeyGreenstein, StableNearPlusMinusOne) {
    Pcg32 rng(13, 2);
    for (float g : {-0.9999f, -0.999f, 0.999f, 0.9999f, 1e-8f, -1e-8f}) {
        const HenyeyGreenstein hg(g);
        const Vec3 wo = normalize(Vec3(1, 2, 3));
        EXPECT_TRUE(std::isfinite(hg.eval(wo, -wo)) && hg.eval(wo, -wo) > 0);
        EXPECT_TRUE(std::isfinite(hg.eval(wo, wo)) && hg.eval(wo, wo) > 0);
        for (int i = 0; i < 20000; ++i) {
            Vec2 u = rng.next2D();
            if (i == 0) u = Vec2(0, 0);
            if (i == 1) u = Vec2(kOneMinusEpsilon, kOneMinusEpsilon);
            const PhaseSample s = hg.sample(wo, u);
            ASSERT_TRUE(isFinite(s.wi) && std::isfinite(s.pdf) && s.pdf > 0) << g;
            ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f);
        }
    }
    EXPECT_THROW(HenyeyGreenstein(1.0f), std::invalid_argument);
    EXPECT_THROW(HenyeyGreenstein(-1.0f), std::invalid_argument);
    EXPECT_THROW(HenyeyGreenstein(std::nanf("")), std::invalid_argument);
}

TEST(IsotropicPhase, UniformOverTheSphere) {
    const IsotropicPhase iso;
    Pcg32 rng(17, 4);
    const int bins = 20, n = 100000;
    std::vector<double> observed(bins, 0), expected(bins, double(n) / bins);
    const Vec3 wo(0, 0, 1);
    for (int i = 0; i < n; ++i) {
        const PhaseSample s = iso.sample(wo, rng.next2D());
        EXPECT_FLOAT_EQ(s.pdf, iso.eval(wo, s.wi));
        observed[std::clamp(int((s.wi.z + 1) * 0.5f * bins), 0, bins - 1)] += 1;
    }
    const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
    EXPECT_GT(r.pValue, 1e-4) << r.message;
    EXPECT_FLOAT_EQ(iso.eval(wo, wo), 1.0f / (4.0f * 3.14159265f));
}

}  // namespace
}  // namespace ears
