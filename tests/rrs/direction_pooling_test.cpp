// The pooling score of the statistics cache's medium nodes (rrs/direction_pooling.h):
// its arithmetic, and that its mean is the difference of the two predictions' squared
// errors against the bins' true second moments, whatever the noise of the samples.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "rrs/direction_pooling.h"

namespace ears {
namespace {

TEST(DirectionPooling, ScoreIsTheDifferenceOfSquaredErrors) {
    // Bin 0: 4 samples of mean 1; bin 1: 4 of mean 3. Pooled prediction 2, bins' 1 and 3:
    // 4 (2 - 1)^2 + 4 (2 - 3)^2 = 8 more squared error for pooling.
    const std::array<float, 2> directional{1.0f, 3.0f};
    const std::array<BinSecondMoment, 2> iteration{{{4, 4}, {4, 12}}};
    EXPECT_DOUBLE_EQ(poolingScoreChange(directional, 2.0f, iteration), 8.0);
    // The bins' predictions off by 1 each, the pooled one exact for both: pooling is better.
    const std::array<float, 2> off{3.0f, 1.0f};
    const std::array<BinSecondMoment, 2> same{{{4, 8}, {4, 8}}};
    EXPECT_DOUBLE_EQ(poolingScoreChange(off, 2.0f, same), -8.0);
}

TEST(DirectionPooling, SkipsBinsWithoutPredictionOrSamples) {
    const std::array<float, 3> directional{1.0f, NAN, 3.0f};
    const std::array<BinSecondMoment, 3> iteration{{{4, 4}, {100, 1e6}, {0, 0}}};
    EXPECT_DOUBLE_EQ(poolingScoreChange(directional, 2.0f, iteration), 4.0);
    // No usable pooled estimate: nothing to compare.
    EXPECT_EQ(poolingScoreChange(directional, NAN, iteration), 0.0);
}

// The score's noise must not favour either choice: over many iterations of heavy-tailed
// samples (Lr^2 = mu_b E^2 / 2 with E exponential, so E[Lr^2] = mu_b and a long tail), the
// mean score is sum_b n_b [(P - mu_b)^2 - (D_b - mu_b)^2]. z-test with the sample variance.
TEST(DirectionPooling, ScoreIsUnbiasedForTheDifferenceOfTrueErrors) {
    const std::array<double, 4> mu{0.5, 1.0, 2.0, 4.0};
    const std::array<float, 4> directional{0.7f, 0.9f, 2.5f, 3.0f};
    const float pooled = 1.875f;
    constexpr int kPerBin = 40, kIterations = 20000;
    double expected = 0;
    for (size_t b = 0; b < mu.size(); ++b)
        expected += kPerBin * ((pooled - mu[b]) * (pooled - mu[b]) -
                               (directional[b] - mu[b]) * (directional[b] - mu[b]));
    Pcg32 rng(17, 5);
    double sum = 0, sumSq = 0;
    for (int it = 0; it < kIterations; ++it) {
        std::array<BinSecondMoment, 4> iteration{};
        for (size_t b = 0; b < mu.size(); ++b) {
            iteration[b].count = kPerBin;
            for (int i = 0; i < kPerBin; ++i) {
                const double e = -std::log(1.0 - double(rng.nextFloat()));
                iteration[b].sumSq += mu[b] * e * e / 2.0;
            }
        }
        const double score = poolingScoreChange(directional, pooled, iteration);
        sum += score;
        sumSq += score * score;
    }
    const double mean = sum / kIterations;
    const double variance = (sumSq - sum * sum / kIterations) / (kIterations - 1);
    const double z = (mean - expected) / std::sqrt(variance / kIterations);
    EXPECT_LT(std::fabs(z), 4.0) << "mean " << mean << " expected " << expected;
    // The test has power: the expected score is far from zero relative to the error.
    EXPECT_GT(std::fabs(expected) / std::sqrt(variance / kIterations), 10.0);
}

}  // namespace
}  // namespace ears
