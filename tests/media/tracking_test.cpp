// Free-flight sampling (closed form, delta tracking) and transmittance estimation (ratio
// and residual ratio tracking) against analytic answers: homogeneous media and a density
// ramp with closed-form optical depth, walked through the majorant grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "media/homogeneous_medium.h"
#include "media/reference_tracking.h"
#include "media_test_util.h"

namespace ears {
namespace {

using test::expectUnbiased;

// Chi-square of sampled distances against a CDF on [0, tMax] with an escape cell.
template <class Cdf>
void expectDistanceDistribution(const std::vector<float>& collisions, size_t escaped, float tMax,
                                Cdf cdf, const std::string& what) {
    const int bins = 40;
    const double n = double(collisions.size() + escaped);
    std::vector<double> observed(bins + 1, 0), expected(bins + 1, 0);
    for (float t : collisions) observed[std::clamp(int(t / tMax * bins), 0, bins - 1)] += 1;
    observed[bins] = double(escaped);
    for (int k = 0; k < bins; ++k)
        expected[k] = n * (cdf(tMax * double(k + 1) / bins) - cdf(tMax * double(k) / bins));
    expected[bins] = n * (1 - cdf(tMax));
    const test::ChiSquareResult r = test::chiSquareTest(observed, expected);
    EXPECT_GT(r.pValue, 1e-5) << what << ": " << r.message;
}

TEST(FreeFlight, HomogeneousClosedFormMatchesExponential) {
    Pcg32 rng(1, 1);
    for (float sigma : {0.3f, 2.0f, 10.0f}) {
        const float tMax = 1.5f;
        std::vector<float> ts;
        size_t escaped = 0;
        for (int i = 0; i < 100000; ++i) {
            const DistanceSample s = sampleHomogeneousDistance(sigma, 0.0f, tMax, rng.nextFloat());
            if (s.collided) {
                ASSERT_LT(s.t, tMax);
                ASSERT_NEAR(s.pdf, sigma * std::exp(-sigma * s.t), 1e-4f * sigma);
                ts.push_back(s.t);
            } else {
                ++escaped;
                ASSERT_NEAR(s.pdf, std::exp(-sigma * tMax), 1e-6f);
            }
        }
        expectDistanceDistribution(
            ts, escaped, tMax, [&](double t) { return 1 - std::exp(-sigma * t); },
            "sigma " + std::to_string(sigma));
    }
    const DistanceSample none = sampleHomogeneousDistance(0.0f, 0.0f, kInfinity, 0.5f);
    EXPECT_FALSE(none.collided);
}

TEST(FreeFlight, DeltaTrackingHomogeneousMatchesExponential) {
    Pcg32 rng(2, 1);
    const auto medium = std::make_shared<HomogeneousMedium>(Rgb(0.5f, 1.0f, 3.0f), Rgb(1.0f),
                                                            std::make_shared<IsotropicPhase>());
    const Ray ray{Vec3(0.0f), Vec3(0, 0, 1)};
    const float tMax = 2.0f;
    for (int c = 0; c < 3; ++c) {
        std::vector<float> ts;
        size_t escaped = 0;
        TrackingWork work;
        for (int i = 0; i < 50000; ++i) {
            const FreeFlightSample s = deltaTrack(*medium, ray, 0.0f, tMax, c, rng, work);
            if (s.collided)
                ts.push_back(s.t);
            else
                ++escaped;
        }
        const double sigma = medium->sigmaT()[c];
        expectDistanceDistribution(
            ts, escaped, tMax, [&](double t) { return 1 - std::exp(-sigma * t); },
            "channel " + std::to_string(c));
        EXPECT_FALSE(work.limitHit);
        EXPECT_EQ(work.nullCollisions(), 0u);  // the majorant is exact: no null collisions
    }
}

TEST(FreeFlight, DeltaTrackingRampMatchesAnalyticOpticalDepth) {
    Pcg32 rng(3, 1);
    // Diagonal ray so the DDA steps across all three axes of the majorant grid.
    const test::RampMedium ramp(2.0f, 0.1f, 3.0f, Rgb(1.5f), Rgb(0.8f), 17);
    const Ray ray{Vec3(0.0f, 0.1f, 0.2f), normalize(Vec3(1.0f, 0.6f, 0.5f))};
    const float tMax = test::exitDistance(ray, ramp.L);
    std::vector<float> ts;
    size_t escaped = 0;
    TrackingWork work;
    for (int i = 0; i < 100000; ++i) {
        const FreeFlightSample s = deltaTrack(*ramp.medium, ray, 0.0f, tMax, 0, rng, work);
        if (s.collided) {
            ts.push_back(s.t);
            ASSERT_NEAR(s.medium.sigmaS.r, 0.8f * s.medium.sigmaT().r, 1e-5f);
        } else {
            ++escaped;
        }
    }
    expectDistanceDistribution(
        ts, escaped, tMax,
        [&](double t) { return 1 - std::exp(-ramp.opticalDepth(0, ray.o.x, ray.d.x, t)); }, "ramp");
    EXPECT_GT(work.nullCollisions(), 0u);
}

TEST(Transmittance, RatioAndResidualTrackingHomogeneous) {
    Pcg32 rng(4, 1);
    const auto medium = std::make_shared<HomogeneousMedium>(Rgb(0.2f, 1.0f, 2.0f), Rgb(0.3f),
                                                            std::make_shared<IsotropicPhase>());
    const Ray ray{Vec3(1, 2, 3), normalize(Vec3(1, -1, 0.5f))};
    const float d = 0.8f;
    std::vector<double> ratio[3], residual[3];
    TrackingWork work;
    for (int i = 0; i < 40000; ++i) {
        const Rgb a = ratioTrackingTransmittance(*medium, ray, 0.0f, d, rng, work);
        const Rgb b = residualRatioTransmittance(*medium, ray, 0.0f, d, rng, work);
        for (int c = 0; c < 3; ++c) {
            ratio[c].push_back(a[c]);
            residual[c].push_back(b[c]);
        }
    }
    for (int c = 0; c < 3; ++c) {
        const double truth = std::exp(-double(medium->sigmaT()[c]) * d);
        expectUnbiased(ratio[c], truth, "ratio tracking channel " + std::to_string(c));
        // Control = majorant: residual tracking is exact and needs no lookups at all.
        expectUnbiased(residual[c], truth, "residual ratio tracking channel " + std::to_string(c));
        EXPECT_EQ(test::meanAndError(residual[c]).standardError, 0.0);
    }
    TrackingWork closedForm;
    const Rgb T = estimateTransmittance(*medium, ray, 0.0f, d, rng, closedForm);
    EXPECT_NEAR(T.b, std::exp(-2.3 * d), 1e-6);
    EXPECT_EQ(closedForm.collisions, 0u);
}

TEST(Transmittance, RatioAndResidualTrackingRamp) {
    Pcg32 rng(5, 1);
    const Rgb scale(0.5f, 2.0f, 6.0f);  // chromatic: three different ramps
    const test::RampMedium ramp(1.0f, 0.3f, 2.0f, scale, Rgb(0.5f), 12);
    const Ray ray{Vec3(0.05f, 0.5f, 0.9f), normalize(Vec3(1.0f, 0.3f, -0.7f))};
    const float tMax = test::exitDistance(ray, ramp.L);
    for (float threshold : {0.1f, 0.6f, 0.0f}) {
        const TransmittanceRoulette rr{threshold};
        std::vector<double> ratio[3], residual[3];
        TrackingWork work, residualWork;
        for (int i = 0; i < 40000; ++i) {
            const Rgb a = ratioTrackingTransmittance(*ramp.medium, ray, 0.0f, tMax, rng, work, rr);
            const Rgb b =
                residualRatioTransmittance(*ramp.medium, ray, 0.0f, tMax, rng, residualWork, rr);
            for (int c = 0; c < 3; ++c) {
                ASSERT_TRUE(a[c] >= 0 && b[c] >= 0 && std::isfinite(a[c]) && std::isfinite(b[c]));
                ratio[c].push_back(a[c]);
                residual[c].push_back(b[c]);
            }
        }
        for (int c = 0; c < 3; ++c) {
            const double truth = std::exp(-ramp.opticalDepth(c, ray.o.x, ray.d.x, tMax));
            const std::string what =
                " channel " + std::to_string(c) + " roulette " + std::to_string(threshold);
            expectUnbiased(ratio[c], truth, "ratio" + what);
            expectUnbiased(residual[c], truth, "residual" + what);
        }
        EXPECT_FALSE(work.limitHit);
        EXPECT_FALSE(residualWork.limitHit);
        if (threshold > 0) continue;
        // Without roulette every walk crosses the whole ray, and its lookups are the points
        // of a Poisson process: ratio tracking's of rate max_c sigma_maj, residual tracking's
        // of rate max_c (sigma_maj - sigma_min), per majorant segment. Their totals are
        // Poisson with those means over all walks (variance = mean). The ramp never falls
        // below 0.3 scale, so a residual walk that ignored its control would take ratio
        // tracking's count instead.
        double ratioMean = 0, residualMean = 0;
        MajorantIterator it = ramp.medium->majorants(ray, 0.0f, tMax);
        MajorantSegment seg;
        while (it.next(seg)) {
            const double length = double(seg.tMax) - double(seg.tMin);
            ratioMean += double(seg.sigmaMaj.maxValue()) * length;
            residualMean += double((seg.sigmaMaj - seg.sigmaMin).maxValue()) * length;
        }
        ratioMean *= 40000;
        residualMean *= 40000;
        ASSERT_LT(residualMean, 0.9 * ratioMean) << "the ramp's cells must have a minimum";
        EXPECT_NEAR(double(work.collisions), ratioMean, 5 * std::sqrt(ratioMean));
        EXPECT_NEAR(double(residualWork.collisions), residualMean, 5 * std::sqrt(residualMean));
    }
}

TEST(Transmittance, WorkLimitIsReportedAndBoundsTheCost) {
    Pcg32 rng(6, 1);
    const test::RampMedium ramp(1.0f, 0.5f, 1.0f, Rgb(1000.0f), Rgb(0.5f), 5);
    const Ray ray{Vec3(0.0f, 0.5f, 0.5f), Vec3(1, 0, 0)};
    TrackingWork work;
    work.limit = 50;
    const Rgb T = ratioTrackingTransmittance(*ramp.medium, ray, 0.0f, 1.0f, rng, work,
                                             TransmittanceRoulette{0.0f});
    EXPECT_TRUE(work.limitHit);
    EXPECT_EQ(work.collisions, 50u);
    EXPECT_TRUE(T.isBlack());
    TrackingWork walk;
    walk.limit = 30;
    int events = 0;
    const Rgb Tm = sampleMajorantWalk(
        *ramp.medium, ray, 0.0f, 1.0f, 0, rng, walk,
        [&](const Vec3&, const MediumSample&, const Rgb&, const Rgb&) { return ++events, true; });
    EXPECT_TRUE(walk.limitHit);
    EXPECT_EQ(events, 30);
    EXPECT_TRUE(Tm.isBlack());
}

TEST(Transmittance, EmptySpaceCostsNoLookups) {
    // A thin wisp in one corner of a large box: rays through the empty part visit only
    // zero-majorant cells, so no density is ever looked up.
    const int n = 64;
    std::vector<float> data(size_t(n) * n * n, 0.0f);
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) data[(size_t(z) * n + y) * n + x] = 5.0f;
    HeterogeneousMediumDesc desc;
    desc.density = GridField(std::make_shared<DenseGrid>(n, n, n, 1, std::move(data)),
                             Transform::scale(Vec3(100.0f)), SampleLayout::NodeCentred);
    desc.phase = std::make_shared<IsotropicPhase>();
    const HeterogeneousMedium medium(std::move(desc));
    Pcg32 rng(7, 1);
    TrackingWork work;
    const Ray ray{Vec3(-1.0f, 50.0f, 50.0f), Vec3(1, 0, 0)};
    for (int i = 0; i < 1000; ++i) {
        const Rgb T = residualRatioTransmittance(medium, ray, 0.0f, 200.0f, rng, work);
        ASSERT_EQ(T, Rgb(1.0f));
        const FreeFlightSample s = deltaTrack(medium, ray, 0.0f, 200.0f, 1, rng, work);
        ASSERT_FALSE(s.collided);
    }
    EXPECT_EQ(work.collisions, 0u);
    // Through the wisp the estimators do work and still see the medium.
    const Ray wisp{Vec3(-1.0f, 2.0f, 2.0f), Vec3(1, 0, 0)};
    double mean = 0;
    for (int i = 0; i < 1000; ++i)
        mean += residualRatioTransmittance(medium, wisp, 0.0f, 200.0f, rng, work).r;
    EXPECT_LT(mean / 1000, 0.5);
    EXPECT_GT(work.collisions, 0u);
}

}  // namespace
}  // namespace ears
