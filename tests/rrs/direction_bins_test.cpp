// The phase-function resolution of the medium direction bins (rrs/direction_bins.h)
// against the model its thresholds come from: under a single directional light seen
// through single scattering, Lr at a medium vertex is p(arriving, light), the EARS factor
// of a bin ~ sqrt(mean of p^2 over the bin), and a vertex whose factor is x times its
// optimum keeps 2 / (x + 1/x) of the efficiency. The loss of a coarse resolution against
// 4 x 4 bins, averaged over light directions, must stay within 5 % where the coarse
// resolution is used, and exceed it a little further out (so the thresholds sit where the
// criterion turns).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/vec.h"
#include "rrs/direction_bins.h"
#include "rrs/statistics_cache.h"

namespace ears {
namespace {

double hg(double g, double mu) {
    return (1 - g * g) / (4 * M_PI * std::pow(1 + g * g - 2 * g * mu, 1.5));
}

// Directions spread evenly over the sphere (a Fibonacci lattice): deterministic and close
// to equal-area, so that bin means are plain averages.
std::vector<Vec3> fibonacciSphere(int n, double offset = 0.0) {
    std::vector<Vec3> out;
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / n;
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const double phi = golden * i + offset;
        out.push_back(Vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
    }
    return out;
}

// Mean efficiency loss of `resolution` against 4 x 4 bins over light directions.
double efficiencyLoss(double g, int resolution) {
    const std::vector<Vec3> dirs = fibonacciSphere(20000);
    const std::vector<Vec3> lights = fibonacciSphere(48, 0.37);
    double lossSum = 0;
    for (const Vec3& light : lights) {
        std::vector<double> f(dirs.size());
        for (size_t i = 0; i < dirs.size(); ++i) f[i] = hg(g, double(dot(dirs[i], light)));
        const auto binQ = [&](int r) {
            std::vector<double> m2(16, 0.0), n(16, 0.0);
            for (size_t i = 0; i < dirs.size(); ++i) {
                const int b = StatisticsCache::directionBin(dirs[i], r);
                m2[size_t(b)] += f[i] * f[i];
                n[size_t(b)] += 1;
            }
            std::vector<double> q(dirs.size());
            for (size_t i = 0; i < dirs.size(); ++i) {
                const int b = StatisticsCache::directionBin(dirs[i], r);
                q[i] = std::sqrt(m2[size_t(b)] / n[size_t(b)]);
            }
            return q;
        };
        const std::vector<double> q4 = binQ(4), qr = binQ(resolution);
        double kept = 0, weight = 0;
        for (size_t i = 0; i < dirs.size(); ++i) {
            // The vertex's share of the variance at the optimum, and what it keeps.
            const double w = f[i] * f[i] / q4[i];
            const double x = qr[i] / q4[i];
            kept += w * 2.0 / (x + 1.0 / x);
            weight += w;
        }
        lossSum += 1.0 - kept / weight;
    }
    return lossSum / double(lights.size());
}

TEST(DirectionBins, ResolutionGrowsWithTheLobe) {
    EXPECT_EQ(directionResolutionForPhase(0.0f), 1);
    EXPECT_EQ(directionResolutionForPhase(-0.15f), 1);
    EXPECT_EQ(directionResolutionForPhase(0.25f), 2);
    EXPECT_EQ(directionResolutionForPhase(-0.3f), 2);
    EXPECT_EQ(directionResolutionForPhase(0.4f), 4);
    EXPECT_EQ(directionResolutionForPhase(-0.9f), 4);
}

TEST(DirectionBins, ThresholdsKeepTheModelLossWithinFivePercent) {
    // One bin up to |g| = 0.2, two by two up to 0.3.
    EXPECT_LE(efficiencyLoss(kOneBinMaxAbsG, 1), 0.05);
    EXPECT_LE(efficiencyLoss(kFourBinsMaxAbsG, 2), 0.05);
    // Just beyond, the coarser choice would lose more: the thresholds are not arbitrary.
    EXPECT_GT(efficiencyLoss(kOneBinMaxAbsG + 0.05, 1), 0.05);
    EXPECT_GT(efficiencyLoss(kFourBinsMaxAbsG + 0.05, 2), 0.05);
    // Isotropic: nothing to lose.
    EXPECT_NEAR(efficiencyLoss(0.0, 1), 0.0, 1e-9);
}

}  // namespace
}  // namespace ears
