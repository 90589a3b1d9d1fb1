// Global estimates with outlier rejection, and the inverse-variance iteration merge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "rrs/image_statistics.h"

namespace ears {
namespace {

TEST(ImageStatistics, SquaredRelativeError) {
    // The default form: d = (L - I) / sqrt(I^2 + 0.01) per channel, averaged over RGB after
    // squaring.
    const double e = squaredRelativeError(Rgb(1.0f, 0.0f, 2.0f), Rgb(0.99f, 0.0f, 0.99f));
    const double s = std::sqrt(double(0.99f) * 0.99f + 0.01);
    const double d0 = (1.0 - 0.99f) / s, d2 = (2.0 - 0.99f) / s;
    EXPECT_NEAR(e, (d0 * d0 + d2 * d2) / 3.0, 1e-7);
    EXPECT_EQ(squaredRelativeError(Rgb(0.0f), Rgb(0.0f)), 0.0);
    // The render loop's form, with the per-pixel scale computed once, agrees; a negative
    // estimate (a denoiser may undershoot) is treated as black rather than as a smaller
    // denominator.
    const Rgb estimate(0.99f, 0.0f, 0.3f);
    const Rgb scale = relativeErrorScale(estimate);
    EXPECT_NEAR(scale.r, 1.0 / s, 1e-6);
    EXPECT_NEAR(scale.g, 10.0, 1e-5);
    EXPECT_NEAR(squaredRelativeError(Rgb(1.0f, 0.5f, 2.0f), estimate, scale),
                squaredRelativeError(Rgb(1.0f, 0.5f, 2.0f), estimate), 1e-9);
    EXPECT_NEAR(relativeErrorScale(Rgb(-0.01f)).r, 10.0, 1e-5);
    EXPECT_TRUE(std::isfinite(squaredRelativeError(Rgb(1.0f), Rgb(-0.01f))));
}

TEST(ImageStatistics, TheAuthorsOffsetForm) {
    const Rgb scale = relativeErrorScale(Rgb(0.99f, 0.0f, -0.01f), RelativeError::Offset);
    EXPECT_NEAR(scale.r, 1.0 / (0.99f + 0.01), 1e-6);
    EXPECT_NEAR(scale.g, 100.0, 1e-4);
    EXPECT_NEAR(scale.b, 100.0, 1e-4);
    // Both forms agree where the pixel is bright and part where it is dark: at 0.05 the
    // offset form weighs a squared error (0.0025 + 0.01) / 0.06^2 = 3.47x more.
    const double dark = relativeErrorScale(Rgb(0.05f), RelativeError::Offset).r /
                        relativeErrorScale(Rgb(0.05f), RelativeError::Relmse).r;
    EXPECT_NEAR(dark * dark, (0.0025 + 0.01) / (0.06 * 0.06), 1e-4);
    EXPECT_EQ(parseRelativeError("offset"), RelativeError::Offset);
    EXPECT_EQ(parseRelativeError("relmse"), RelativeError::Relmse);
    EXPECT_STREQ(relativeErrorName(RelativeError::Offset), "offset");
    EXPECT_THROW(parseRelativeError("mse"), InputError);
}

struct Pass {
    std::vector<double> errors, costs;
};

Pass makePass(size_t n, Pcg32& rng) {
    Pass p;
    for (size_t i = 0; i < n; ++i) {
        // Heavy-tailed errors, all distinct, with a cost correlated to the error so that
        // dropping the wrong samples would show in C too.
        const double u = rng.nextDouble();
        p.errors.push_back(0.01 / (u * u + 1e-9));
        p.costs.push_back(1.0 + std::floor(10 * u) + 1e-6 * double(i));
    }
    return p;
}

// Brute force: sort the pass, drop the K largest errors (with their costs).
void bruteAdd(const Pass& pass, int k, double& errorSum, double& costSum, size_t& count) {
    std::vector<size_t> order(pass.errors.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return pass.errors[a] > pass.errors[b]; });
    for (size_t i = size_t(std::min<size_t>(k, order.size())); i < order.size(); ++i) {
        errorSum += pass.errors[order[i]];
        costSum += pass.costs[order[i]];
        ++count;
    }
}

TEST(ImageStatistics, OutlierRejectionDropsExactlyTheKLargestPerPass) {
    const int k = 10;
    ImageStatistics stats(k);
    Pcg32 rng(1, 2);
    double errorSum = 0, costSum = 0;
    size_t count = 0;
    stats.beginIteration();
    for (int passIndex = 0; passIndex < 3; ++passIndex) {
        const Pass pass = makePass(5000, rng);
        bruteAdd(pass, k, errorSum, costSum, count);
        // Seven "tiles" merged from concurrent threads, each with its own accumulator.
        const int tiles = 7;
        std::vector<std::thread> pool;
        for (int t = 0; t < tiles; ++t)
            pool.emplace_back([&, t] {
                ImageStatistics::Accumulator acc = stats.makeAccumulator();
                for (size_t i = t; i < pass.errors.size(); i += tiles)
                    acc.addError(pass.errors[i], pass.costs[i]);
                stats.merge(acc);
                EXPECT_EQ(acc.count(), 0u);
            });
        for (auto& th : pool) th.join();
        stats.endPass();
    }
    const IterationEstimate e = stats.endIteration();
    EXPECT_EQ(e.samples, count);
    EXPECT_EQ(e.rejected, 3u * k);
    EXPECT_NEAR(e.variance, errorSum / double(count), 1e-12 * errorSum / double(count));
    EXPECT_NEAR(e.cost, costSum / double(count), 1e-12 * costSum / double(count));
    EXPECT_NEAR(e.imageFactor, std::sqrt(e.cost / e.variance), 1e-12);
    EXPECT_DOUBLE_EQ(stats.imageFactor(), e.imageFactor);
}

// V's relative standard error, over the samples kept after rejection, against brute force;
// and it is what it claims: across independent iterations, V scatters by that much.
TEST(ImageStatistics, VarianceRelativeErrorMatchesBruteForceAndTheSpreadOfV) {
    Pcg32 rng(11, 2);
    ImageStatistics stats(2);
    std::vector<double> vs;
    double claimed = 0;
    for (int it = 0; it < 200; ++it) {
        stats.beginIteration();
        std::vector<double> kept;
        for (int pass = 0; pass < 4; ++pass) {
            ImageStatistics::Accumulator acc = stats.makeAccumulator();
            std::vector<double> errors;
            for (int i = 0; i < 500; ++i) {
                const double e = std::pow(rng.nextFloat(), 3.0) * 4.0;  // skewed, like d^2
                errors.push_back(e);
                acc.addError(e, 1.0);
            }
            stats.merge(acc);
            stats.endPass();
            std::sort(errors.begin(), errors.end());
            kept.insert(kept.end(), errors.begin(), errors.end() - 2);  // the 2 largest dropped
        }
        const IterationEstimate e = stats.endIteration();
        const double n = double(kept.size());
        const double mean = std::accumulate(kept.begin(), kept.end(), 0.0) / n;
        double sq = 0;
        for (double k : kept) sq += (k - mean) * (k - mean);
        const double expected = std::sqrt(sq / n / (n - 1)) / mean;
        ASSERT_NEAR(e.variance, mean, 1e-9 * mean);
        ASSERT_NEAR(e.varianceRelativeError, expected, 1e-6 * expected);
        vs.push_back(e.variance);
        claimed += e.varianceRelativeError;
    }
    claimed /= double(vs.size());
    const double mean = std::accumulate(vs.begin(), vs.end(), 0.0) / double(vs.size());
    double sq = 0;
    for (double v : vs) sq += (v - mean) * (v - mean);
    const double observed = std::sqrt(sq / double(vs.size() - 1)) / mean;
    // 200 iterations estimate the spread to about 5 %; allow 20 %.
    EXPECT_NEAR(observed, claimed, 0.2 * claimed);
}

// A fractional rejection (the paper's 0.001 % on a small image) drops one sample in the
// pass where the fractions add up to a whole one: 0.25 a pass drops the largest sample of
// every fourth pass.
TEST(ImageStatistics, FractionalRejectionDropsOneSampleEveryFewPasses) {
    ImageStatistics stats(0.25);
    stats.beginIteration();
    double keptSum = 0;
    for (int pass = 1; pass <= 8; ++pass) {
        ImageStatistics::Accumulator acc = stats.makeAccumulator();
        for (int i = 0; i < 10; ++i) {
            const double e = pass * 100 + i;  // the largest of the pass is pass * 100 + 9
            acc.addError(e, 1.0);
            keptSum += pass % 4 == 0 && i == 9 ? 0 : e;
        }
        stats.merge(acc);
        stats.endPass();
    }
    const IterationEstimate e = stats.endIteration();
    EXPECT_EQ(e.rejected, 2u);
    EXPECT_EQ(e.samples, 78u);
    EXPECT_NEAR(e.variance, keptSum / 78, 1e-9);
}

TEST(ImageStatistics, NoRejectionAndTinyPasses) {
    ImageStatistics none(0);
    ImageStatistics::Accumulator acc = none.makeAccumulator();
    acc.addError(4.0, 2.0);
    acc.addError(1e30, 8.0);
    none.merge(acc);
    IterationEstimate e = none.endIteration();  // ends the open pass
    EXPECT_EQ(e.samples, 2u);
    EXPECT_DOUBLE_EQ(e.variance, (4.0 + 1e30) / 2);

    // A pass smaller than K is dropped entirely; the factor of the last good iteration stays.
    ImageStatistics stats(10);
    ImageStatistics::Accumulator a = stats.makeAccumulator();
    for (int i = 0; i < 100; ++i) a.addError(i < 90 ? 1.0 : 1e6, 4.0);
    stats.merge(a);
    e = stats.endIteration();
    EXPECT_EQ(e.samples, 90u);
    EXPECT_DOUBLE_EQ(e.variance, 1.0);
    EXPECT_DOUBLE_EQ(e.imageFactor, 2.0);
    stats.beginIteration();
    for (int i = 0; i < 5; ++i) a.addError(3.0, 1.0);
    stats.merge(a);
    e = stats.endIteration();
    EXPECT_EQ(e.samples, 0u);
    EXPECT_DOUBLE_EQ(e.imageFactor, 2.0);
}

// `--cost time`: the measured fixed cost per camera sample joins C, and so the image
// factor sqrt(C / V); a negative or non-finite value adds nothing.
TEST(ImageStatistics, SampleOverheadIsAddedToC) {
    for (const double overhead : {0.0, 3.0, -1.0, double(NAN)}) {
        ImageStatistics stats(0);
        ImageStatistics::Accumulator a = stats.makeAccumulator();
        for (int i = 0; i < 100; ++i) a.addError(4.0, 6.0);
        stats.merge(a);
        const IterationEstimate e = stats.endIteration(singleProcess(), overhead);
        const double added = overhead > 0 ? overhead : 0.0;
        EXPECT_DOUBLE_EQ(e.sampleOverhead, added);
        EXPECT_DOUBLE_EQ(e.cost, 6.0 + added);
        EXPECT_DOUBLE_EQ(e.imageFactor, std::sqrt((6.0 + added) / 4.0));
    }
}

TEST(ImageStatistics, DegenerateEstimatesStayFinite) {
    ImageStatistics stats(0);
    ImageStatistics::Accumulator a = stats.makeAccumulator();
    a.add(Rgb(0.5f), Rgb(0.5f), 3.0);  // exact estimate: V = 0
    a.add(Rgb(NAN), Rgb(0.5f), 3.0);   // a NaN sample counts as an infinite outlier
    stats.merge(a);
    IterationEstimate e = stats.endIteration();
    EXPECT_FALSE(std::isnan(e.variance));

    ImageStatistics zero(1);
    ImageStatistics::Accumulator b = zero.makeAccumulator();
    b.add(Rgb(NAN), Rgb(0.5f), 3.0);
    for (int i = 0; i < 10; ++i) b.add(Rgb(0.0f), Rgb(0.0f), 0.0);
    zero.merge(b);
    e = zero.endIteration();
    EXPECT_EQ(e.samples, 10u);
    EXPECT_TRUE(std::isfinite(e.imageFactor));
}

Image constantImage(float v) {
    Image img(2, 1);
    img.at(0, 0) = Rgb(v);
    img.at(1, 0) = Rgb(2 * v);
    return img;
}

// Iteration i is weighted by spp_i / V of its class (pre-training or learning), the class's
// V the spp-weighted mean of its iterations' (iteration 0's left out), once both pooled V
// are precise (here every V is exact: relative error 0).
TEST(IterationMerger, InverseVarianceWeightsPooledPerClass) {
    IterationMerger merger(true);
    merger.add(constantImage(1.0f), 4, 123.0, true);  // V_0 is never used
    EXPECT_FLOAT_EQ(merger.merged().at(0, 0).r, 1.0f);
    EXPECT_EQ(merger.weights(), (std::vector<double>{4}));  // no V yet: spp
    merger.add(constantImage(2.0f), 8, 0.5, true);
    std::vector<double> w = merger.weights();
    EXPECT_DOUBLE_EQ(w[0], 4 / 0.5);
    EXPECT_DOUBLE_EQ(w[1], 8 / 0.5);
    EXPECT_NEAR(merger.merged().at(0, 0).r, (4 * 1.0 + 8 * 2.0) / 12, 1e-6);
    // Learning iterations: their own pool.
    merger.add(constantImage(4.0f), 16, 0.25, false);
    merger.add(constantImage(8.0f), 16, 0.125, false);
    w = merger.weights();
    ASSERT_EQ(w.size(), 4u);
    const double vLearn = (16 * 0.25 + 16 * 0.125) / 32;
    EXPECT_DOUBLE_EQ(w[0], 4 / 0.5);
    EXPECT_DOUBLE_EQ(w[2], 16 / vLearn);
    EXPECT_DOUBLE_EQ(w[3], 16 / vLearn);
    const double expected =
        (w[0] * 1 + w[1] * 2 + w[2] * 4 + w[3] * 8) / (w[0] + w[1] + w[2] + w[3]);
    EXPECT_NEAR(merger.merged().at(0, 0).g, expected, 1e-5);
    EXPECT_NEAR(merger.merged().at(1, 0).b, 2 * expected, 1e-5);
    // A broken V stays out of the pool.
    merger.add(constantImage(8.0f), 16, NAN, false);
    EXPECT_DOUBLE_EQ(merger.weights()[4], 16 / vLearn);
    EXPECT_THROW(merger.add(Image(3, 3), 1, 1), std::invalid_argument);
    // An imprecise V (relative error 50 %) turns the weights back to spp, and with the
    // learning iterations at 64 spp against the pre-training's 12 (more than 4x) the
    // pre-training is left out.
    merger.add(constantImage(8.0f), 16, 0.2, false, 0.5);
    EXPECT_FALSE(merger.weighsByVariance());
    EXPECT_TRUE(merger.dropsPretraining());
    EXPECT_DOUBLE_EQ(merger.weights()[0], 0);
    EXPECT_DOUBLE_EQ(merger.weights()[1], 0);
    EXPECT_DOUBLE_EQ(merger.weights()[2], 16);
    EXPECT_DOUBLE_EQ(merger.weights()[5], 16);
}

// Why no iteration's own (or neighbouring) V may weight it: a pixel whose rare bright
// sample also drives V. Each iteration's pixel value is 10 with probability 0.1 (else 0;
// mean 1), and V is 100x larger exactly when the pixel is bright. Weighting by the own V
// pulls the merge to about 0.1, by the previous iteration's V (the rule before this one)
// above 1. Pooled per class, V is too imprecise here to weight by (relative error about
// 1 / sqrt(iterations)), so the classes are weighted by spp and the merge is unbiased: its
// mean agrees with 1 within four standard errors.
TEST(IterationMerger, PooledVariancesKeepTheMergeUnbiasedWhenVFollowsThePixel) {
    Pcg32 rng(9, 2);
    const int merges = 20000, iterationsPerMerge = 12, pretraining = 3;
    double sum = 0, sumSq = 0, ownSum = 0, previousSum = 0;
    for (int m = 0; m < merges; ++m) {
        IterationMerger merger(true);
        double ownWeighted = 0, ownWeights = 0, prevWeighted = 0, prevWeights = 0;
        double previousV = 0;
        for (int i = 0; i < iterationsPerMerge; ++i) {
            const bool bright = rng.nextFloat() < 0.1f;
            const float value = bright ? 10.0f : 0.0f;
            const double variance = bright ? 50.0 : 0.5;
            // Each V is one sample's worth: its relative error is large, as measured.
            merger.add(constantImage(value), 1, variance, i < pretraining, 1.0);
            if (i >= 1) {  // the own-V rule, for comparison
                ownWeighted += value / variance;
                ownWeights += 1 / variance;
            }
            if (i >= 2) {  // the neighbouring (previous) V rule
                prevWeighted += value / previousV;
                prevWeights += 1 / previousV;
            }
            previousV = variance;
        }
        const double v = merger.merged().at(0, 0).r;
        sum += v;
        sumSq += v * v;
        ownSum += ownWeighted / ownWeights;
        previousSum += prevWeighted / prevWeights;
    }
    const double mean = sum / merges;
    const double se = std::sqrt((sumSq / merges - mean * mean) / (merges - 1));
    const double ownBias = std::fabs(ownSum / merges - 1.0);
    const double previousBias = std::fabs(previousSum / merges - 1.0);
    EXPECT_GT(ownBias, 0.5);  // the failures the rule avoids are real here
    EXPECT_GT(previousBias, 0.05);
    EXPECT_LT(std::fabs(mean - 1.0), 4 * se)
        << "pooled rule " << mean << " +- " << se << ", own-V bias " << ownBias
        << ", previous-V bias " << previousBias;
}

// While the pooled V are imprecise the pre-training iterations are weighted by spp until
// the learning ones hold 4x their spp, and are left out from then on.
TEST(IterationMerger, ImpreciseVariancesLeaveThePretrainingOutOnceLearningHasFourTimesItsSpp) {
    IterationMerger merger(true);
    merger.add(constantImage(1.0f), 4, 10.0, true, 1.0);
    merger.add(constantImage(1.0f), 4, 10.0, true, 1.0);  // pre-training: 8 spp, imprecise V
    merger.add(constantImage(3.0f), 16, 1.0, false, 0.0);
    EXPECT_FALSE(merger.weighsByVariance());
    EXPECT_FALSE(merger.dropsPretraining());  // 16 < 4 x 8
    EXPECT_EQ(merger.weights(), (std::vector<double>{4, 4, 16}));
    EXPECT_NEAR(merger.merged().at(0, 0).r, (8 * 1.0 + 16 * 3.0) / 24, 1e-6);
    merger.add(constantImage(5.0f), 16, 1.0, false, 0.0);  // learning: 32 spp = 4 x 8
    EXPECT_TRUE(merger.dropsPretraining());
    EXPECT_EQ(merger.weights(), (std::vector<double>{0, 0, 16, 16}));
    EXPECT_NEAR(merger.merged().at(0, 0).r, 4.0, 1e-6);
    EXPECT_NEAR(merger.merged().at(1, 0).g, 8.0, 1e-6);
    // Precise V bring the inverse-variance weights back, pre-training included.
    IterationMerger precise(true);
    precise.add(constantImage(1.0f), 4, 10.0, true, 0.0);
    precise.add(constantImage(1.0f), 4, 10.0, true, 0.0);
    precise.add(constantImage(3.0f), 32, 1.0, false, 0.0);
    EXPECT_TRUE(precise.weighsByVariance());
    EXPECT_FALSE(precise.dropsPretraining());
    EXPECT_EQ(precise.weights(), (std::vector<double>{0.4, 0.4, 32}));
    // Methods that do not learn have one class: nothing is left out.
    IterationMerger plain(false);
    plain.add(constantImage(1.0f), 1, 0.0, true);
    plain.add(constantImage(1.0f), 8, 0.0, false);
    EXPECT_FALSE(plain.dropsPretraining());
}

// The case the rule is for: pre-training iterations with a heavy tail (a sample of 100 with
// probability 1 %, else 0: mean 1, variance 99), learning ones with a light one (1 +- 1),
// each V a single sample's worth and so imprecise. Leaving the pre-training out keeps the
// merge unbiased (its mean agrees with 1 within four standard errors) and removes most of
// its variance: with spp weights the pre-training's 3 of 15 spp give a variance of
// (3 x 99 + 12 x 1) / 15^2 = 1.37; without them it is 1 / 12 = 0.083.
TEST(IterationMerger, LeavingAHeavyTailedPretrainingOutIsUnbiasedAndCutsTheVariance) {
    Pcg32 rng(11, 3);
    const int merges = 20000, iterations = 15, pretraining = 3;
    double sum = 0, sumSq = 0;
    for (int m = 0; m < merges; ++m) {
        IterationMerger merger(true);
        for (int i = 0; i < iterations; ++i) {
            const bool pre = i < pretraining;
            const float value = pre ? (rng.nextFloat() < 0.01f ? 100.0f : 0.0f)
                                    : (rng.nextFloat() < 0.5f ? 0.0f : 2.0f);
            merger.add(constantImage(value), 1, pre ? 99.0 : 1.0, pre, 1.0);
        }
        const double v = merger.merged().at(0, 0).r;
        sum += v;
        sumSq += v * v;
    }
    const double mean = sum / merges;
    const double variance = sumSq / merges - mean * mean;
    const double se = std::sqrt(variance / (merges - 1));
    EXPECT_LT(std::fabs(mean - 1.0), 4 * se) << mean << " +- " << se;
    // The sample variance of 20,000 merges of variance 1/12 has a relative standard error
    // of about 1 %: 0.2 is far from both 0.083 and 1.37.
    EXPECT_LT(variance, 0.2);
}

TEST(IterationMerger, SppWeightsForNonLearningMethods) {
    IterationMerger merger(false);
    merger.add(constantImage(1.0f), 1, 0.0);
    merger.add(constantImage(4.0f), 3, 99.0);
    EXPECT_EQ(merger.weights(), (std::vector<double>{1, 3}));
    EXPECT_NEAR(merger.merged().at(0, 0).r, (1 * 1.0 + 3 * 4.0) / 4, 1e-6);
    EXPECT_THROW(merger.add(Image(3, 3), 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ears
