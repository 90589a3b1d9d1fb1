// The estimator of the variance no RRS decision can touch (render/prefix_variance.h): on a
// synthetic split with a known prefix variance, against the exact value.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "render/prefix_variance.h"

namespace ears {
namespace {

TEST(PrefixVariance, ContinuationSampleVarianceIsTheWeightedSampleVarianceMeanOverChannels) {
    // Contributions 1, 2, 6 in red, 0, 0, 3 in green, 5, 5, 5 in blue.
    const Rgb sum(9.0f, 3.0f, 15.0f), sumSq(41.0f, 9.0f, 75.0f);
    const Rgb weight(2.0f, 1.0f, 7.0f);
    // Sample variances 7, 3, 0; weighted by the squared weights 4, 1, 49.
    EXPECT_NEAR(continuationSampleVariance(sum, sumSq, 3, weight), (4 * 7.0 + 3.0 + 0.0) / 3.0,
                1e-5);
    EXPECT_EQ(continuationSampleVariance(sum, sumSq, 1, weight), 0.0);  // no spread to read
}

// Prefix X = a * Exp(1) per camera sample; each of n continuations contributes X / p with
// probability p and 0 otherwise (rare and bright, mean X). The estimate X + mean(c) has
// E[estimate | X] = 2 X, so V1 = Var(2 X) = 4 a^2 exactly, while the estimate's own
// variance adds E[X^2] (1 / p - 1) / n = 2 a^2 (1 / p - 1) / n. One a for every pixel, so
// that the spread over pixels is the estimator's alone.
TEST(PrefixVariance, RecoversTheKnownPrefixVarianceFromASyntheticSplit) {
    const int pixels = 4000, samples = 16, n = 4;
    const double p = 0.2, a = 1.3;
    const double truth = 4 * a * a, naive = truth + 2 * a * a * (1 / p - 1) / n;
    Pcg32 rng(0x9e11, 3);
    std::vector<PixelSplitVariance> measured(pixels);
    double varianceSum = 0, varianceSquares = 0;
    for (int i = 0; i < pixels; ++i) {
        double sum = 0, sumSq = 0, within = 0;
        for (int k = 0; k < samples; ++k) {
            const double x = -a * std::log(1.0 - double(rng.nextFloat()));
            Rgb cSum(0.0f), cSumSq(0.0f);
            for (int j = 0; j < n; ++j) {
                const float c = rng.nextFloat() < p ? float(x / p) : 0.0f;
                cSum += Rgb(c);
                cSumSq += Rgb(c * c);
            }
            const double estimate = x + double(cSum.r) / n;
            sum += estimate;
            sumSq += estimate * estimate;
            within += continuationSampleVariance(cSum, cSumSq, n, Rgb(1.0f));
        }
        const double variance = (sumSq - sum * sum / samples) / (samples - 1);
        measured[size_t(i)] = {variance, within / samples};
        varianceSum += variance;
        varianceSquares += variance * variance;
    }
    const PrefixVarianceEstimate e = estimatePrefixVariance(measured, n, 0.0);
    ASSERT_EQ(e.pixels, size_t(pixels));
    ASSERT_GT(e.v1StandardError, 0.0);
    // A 4-sigma z-test of V1 against the exact value, with the estimator's own error.
    EXPECT_NEAR(e.v1, truth, 4 * e.v1StandardError);
    // The uncorrected variance, with its own standard error, is the naive value, half the
    // truth (2 a^2 of 4 a^2) above it: the correction matters by many standard errors.
    const double meanVariance = varianceSum / pixels;
    const double varianceError =
        std::sqrt((varianceSquares / pixels - meanVariance * meanVariance) / (pixels - 1));
    EXPECT_NEAR(e.splitVariance, meanVariance, 1e-9 * meanVariance);
    EXPECT_NEAR(e.splitVariance, naive, 4 * varianceError);
    EXPECT_GT(e.splitVariance - truth, 8 * varianceError);
}

TEST(PrefixVariance, DiscardsThePixelsOfLargestVariance) {
    std::vector<PixelSplitVariance> measured(10000, PixelSplitVariance{1.0, 2.0});
    measured[1234] = {1e9, 0.0};
    const PrefixVarianceEstimate kept = estimatePrefixVariance(measured, 2);  // 1e-4: one pixel
    EXPECT_EQ(kept.pixels, size_t(9999));
    EXPECT_DOUBLE_EQ(kept.v1, 0.0);  // 1 - 2 / 2
    EXPECT_DOUBLE_EQ(kept.continuationVariance, 2.0);
    const PrefixVarianceEstimate all = estimatePrefixVariance(measured, 2, 0.0);
    EXPECT_GT(all.v1, 1e4);
}

}  // namespace
}  // namespace ears
