// The samples of a pixel must be independent: their generators come from
// independentSampleRng(pixel key, sample index). The test measures the correlation between
// the j-th draws of samples d apart, over many pixels, for the draws a path consumes first.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/rng.h"

namespace ears {
namespace {

constexpr int kPixels = 4000;
constexpr int kSamplesPerPixel = 64;
constexpr int kDraws = 32;
const int kDistances[] = {1, 2, 4, 8, 16};
// Two-sided Bonferroni bound over the 5 x 32 correlations at a family-wise false-alarm
// rate of 1e-3: P(|z| > 4.5) = 6.8e-6 per test, 1.1e-3 for all 160.
constexpr double kMaxAbsZ = 4.5;

using RngFactory = std::function<Pcg32(uint64_t key, uint64_t index)>;

// Largest |z| of the Pearson correlation between draw j of sample k and draw j of sample
// k + d (a pair per pixel and k), over all d and j. Under independence each z is about
// standard normal.
double largestCorrelationZ(const RngFactory& make) {
    double worst = 0;
    for (int d : kDistances) {
        double sx[kDraws] = {}, sy[kDraws] = {}, sxx[kDraws] = {}, syy[kDraws] = {},
               sxy[kDraws] = {};
        double n = 0;
        for (int p = 0; p < kPixels; ++p) {
            const uint64_t key = mixBits(0x5eedULL * 0x9e3779b97f4a7c15ULL + uint64_t(p));
            for (int k = 0; k + d < kSamplesPerPixel; k += d) {
                Pcg32 a = make(key, uint64_t(k)), b = make(key, uint64_t(k + d));
                for (int j = 0; j < kDraws; ++j) {
                    const double x = a.nextFloat(), y = b.nextFloat();
                    sx[j] += x;
                    sy[j] += y;
                    sxx[j] += x * x;
                    syy[j] += y * y;
                    sxy[j] += x * y;
                }
                n += 1;
            }
        }
        for (int j = 0; j < kDraws; ++j) {
            const double cov = sxy[j] / n - sx[j] / n * sy[j] / n;
            const double vx = sxx[j] / n - sx[j] / n * sx[j] / n;
            const double vy = syy[j] / n - sy[j] / n * sy[j] / n;
            const double z = cov / std::sqrt(vx * vy) * std::sqrt(n);
            worst = std::max(worst, std::abs(z));
        }
    }
    return worst;
}

TEST(IndependentSampleRng, SamplesOfOnePixelAreUncorrelated) {
    EXPECT_LT(largestCorrelationZ(independentSampleRng), kMaxAbsZ);
}

// The hazard the function exists for, and the test's power to see it: the same initial
// state with the sample index as PCG's stream selector correlates samples of a pixel.
TEST(IndependentSampleRng, SharedStateWithIndexAsStreamIsDetectedAsCorrelated) {
    const RngFactory sharedState = [](uint64_t key, uint64_t index) { return Pcg32(key, index); };
    EXPECT_GT(largestCorrelationZ(sharedState), kMaxAbsZ);
}

TEST(IndependentSampleRng, SameKeyAndIndexGiveTheSameSequence) {
    Pcg32 a = independentSampleRng(42, 7), b = independentSampleRng(42, 7);
    for (int i = 0; i < 16; ++i) EXPECT_EQ(a.nextUint(), b.nextUint());
}

}  // namespace
}  // namespace ears
